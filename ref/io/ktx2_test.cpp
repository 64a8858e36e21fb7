// The KTX2 container: the shared conformance files read with their sizes and levels, and
// malformed files refused as InputError, before anything is allocated, naming the field.
#include "ref/io/ktx2.h"

#include "ref/io/bc_decode.h"
#include "ref/io/error.h"
#include "ref/scene/limits.h"
#include "tests/support/input_error.h"
#include "tests/support/ktx2_writer.h"

#include <gtest/gtest.h>
#include <zstd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace ohref::ref {
namespace {

using testutil::contains;
using testutil::inputErrorOf;
using testutil::Ktx2Spec;
using testutil::writeKtx2;

const Ktx2Limits kLimits{kMaxTextureSide, kMaxTexturePixels};
const std::string kDir = OHREF_SHARED_DIR "/assets/ktx2/";

std::vector<std::uint8_t> readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string errorOf(const std::vector<std::uint8_t>& bytes) {
    return inputErrorOf([&] { (void)readKtx2(bytes, "t.ktx2", kLimits); });
}

struct AssetCase {
    const char* file;
    Ktx2Format format;
    std::vector<int> sides;  // square levels
};

TEST(Ktx2Assets, ConformanceFilesReadWithTheirSizesAndLevels) {
    if (!std::filesystem::exists(kDir)) GTEST_SKIP() << "../shared/assets/ktx2 is absent";
    const AssetCase cases[] = {
        {"output_compressed_BC7_UNORM_40x40.ktx2", Ktx2Format::Bc7Unorm, {40}},
        {"output_compressed_BC7_SRGB_40x40.ktx2", Ktx2Format::Bc7Srgb, {40}},
        {"output_compressed_BC5_UNORM_40x40.ktx2", Ktx2Format::Bc5Unorm, {40}},
        {"output_compressed_levels_8_BC7_SRGB_128x128.ktx2", Ktx2Format::Bc7Srgb, {128, 64, 32, 16, 8, 4}},
        {"output_BC5_UNORM_BLOCK_2D.ktx2", Ktx2Format::Bc5Unorm, {8}},
    };
    for (const AssetCase& c : cases) {
        const Ktx2Texture t = readKtx2(readAll(kDir + c.file), c.file, kLimits);
        EXPECT_EQ(t.format, c.format) << c.file;
        EXPECT_EQ(t.supercompression, 0u) << c.file;
        ASSERT_EQ(t.levels.size(), c.sides.size()) << c.file;
        for (std::size_t l = 0; l < c.sides.size(); ++l) {
            EXPECT_EQ(t.levels[l].width, c.sides[l]) << c.file << " level " << l;
            EXPECT_EQ(t.levels[l].height, c.sides[l]) << c.file << " level " << l;
            EXPECT_EQ(t.levels[l].blocks.size(), bcLevelBytes(c.sides[l], c.sides[l])) << c.file << " level " << l;
        }
    }
}

TEST(Ktx2Assets, TheCubeArrayIsRefusedAsNot2D) {
    if (!std::filesystem::exists(kDir)) GTEST_SKIP() << "../shared/assets/ktx2 is absent";
    const std::string msg = inputErrorOf(
        [&] { (void)readKtx2(readAll(kDir + "data1_BC7_UNORM_BLOCK_2D.ktx2"), "cube.ktx2", kLimits); });
    EXPECT_TRUE(contains(msg, "cube.ktx2: layerCount 2: an array texture")) << msg;
    EXPECT_TRUE(contains(msg, "2D textures only")) << msg;
}

Ktx2Spec bc7(std::uint32_t w, std::uint32_t h, std::uint32_t levels) {
    Ktx2Spec s;
    s.width = w, s.height = h, s.levelCount = levels;
    for (std::uint32_t l = 0; l < std::max(1u, levels); ++l)
        s.levels.push_back(testutil::someBc7Blocks(bcLevelBytes(std::max(1u, w >> l), std::max(1u, h >> l)) / 16, l));
    return s;
}

TEST(Ktx2, AHandMadeFileReadsBackItsLevels) {
    const Ktx2Spec s = bc7(12, 5, 4);  // 12×5, 6×2, 3×1, 1×1
    const Ktx2Texture t = readKtx2(writeKtx2(s), "t.ktx2", kLimits);
    ASSERT_EQ(t.levels.size(), 4u);
    const int sizes[4][2] = {{12, 5}, {6, 2}, {3, 1}, {1, 1}};
    for (int l = 0; l < 4; ++l) {
        EXPECT_EQ(t.levels[l].width, sizes[l][0]);
        EXPECT_EQ(t.levels[l].height, sizes[l][1]);
        EXPECT_EQ(t.levels[l].blocks, s.levels[l]) << "level " << l;
    }
    EXPECT_EQ(t.levels[0].blocks.size(), 3u * 2u * 16u);
}

TEST(Ktx2, LevelCountZeroIsTheOneStoredLevel) {
    const Ktx2Texture t = readKtx2(writeKtx2(bc7(8, 8, 0)), "t.ktx2", kLimits);
    EXPECT_EQ(t.levelCountField, 0u);
    ASSERT_EQ(t.levels.size(), 1u);
    EXPECT_EQ(t.levels[0].width, 8);
}

TEST(Ktx2, ZstandardLevelsDecompress) {
    Ktx2Spec s = bc7(16, 8, 3);
    const std::vector<std::vector<std::uint8_t>> raw = s.levels;
    for (auto& level : s.levels) {
        std::vector<std::uint8_t> packed(ZSTD_compressBound(level.size()));
        const std::size_t n = ZSTD_compress(packed.data(), packed.size(), level.data(), level.size(), 3);
        ASSERT_FALSE(ZSTD_isError(n));
        packed.resize(n);
        s.uncompressed.push_back(level.size());
        level = packed;
    }
    s.scheme = 2;
    s.bytesPlane0 = 0;  // as KTX-Software writes supercompressed files
    const Ktx2Texture t = readKtx2(writeKtx2(s), "t.ktx2", kLimits);
    EXPECT_EQ(t.supercompression, 2u);
    ASSERT_EQ(t.levels.size(), 3u);
    for (int l = 0; l < 3; ++l) EXPECT_EQ(t.levels[l].blocks, raw[l]) << "level " << l;
}

TEST(Ktx2, ZstandardGarbageAndLiesAreRefused) {
    Ktx2Spec s = bc7(8, 8, 1);
    s.scheme = 2;
    s.uncompressed = {s.levels[0].size()};
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "t.ktx2: level 0 (8x8): not a Zstandard frame"));
    // A frame that declares more than the level holds: refused before anything is decompressed.
    std::vector<std::uint8_t> big(1000, 7), packed(ZSTD_compressBound(1000));
    packed.resize(ZSTD_compress(packed.data(), packed.size(), big.data(), big.size(), 1));
    s.levels[0] = packed;
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "the Zstandard frame declares 1000 bytes, expected 64"));
    // A frame whose declared size is right but whose data is cut.
    std::vector<std::uint8_t> raw(64, 3);
    packed.assign(ZSTD_compressBound(64), 0);
    packed.resize(ZSTD_compress(packed.data(), packed.size(), raw.data(), raw.size(), 1));
    packed.resize(packed.size() - 2);
    s.levels[0] = packed;
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "t.ktx2: level 0: Zstandard: ")) << errorOf(writeKtx2(s));
}

