// One encoded image into a Texture: KTX2 levels decoded to linear float as the GPU samples their
// format, PNG as before.
#include "ref/scene/texture_file.h"

#include "ref/io/bc_decode.h"
#include "shading/color.h"
#include "tests/support/input_error.h"
#include "tests/support/ktx2_writer.h"

#include <gtest/gtest.h>
#include <zstd.h>

#include <filesystem>

namespace ohref::ref {
namespace {

using testutil::Ktx2Spec;
using testutil::writeKtx2;

std::vector<unsigned char> bytesOf(const Ktx2Spec& s) {
    const std::vector<std::uint8_t> b = writeKtx2(s);
    return {b.begin(), b.end()};
}

TEST(TextureFile, Bc7SrgbLevelsAreDecodedPerTexelThroughTheTable) {
    Ktx2Spec s;
    s.width = 8, s.height = 4, s.levelCount = 2;
    s.levels = {testutil::someBc7Blocks(2, 1), testutil::someBc7Blocks(1, 2)};
    const Texture t = decodeTexture(bytesOf(s), "t.ktx2", "t");
    EXPECT_EQ(t.format, "KTX2 BC7_SRGB");
    ASSERT_TRUE(t.levels);
    ASSERT_EQ(t.levels->levels.size(), 2u);  // the file's own, none generated
    EXPECT_EQ(t.levels->sizes[1], glm::vec2(4.0f, 2.0f));
    // Level 1 against its own 8-bit texels (OIIO's decode, tested in ref/io) through the table.
    const raster::Image<raster::Rgba8> texels = decodeBc7(s.levels[1], 4, 2, "level");
    for (std::size_t i = 0; i < texels.pixels.size(); ++i) {
        const raster::Rgba8 p = texels.pixels[i];
        const raster::Rgba32f q = t.levels->levels[1].pixels[i];
        EXPECT_EQ(q.r, shading::srgb8ToLinear(p.r));
        EXPECT_EQ(q.g, shading::srgb8ToLinear(p.g));
        EXPECT_EQ(q.b, shading::srgb8ToLinear(p.b));
        EXPECT_EQ(q.a, p.a / 255.0f);
    }
    // `image` is level 0 in 8 bits, exactly.
    EXPECT_EQ(t.image.pixels, decodeBc7(s.levels[0], 8, 4, "level").pixels);
}

TEST(TextureFile, Bc7UnormIsByteOver255) {
    Ktx2Spec s;
    s.vkFormat = 145, s.transfer = 1;
    s.levels = {testutil::someBc7Blocks(1, 3)};
    const Texture t = decodeTexture(bytesOf(s), "t.ktx2", "t");
    EXPECT_EQ(t.format, "KTX2 BC7_UNORM");
    for (std::size_t i = 0; i < 16; ++i) {
        EXPECT_EQ(t.levels->levels[0].pixels[i].r, t.image.pixels[i].r / 255.0f);
        EXPECT_EQ(t.levels->levels[0].pixels[i].b, t.image.pixels[i].b / 255.0f);
    }
}

TEST(TextureFile, Bc5ThroughZstandardIsTheSpecificationsFloat) {
    // One block: red endpoints 255, 0 (8-value mode), every index 2: (6·255 + 0)/7/255 = 6/7;
    // green endpoints 0, 255 (6-value mode), every index 2: (4·0 + 255)/5/255 = 1/5.
    std::vector<std::uint8_t> block(16, 0);
    block[0] = 255, block[1] = 0, block[8] = 0, block[9] = 255;
    std::uint64_t bits = 0;
    for (int i = 0; i < 16; ++i) bits |= std::uint64_t{2} << (3 * i);
    for (int i = 0; i < 6; ++i) block[2 + i] = block[10 + i] = static_cast<std::uint8_t>(bits >> (8 * i));
    std::vector<std::uint8_t> packed(ZSTD_compressBound(16));
    packed.resize(ZSTD_compress(packed.data(), packed.size(), block.data(), 16, 3));
    Ktx2Spec s;
    s.vkFormat = 141, s.model = 132, s.transfer = 1, s.scheme = 2, s.bytesPlane0 = 0;
    s.width = 3, s.height = 2;  // one partial block
    s.levels = {packed};
    s.uncompressed = {16};
    const Texture t = decodeTexture(bytesOf(s), "n.ktx2", "n");
    EXPECT_EQ(t.format, "KTX2 BC5_UNORM");
    ASSERT_EQ(t.levels->levels[0].pixels.size(), 6u);
    for (const raster::Rgba32f& p : t.levels->levels[0].pixels) {
        EXPECT_EQ(p.r, static_cast<float>(6.0 / 7.0));
        EXPECT_EQ(p.g, static_cast<float>(1.0 / 5.0));
        EXPECT_EQ(p.b, 0.0f);
        EXPECT_EQ(p.a, 1.0f);
    }
    // image: rounded to 8 bits (218.57 → 219, 51).
    EXPECT_EQ(t.image.pixels[0].r, 219);
    EXPECT_EQ(t.image.pixels[0].g, 51);
}

TEST(TextureFile, ErrorsNameThePlace) {
    Ktx2Spec s;
    s.faces = 6;
    s.levels = {testutil::someBc7Blocks(1, 1)};
    const std::string msg = testutil::inputErrorOf([&] { (void)decodeTexture(bytesOf(s), "a.gltf: image 3 (\"x\")", "x"); });
    EXPECT_TRUE(testutil::contains(msg, "a.gltf: image 3 (\"x\"): faceCount 6: a cube map")) << msg;
    const std::string junk = testutil::inputErrorOf([&] { (void)decodeTexture({1, 2, 3}, "j.png", "j"); });
    EXPECT_TRUE(testutil::contains(junk, "j.png: does not decode as PNG, JPEG or KTX2 (3 bytes)")) << junk;
}

TEST(TextureFile, TheSharedConformanceFilesDecode) {
    const std::string dir = OHREF_SHARED_DIR "/assets/ktx2/";
    if (!std::filesystem::exists(dir)) GTEST_SKIP() << "../shared/assets/ktx2 is absent";
    const Texture big = readTextureFile(dir + "output_compressed_levels_8_BC7_SRGB_128x128.ktx2");
    ASSERT_EQ(big.levels->levels.size(), 6u);
    EXPECT_EQ(big.levels->levels[5].width, 4);
    EXPECT_EQ(big.image.width, 128);
    const Texture n = readTextureFile(dir + "output_compressed_BC5_UNORM_40x40.ktx2");
    EXPECT_EQ(n.format, "KTX2 BC5_UNORM");
    EXPECT_EQ(n.levels->levels[0].width, 40);
}

}  // namespace
}  // namespace ohref::ref
