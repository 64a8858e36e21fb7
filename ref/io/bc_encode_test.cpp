// ohref's BC7 / BC5 encoders: blocks whose bits were worked out by hand from the BPTC / RGTC
// layouts, and whole images through ohref's decoders with their error bounded.
#include "ref/io/bc_encode.h"

#include "ref/io/bc_decode.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace ohref::ref {
namespace {

TEST(Bc7Encode, AFlatBlockHasTheHandWorkedBits) {
    // (10, 20, 30, 255) everywhere. p-bits 0/0 give endpoints (10, 20, 30, 254): error 1 per
    // texel, the least of the four pairs (1/1 gives (9, 19, 29, 255), error 3; the mixed pairs
    // cannot reach 255 and 10 at once, the 4-bit weights lacking 32, so error 1 at best and the
    // earlier pair wins). Mode 6 (bit 6), R0 R1 G0 G1 B0 B1 A0 A1 = 5 5 10 10 15 15 127 127 in
    // 7 bits each, p-bits 0 0, every index 0.
    raster::Rgba8 texels[16];
    std::fill(texels, texels + 16, raster::Rgba8{10, 20, 30, 255});
    std::uint8_t block[16];
    encodeBc7Block(texels, block);
    const std::uint8_t expected[16] = {0xC0, 0x42, 0x41, 0xA1, 0x78, 0x3C, 0xFE, 0x7F, 0, 0, 0, 0, 0, 0, 0, 0};
    EXPECT_TRUE(std::equal(block, block + 16, expected));
}

TEST(Bc7Encode, TheAnchorSwapHasTheHandWorkedBits) {
    // Texel 0 is (254, 254, 254, 254), the rest 0: exact with endpoints 0 → 254 (p-bits 0 0), but
    // texel 0 takes index 15, whose top bit the anchor cannot store, so the endpoints are swapped:
    // R0..A1 = 127 0 127 0 127 0 127 0, p-bits 0 0, texel 0 index 0 (3 bits), the others 15.
    raster::Rgba8 texels[16];
    std::fill(texels, texels + 16, raster::Rgba8{0, 0, 0, 0});
    texels[0] = {254, 254, 254, 254};
    std::uint8_t block[16];
    encodeBc7Block(texels, block);
    const std::uint8_t expected[16] = {0xC0, 0x3F, 0xE0, 0x0F, 0xF8, 0x03, 0xFE, 0x00,
                                       0xF0, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
    EXPECT_TRUE(std::equal(block, block + 16, expected));
    const raster::Image<raster::Rgba8> back = decodeBc7(std::span<const std::uint8_t>(block, 16), 4, 4, "block");
    for (int i = 0; i < 16; ++i) EXPECT_EQ(back.pixels[i], texels[i]) << i;
}

TEST(Bc4Encode, TwoValuesHaveTheHandWorkedBits) {
    // Texels 0..7 are 0, 8..15 are 255: endpoint 0 = 255 (max), 1 = 0 (min); 0 takes index 1,
    // 255 index 0: 3-bit indices 001 × 8 then 000 × 8, LSB first = 0x249249.
    std::uint8_t values[16];
    for (int i = 0; i < 16; ++i) values[i] = i < 8 ? 0 : 255;
    std::uint8_t block[8];
    encodeBc4Block(values, block);
    const std::uint8_t expected[8] = {255, 0, 0x49, 0x92, 0x24, 0, 0, 0};
    EXPECT_TRUE(std::equal(block, block + 8, expected));
}

// A smooth colour image with alpha, of a size that is not a multiple of 4.
raster::Image<raster::Rgba8> smoothImage(int w, int h) {
    raster::Image<raster::Rgba8> img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double u = (x + 0.5) / w, v = (y + 0.5) / h;
            const auto byte = [](double t) { return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(t, 0.0, 1.0))); };
            img.row(y)[x] = {byte(u), byte(v), byte(0.5 + 0.5 * std::sin(6.0 * u + 4.0 * v)), byte(1.0 - 0.5 * u * v)};
        }
    return img;
}