TEST(Ktx2, TruncatedFilesAreRefused) {
    const std::vector<std::uint8_t> good = writeKtx2(bc7(8, 8, 2));
    EXPECT_TRUE(contains(errorOf({good.begin(), good.begin() + 40}), "t.ktx2: truncated: 40 bytes"));
    EXPECT_TRUE(contains(errorOf({good.begin(), good.begin() + 100}), "truncated: the level index of 2 levels needs 128"));
    // Cut inside level 0 (the last in the file).
    const std::string msg = errorOf({good.begin(), good.end() - 1});
    EXPECT_TRUE(contains(msg, "t.ktx2: level 0 (8x8): byteOffset")) << msg;
    EXPECT_TRUE(contains(msg, "lies past the end of the file")) << msg;
    EXPECT_TRUE(contains(errorOf({good.begin(), good.begin() + 11}), "not a KTX2 file"));
}

TEST(Ktx2, LevelsPastTheEndOrOfTheWrongLengthAreRefused) {
    std::vector<std::uint8_t> f = writeKtx2(bc7(8, 8, 1));
    testutil::ktx2Put64(f, 80, ~std::uint64_t{0} - 4);  // byteOffset near 2^64: no overflow
    EXPECT_TRUE(contains(errorOf(f), "level 0 (8x8): byteOffset 18446744073709551611 + byteLength 64 lies past the end"));
    f = writeKtx2(bc7(8, 8, 1));
    testutil::ktx2Put64(f, 88, std::uint64_t{1} << 62);  // byteLength
    EXPECT_TRUE(contains(errorOf(f), "lies past the end of the file"));
    Ktx2Spec s = bc7(8, 8, 1);
    s.levels[0].resize(48);
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "level 0 (8x8): uncompressedByteLength 48, expected 64"));
    s.uncompressed = {64};
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "level 0 (8x8): byteLength 48, expected 64"));
}

