// BC7 through OpenImageIO's DDS reader and BC5 by the specification's interpolation, against
// values worked out independently of ohref's code.
#include "ref/io/bc_decode.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

namespace ohref::ref {
namespace {

struct Bc7Case {
    int mode;
    std::uint8_t block[16];
    int texels[16][4];  // x + 4y, RGBA
};

// Made by a small Python script written for this test from the Khronos Data Format
// Specification's BPTC section alone (it shares no code with ohref or bcdec): it draws random
// fields for each mode (partition 0; modes 4 and 5 with several rotations, mode 4 with both
// index selections), packs them LSB first into the block, and decodes them by the spec:
// endpoints extended by their p-bit and expanded to 8 bits by bit replication, texels
// ((64 − w)·e0 + w·e1 + 32) >> 6 with the 2-, 3- and 4-bit weight tables, anchor indices one bit
// shorter (texel 0; 15 for the second subset of 2; 3 and 15 for 3), then the rotation.
// The cases, in order: modes 0, 1, 2, 3, 4 (rotation 0, isb 0), 4 (rotation 1, isb 1),
// 4 (rotation 3), 5, 5 (rotation 2), 6, 7.
const Bc7Case kBc7Cases[] = {
#include "ref/io/bc7_cases.inc"
};

TEST(Bc7, EveryModeDecodesAsTheSpecificationComputes) {
    int modesSeen = 0;
    for (const Bc7Case& c : kBc7Cases) {
        const raster::Image<raster::Rgba8> img = decodeBc7(std::span<const std::uint8_t>(c.block, 16), 4, 4, "block");
        ASSERT_EQ(img.width, 4);
        ASSERT_EQ(img.height, 4);
        for (int i = 0; i < 16; ++i) {
            const raster::Rgba8 t = img.pixels[i];
            const std::array<int, 4> want{c.texels[i][0], c.texels[i][1], c.texels[i][2], c.texels[i][3]};
            EXPECT_EQ((std::array<int, 4>{t.r, t.g, t.b, t.a}), want) << "mode " << c.mode << " texel " << i;
        }
        modesSeen |= 1 << c.mode;
    }
    EXPECT_EQ(modesSeen, 0xFF);
}

// Mode 6, by hand: 7-bit endpoints (10, 20, 30, 40) with p-bit 0 and (100, 75, 50, 25) with
// p-bit 1, so the 8-bit endpoints are 2v + p; texel 0 has index 0, texel 5 index 8, the others 15.
TEST(Bc7, Mode6ByHand) {
    // Fields LSB first: mode 6 (0000001), R0 R1 G0 G1 B0 B1 A0 A1 (7 bits each), P0 P1, then
    // 16 indices: texel 0 3 bits, the others 4 bits.
    std::vector<std::pair<std::uint32_t, int>> fields = {{1u << 6, 7}, {10, 7}, {100, 7}, {20, 7}, {75, 7},
                                                         {30, 7},      {50, 7}, {40, 7},  {25, 7}, {0, 1},
                                                         {1, 1},       {0, 3}};
    for (int i = 1; i < 16; ++i) fields.push_back({i == 5 ? 8u : 15u, 4});
    std::array<std::uint8_t, 16> block{};
    int at = 0;
    for (const auto& [value, bits] : fields)
        for (int b = 0; b < bits; ++b, ++at)
            if (value >> b & 1) block[at / 8] |= static_cast<std::uint8_t>(1 << (at % 8));
    ASSERT_EQ(at, 128);
    const raster::Image<raster::Rgba8> img = decodeBc7(block, 4, 4, "block");
    // e0 = 2v + 0 = (20, 40, 60, 80); e1 = 2v + 1 = (201, 151, 101, 51).
    const raster::Rgba8 t0 = img.pixels[0], t1 = img.pixels[1], t5 = img.pixels[5];
    EXPECT_EQ((std::array<int, 4>{t0.r, t0.g, t0.b, t0.a}), (std::array<int, 4>{20, 40, 60, 80}));
    EXPECT_EQ((std::array<int, 4>{t1.r, t1.g, t1.b, t1.a}), (std::array<int, 4>{201, 151, 101, 51}));
    // Index 8, weight 34: ((64 − 34)·e0 + 34·e1 + 32) >> 6 = (30·20 + 34·201 + 32) >> 6 = 7466 >> 6 = 116,
    // (30·40 + 34·151 + 32) >> 6 = 6366 >> 6 = 99, (1800 + 3434 + 32) >> 6 = 82, (2400 + 1734 + 32) >> 6 = 65.
    EXPECT_EQ((std::array<int, 4>{t5.r, t5.g, t5.b, t5.a}), (std::array<int, 4>{116, 99, 82, 65}));
}

TEST(Bc7, PartialBlocksAreCroppedAndBlocksAreRowMajor) {
    // 6×5 texels: 2×2 blocks; each block a mode-6 block of one colour (all indices 0) whose
    // red is the block's number.
    std::vector<std::uint8_t> blocks(bcLevelBytes(6, 5), 0);
    ASSERT_EQ(blocks.size(), 64u);
    for (int b = 0; b < 4; ++b) {
        std::uint8_t* k = blocks.data() + 16 * b;
        k[0] = 0x40;                                          // mode 6
        k[0] |= static_cast<std::uint8_t>((b * 10) << 7);     // R0 bit 0 at bit 7
        k[1] = static_cast<std::uint8_t>((b * 10) >> 1);      // R0 bits 1..6 at bits 8..13
    }
    const raster::Image<raster::Rgba8> img = decodeBc7(blocks, 6, 5, "level");
    ASSERT_EQ(img.width, 6);
    ASSERT_EQ(img.height, 5);
    // Red is 2·R0 (p-bit 0): 0, 20, 40, 60 for blocks (0,0), (1,0), (0,1), (1,1).
    EXPECT_EQ(img.row(0)[0].r, 0);
    EXPECT_EQ(img.row(3)[5].r, 20);
    EXPECT_EQ(img.row(4)[0].r, 40);
    EXPECT_EQ(img.row(4)[5].r, 60);
}

// Packs 16 3-bit indices (texel x + 4y) after two endpoints.
void putBc4(std::uint8_t* out, int c0, int c1, const std::array<int, 16>& idx) {
    out[0] = static_cast<std::uint8_t>(c0);
    out[1] = static_cast<std::uint8_t>(c1);
    std::uint64_t bits = 0;
    for (int i = 0; i < 16; ++i) bits |= static_cast<std::uint64_t>(idx[i]) << (3 * i);
    for (int i = 0; i < 6; ++i) out[2 + i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

TEST(Bc5, BothModesInterpolateInRealArithmetic) {
    std::array<std::uint8_t, 16> block{};
    std::array<int, 16> idx{};
    for (int i = 0; i < 16; ++i) idx[i] = i % 8;
    putBc4(block.data(), 200, 100, idx);     // red: 8-value mode (200 > 100)
    putBc4(block.data() + 8, 50, 250, idx);  // green: 6-value mode (50 ≤ 250)
    const raster::Image<raster::Rgba32f> img = decodeBc5(block, 4, 4);
    // Red, by hand: codes 0 and 1 are the endpoints, code k + 1 is ((7 − k)·200 + k·100) / 7,
    // over 255: numerators 1300, 1200, 1100, 1000, 900, 800 over 7·255 = 1785.
    const float red[8] = {200.0f / 255.0f, 100.0f / 255.0f, static_cast<float>(1300.0 / 1785.0),
                          static_cast<float>(1200.0 / 1785.0), static_cast<float>(1100.0 / 1785.0),
                          static_cast<float>(1000.0 / 1785.0), static_cast<float>(900.0 / 1785.0),
                          static_cast<float>(800.0 / 1785.0)};
    // Green: code k + 1 is ((5 − k)·50 + k·250) / 5 for k = 1..4: 450, 650, 850, 1050 over
    // 5·255 = 1275; code 6 is 0 and code 7 is 1.
    const float green[8] = {50.0f / 255.0f, 250.0f / 255.0f, static_cast<float>(450.0 / 1275.0),
                            static_cast<float>(650.0 / 1275.0), static_cast<float>(850.0 / 1275.0),
                            static_cast<float>(1050.0 / 1275.0), 0.0f, 1.0f};
    for (int i = 0; i < 16; ++i) {
        EXPECT_EQ(img.pixels[i].r, red[i % 8]) << "texel " << i;
        EXPECT_EQ(img.pixels[i].g, green[i % 8]) << "texel " << i;
        EXPECT_EQ(img.pixels[i].b, 0.0f);
        EXPECT_EQ(img.pixels[i].a, 1.0f);
    }
    // The spec's value is not the 8-bit rounding of it: code 2 of red is 185.714…/255, which an
    // 8-bit decoder stores as 186/255.
    EXPECT_NE(img.pixels[2].r, 186.0f / 255.0f);
}

TEST(Bc5, EqualEndpointsUseTheSixValueMode) {
    std::array<std::uint8_t, 16> block{};
    std::array<int, 16> idx{};
    idx[0] = 6, idx[1] = 7, idx[2] = 3;
    putBc4(block.data(), 90, 90, idx);
    putBc4(block.data() + 8, 0, 0, idx);
    const raster::Image<raster::Rgba32f> img = decodeBc5(block, 4, 4);
    EXPECT_EQ(img.pixels[0].r, 0.0f);
    EXPECT_EQ(img.pixels[1].r, 1.0f);
    EXPECT_EQ(img.pixels[2].r, static_cast<float>(450.0 / 1275.0));  // (3·90 + 2·90) / 5 = 90
    EXPECT_EQ(img.pixels[3].r, 90.0f / 255.0f);
}

TEST(Bc5, PartialBlocksAreCropped) {
    std::vector<std::uint8_t> blocks(bcLevelBytes(5, 1), 0);
    ASSERT_EQ(blocks.size(), 32u);
    putBc4(blocks.data(), 10, 0, {});
    putBc4(blocks.data() + 16, 20, 0, {});
    const raster::Image<raster::Rgba32f> img = decodeBc5(blocks, 5, 1);
    ASSERT_EQ(img.pixels.size(), 5u);
    EXPECT_EQ(img.pixels[3].r, 10.0f / 255.0f);
    EXPECT_EQ(img.pixels[4].r, 20.0f / 255.0f);
}

}  // namespace
}  // namespace ohref::ref