TEST(Bc7Encode, ASmoothImageComesBackClose) {
    const raster::Image<raster::Rgba8> img = smoothImage(67, 45);
    const std::vector<std::uint8_t> blocks = encodeBc7(img);
    ASSERT_EQ(blocks.size(), bcLevelBytes(67, 45));
    const raster::Image<raster::Rgba8> back = decodeBc7(blocks, 67, 45, "image");
    int maxErr = 0;
    double sq = 0;
    for (std::size_t i = 0; i < img.pixels.size(); ++i) {
        const raster::Rgba8 a = img.pixels[i], b = back.pixels[i];
        const int d[4] = {a.r - b.r, a.g - b.g, a.b - b.b, a.a - b.a};
        for (int c : d) maxErr = std::max(maxErr, std::abs(c)), sq += c * c;
    }
    const double rmse = std::sqrt(sq / (4.0 * img.pixels.size()));
    // Measured: max 10, RMSE 2.77 (in bytes). Red runs along x and green along y, so no block's
    // colours lie on one line, which is all mode 6 can store: a block's error is about a quarter
    // of its spread across the line (~15 to 23 codes here).
    EXPECT_LE(maxErr, 11);
    EXPECT_LT(rmse, 3.0);
    EXPECT_EQ(encodeBc7(img), blocks);  // deterministic
}

TEST(Bc7Encode, AOneDimensionalRampIsNearlyExact) {
    // Every channel a function of x alone, so each block's colours lie on a line (alpha falling):
    // only the 7-bit endpoints and the 16 weights limit it.
    raster::Image<raster::Rgba8> img(64, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 64; ++x)
            img.row(y)[x] = {static_cast<std::uint8_t>(4 * x), static_cast<std::uint8_t>(2 * x + 30),
                             static_cast<std::uint8_t>(200 - 3 * x), static_cast<std::uint8_t>(255 - x)};
    const raster::Image<raster::Rgba8> back = decodeBc7(encodeBc7(img), 64, 8, "image");
    int maxErr = 0;
    for (std::size_t i = 0; i < img.pixels.size(); ++i) {
        const raster::Rgba8 a = img.pixels[i], b = back.pixels[i];
        maxErr = std::max({maxErr, std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
    }
    EXPECT_LE(maxErr, 1);
}

TEST(Bc5Encode, EveryTexelIsWithinAFourteenthOfItsBlockRange) {
    // The 8 values split [min, max] into 7 steps, so no texel is further than (max − min)/14.
    const raster::Image<raster::Rgba8> img = smoothImage(30, 19);
    const std::vector<std::uint8_t> blocks = encodeBc5(img);
    const raster::Image<raster::Rgba32f> back = decodeBc5(blocks, 30, 19);
    double worst = 0;
    for (int y = 0; y < 19; ++y)
        for (int x = 0; x < 30; ++x) {
            int lo[2] = {255, 255}, hi[2] = {0, 0};
            for (int yy = y / 4 * 4; yy < std::min(19, y / 4 * 4 + 4); ++yy)
                for (int xx = x / 4 * 4; xx < std::min(30, x / 4 * 4 + 4); ++xx) {
                    const raster::Rgba8 t = img.row(yy)[xx];
                    lo[0] = std::min<int>(lo[0], t.r), hi[0] = std::max<int>(hi[0], t.r);
                    lo[1] = std::min<int>(lo[1], t.g), hi[1] = std::max<int>(hi[1], t.g);
                }
            const raster::Rgba8 t = img.row(y)[x];
            const raster::Rgba32f d = back.row(y)[x];
            const double er = std::abs(d.r * 255.0 - t.r), eg = std::abs(d.g * 255.0 - t.g);
            EXPECT_LE(er, (hi[0] - lo[0]) / 14.0 + 1e-3) << x << "," << y;
            EXPECT_LE(eg, (hi[1] - lo[1]) / 14.0 + 1e-3) << x << "," << y;
            worst = std::max({worst, er, eg});
            EXPECT_EQ(d.b, 0.0f);
            EXPECT_EQ(d.a, 1.0f);
        }
    EXPECT_LT(worst, 3.0);  // measured 2.57: under 37 codes across a block
}

}  // namespace
}  // namespace ohref::ref
