#include "post/upscale.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

namespace ohref::post {
namespace {

using raster::Image;
using raster::Rgba8;

// docs/pipeline.md §5.7 with docs/algorithms.md §7.5: a 2×2 image upscaled to 4×4. Destination centres
// map to x_s = −0.25, 0.25, 0.75, 1.25, so the weights are (clamped) 0, ¼, ¾, 1 along each axis;
// red t00 = 0, t10 = 255, t01 = 100, t11 = 200 gives, by hand, e.g. (1, 1): top 63.75, bottom
// 125, 0.75·63.75 + 0.25·125 = 79.0625 → 79. No value is within 0.06 of a rounding boundary.
TEST(Upscale, TwoByTwoToFourByFourHandValues) {
    Image<Rgba8> src(2, 2);
    src(0, 0) = {0, 10, 0, 0};
    src(1, 0) = {255, 10, 0, 0};
    src(0, 1) = {100, 10, 0, 0};
    src(1, 1) = {200, 10, 0, 0};
    Image<Rgba8> dst(4, 4);
    upscaleBilinear(std::as_const(src).view(), dst.view(), false);
    const std::uint8_t red[4][4] = {{0, 64, 191, 255}, {25, 79, 187, 241}, {75, 110, 179, 214}, {100, 125, 175, 200}};
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            EXPECT_EQ(dst(x, y).r, red[y][x]) << "pixel (" << x << ", " << y << ")";
            EXPECT_EQ(dst(x, y).g, 10) << "constant channel at (" << x << ", " << y << ")";
            EXPECT_EQ(dst(x, y).a, 0) << "alpha filtered when not opaque, (" << x << ", " << y << ")";
        }
}

// Equal sizes: an exact copy, alpha included unless opaque, which writes 255.
TEST(Upscale, EqualSizesCopy) {
    Image<Rgba8> src(5, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x)
            src(x, y) = {static_cast<std::uint8_t>(x * 51), static_cast<std::uint8_t>(y * 97 + x),
                         static_cast<std::uint8_t>(255 - x * y), static_cast<std::uint8_t>(x * 13 + y * 7)};
    Image<Rgba8> copy(5, 3), opaque(5, 3);
    upscaleBilinear(std::as_const(src).view(), copy.view(), false);
    upscaleBilinear(std::as_const(src).view(), opaque.view(), true);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            EXPECT_EQ(copy(x, y), src(x, y)) << "pixel (" << x << ", " << y << ")";
            const Rgba8 want{src(x, y).r, src(x, y).g, src(x, y).b, 255};
            EXPECT_EQ(opaque(x, y), want) << "pixel (" << x << ", " << y << ")";
        }
}

// §9.1: the canvas has alpha 1; opaque upscaling writes 255 whatever the LDR alpha (the luma) was,
// and a constant colour stays constant at any scale (mix of equal codes).
TEST(Upscale, OpaqueAlphaAndConstantColour) {
    Image<Rgba8> src(3, 2, Rgba8{17, 128, 250, 40});
    Image<Rgba8> dst(7, 5);
    upscaleBilinear(std::as_const(src).view(), dst.view(), true);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x) EXPECT_EQ(dst(x, y), (Rgba8{17, 128, 250, 255})) << "pixel (" << x << ", " << y << ")";
}

}  // namespace
}  // namespace ohref::post