TEST(Ktx2, HugeSizesAreRefusedBeforeAllocation) {
    Ktx2Spec s = bc7(4, 4, 1);
    s.width = 1u << 30;
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "t.ktx2: 1073741824x4 texels, above the limit of 16384 a side"));
    s.width = 16384, s.height = 16384;  // each side allowed, the product not
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "16384x16384 texels, above the limit"));
    s = bc7(8, 8, 1);
    s.levelCount = 5;  // 8×8 has 4 levels
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "levelCount 5 exceeds the full mip chain of 8x8 (4 levels)"));
    std::vector<std::uint8_t> f = writeKtx2(s);
    testutil::ktx2Put32(f, 40, 0xFFFFFFFF);  // levelCount, patched (the writer would make its index)
    EXPECT_TRUE(contains(errorOf(f), "levelCount 4294967295 exceeds"));
}

TEST(Ktx2, OnlyPlain2DTexturesAreRead) {
    Ktx2Spec s = bc7(8, 8, 1);
    s.faces = 6;
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "t.ktx2: faceCount 6: a cube map; ohref reads 2D textures only"));
    s = bc7(8, 8, 1);
    s.depth = 4;
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "pixelDepth 4: a 3D texture"));
    s = bc7(8, 8, 1);
    s.height = 0;
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "pixelHeight 0: a 1D texture"));
    s = bc7(8, 8, 1);
    s.vkFormat = 37;  // R8G8B8A8_UNORM
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "vkFormat 37 is not supported (ohref reads 145 BC7_UNORM_BLOCK"));
    s = bc7(8, 8, 1);
    s.scheme = 3;
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "supercompressionScheme 3 (ZLIB) is not supported"));
}

TEST(Ktx2, TheDfdMustAgreeWithVkFormat) {
    Ktx2Spec s = bc7(8, 8, 1);
    s.transfer = 1;  // linear, but vkFormat 146 is sRGB
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)),
                         "t.ktx2: DFD: transferFunction 1 does not match vkFormat 146 (BC7_SRGB), expected 2 (sRGB)"));
    s = bc7(8, 8, 1);
    s.vkFormat = 145;  // BC7 UNORM with an sRGB DFD
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "transferFunction 2 does not match vkFormat 145 (BC7_UNORM), expected 1"));
    s = bc7(8, 8, 1);
    s.vkFormat = 141, s.transfer = 1;  // BC5 with a BC7 model
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "DFD: colorModel 134 does not match vkFormat 141 (BC5_UNORM), expected 132"));
    s.model = 132;
    EXPECT_EQ(readKtx2(writeKtx2(s), "t.ktx2", kLimits).format, Ktx2Format::Bc5Unorm);
    s.bytesPlane0 = 8;
    EXPECT_TRUE(contains(errorOf(writeKtx2(s)), "DFD: bytesPlane0 8, expected 16"));
    std::vector<std::uint8_t> f = writeKtx2(bc7(8, 8, 1));
    testutil::ktx2Put32(f, 52, 1u << 30);  // dfdByteLength
    EXPECT_TRUE(contains(errorOf(f), "dfdByteOffset 104 + dfdByteLength 1073741824 lies past the end"));
}

TEST(Ktx2, BasisUniversalIsRefusedWithTheWayOut) {
    Ktx2Spec s = bc7(8, 8, 1);
    s.scheme = 1;
    std::string msg = errorOf(writeKtx2(s));
    EXPECT_TRUE(contains(msg, "t.ktx2: supercompressionScheme 1 (BasisLZ): Basis Universal data")) << msg;
    EXPECT_TRUE(contains(msg, "transcode it to BC7/BC5 KTX2 offline, e.g. with `basisu -unpack`")) << msg;
    s = bc7(8, 8, 1);
    s.vkFormat = 0, s.model = 166;  // UASTC
    msg = errorOf(writeKtx2(s));
    EXPECT_TRUE(contains(msg, "vkFormat 0 with colour model UASTC: Basis Universal data")) << msg;
    EXPECT_TRUE(contains(msg, "`ktx transcode`")) << msg;
}

}  // namespace
}  // namespace ohref::ref
