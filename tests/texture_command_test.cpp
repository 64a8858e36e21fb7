// `ohref texture`: what the reference samples from a texture file, per level, as linear float EXR.
#include "ref/io/bc_decode.h"
#include "ref/io/output.h"
#include "shading/color.h"
#include "tests/support/ktx2_writer.h"
#include "tests/support/run_ohref.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace ohref::ref {
namespace {

using ohref::testing::runOhref;

std::string writeKtx2File(const testing::TempDir& dir, const std::string& name, const testutil::Ktx2Spec& s) {
    const std::vector<std::uint8_t> bytes = testutil::writeKtx2(s);
    const std::string path = dir.file(name);
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    return path;
}

testutil::Ktx2Spec threeLevels() {
    testutil::Ktx2Spec s;
    s.width = s.height = 8, s.levelCount = 3;
    s.levels = {testutil::someBc7Blocks(4, 1), testutil::someBc7Blocks(1, 2), testutil::someBc7Blocks(1, 3)};
    return s;
}

TEST(TextureCommand, WritesEveryLevelOfAKtx2AsLinearFloat) {
    const testing::TempDir dir("texcmd");
    const testutil::Ktx2Spec s = threeLevels();
    const std::string in = writeKtx2File(dir, "t.ktx2", s), out = dir.file("t.exr");
    const auto r = runOhref("texture " + in + " -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("KTX2 BC7_SRGB: the file's own levels, sRGB decoded per texel"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("3 levels: 8x8 4x4 2x2"), std::string::npos) << r.output;
    // Part 0 is level 0: the sRGB decode of the BC7 texels, exactly.
    const ExrContents header = readExrHeader(out);
    EXPECT_EQ(header.width, 8);
    const std::vector<float> level0 = readExrChannels(out, "texture", 4);
    const raster::Image<raster::Rgba8> texels = decodeBc7(s.levels[0], 8, 8, "level 0");
    ASSERT_EQ(level0.size(), 64u * 4u);
    for (int i = 0; i < 64; ++i) {
        EXPECT_EQ(level0[4 * i + 0], shading::srgb8ToLinear(texels.pixels[i].r)) << i;
        EXPECT_EQ(level0[4 * i + 2], shading::srgb8ToLinear(texels.pixels[i].b)) << i;
        EXPECT_EQ(level0[4 * i + 3], texels.pixels[i].a / 255.0f) << i;
    }
    // --level 2 alone: a plain single-part EXR of the 2×2 level.
    const std::string one = dir.file("l2.exr");
    ASSERT_EQ(runOhref("texture " + in + " --level 2 -o " + one).exitCode, 0);
    EXPECT_EQ(readExrHeader(one).width, 2);
    const std::vector<float> level2 = readExrChannels(one, "texture", 4);
    EXPECT_EQ(level2[0], shading::srgb8ToLinear(decodeBc7(s.levels[2], 2, 2, "level 2").pixels[0].r));
}

TEST(TextureCommand, BadInputIsExitTwoWithNoFile) {
    const testing::TempDir dir("texcmd");
    const std::string in = writeKtx2File(dir, "t.ktx2", threeLevels()), out = dir.file("o.exr");
    auto r = runOhref("texture " + in + " --level 3 -o " + out);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.output.find("t.ktx2: --level 3: the texture has 3 levels (0..2)"), std::string::npos) << r.output;
    r = runOhref("texture " + in + " --linear -o " + out);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.output.find("--linear: applies to PNG and JPEG"), std::string::npos) << r.output;
    testutil::Ktx2Spec cube = threeLevels();
    cube.faces = 6;
    r = runOhref("texture " + writeKtx2File(dir, "cube.ktx2", cube) + " -o " + out);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.output.find("cube.ktx2: faceCount 6: a cube map; ohref reads 2D textures only"), std::string::npos)
        << r.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"cube.ktx2", "t.ktx2"}));
}

TEST(TextureCommand, APngGetsTheChainTheFrameBuilds) {
    const testing::TempDir dir("texcmd");
    raster::Image<raster::Rgba8> img(8, 4, raster::Rgba8{200, 100, 50, 255});
    const std::string png = dir.file("a.png"), out = dir.file("a.exr");
    writePng(png, img);
    auto r = runOhref("texture " + png + " --linear -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("PNG: linear, byte/255, mips built by the 2x2 box filter"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("4 levels: 8x4 4x2 2x1 1x1"), std::string::npos) << r.output;
    EXPECT_EQ(readExrChannels(out, "texture", 4)[0], 200.0f / 255.0f);
}

}  // namespace
}  // namespace ohref::ref
