// post/resolve_test.cpp: the supersampled resolve (post/resolve.h): a block's mean in float32, one
// fp16 store that rounds toward zero; the view depth of each block's centre sample.
#include "post/resolve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

namespace ohref::post {
namespace {

using raster::Half;
using raster::Image;
using raster::Rgba16f;

Rgba16f rgba(float r, float g, float b, float a) {
    return {Half::fromFloat(r), Half::fromFloat(g), Half::fromFloat(b), Half::fromFloat(a)};
}

// A 2×2 block of 1, 1 + u, 1 + u, 1 + u (u = 2⁻¹⁰, one fp16 ulp at 1): the float32 mean is
// 1 + 0.75u, which an fp16 store rounds toward zero to 1 (round to nearest would give 1 + u); the
// same toward zero for the negative block, and alpha is averaged like the colour.
TEST(Resolve, TwoByTwoBlockIsTheFloatMeanRoundedTowardZero) {
    const float u = std::ldexp(1.0f, -10);
    Image<Rgba16f> src(2, 2);
    src(0, 0) = rgba(1.0f, -1.0f, 0.0f, 1.0f);
    src(1, 0) = rgba(1.0f + u, -(1.0f + u), 4.0f, 0.0f);
    src(0, 1) = rgba(1.0f + u, -(1.0f + u), 0.0f, 1.0f);
    src(1, 1) = rgba(1.0f + u, -(1.0f + u), 0.0f, 0.0f);
    Image<Rgba16f> dst(1, 1);
    resolveBlocks(2, std::as_const(src).view(), dst.view());
    EXPECT_EQ(dst(0, 0).r.bits, Half::fromFloat(1.0f).bits);
    EXPECT_EQ(dst(0, 0).r.toFloat(), 1.0f);
    EXPECT_EQ(dst(0, 0).g.toFloat(), -1.0f);
    EXPECT_EQ(dst(0, 0).b.toFloat(), 1.0f);
    EXPECT_EQ(dst(0, 0).a.toFloat(), 0.5f);
}

// Each block of a 3×3 supersampled 2×1 image resolves to its own mean.
TEST(Resolve, EachBlockIsItsOwn) {
    Image<Rgba16f> src(6, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 6; ++x) src(x, y) = rgba(x < 3 ? 2.0f : 8.0f, static_cast<float>(y), 0.0f, 1.0f);
    Image<Rgba16f> dst(2, 1);
    resolveBlocks(3, std::as_const(src).view(), dst.view());
    EXPECT_EQ(dst(0, 0).r.toFloat(), 2.0f);
    EXPECT_EQ(dst(1, 0).r.toFloat(), 8.0f);
    EXPECT_EQ(dst(0, 0).g.toFloat(), 1.0f);  // (0 + 1 + 2)·3/9
    EXPECT_EQ(dst(1, 0).a.toFloat(), 1.0f);
}

// The view depth is not averaged: each block gives its centre sample (⌊K/2⌋, ⌊K/2⌋).
TEST(Resolve, CentresAreTheBlocksCentreSamples) {
    for (int k : {2, 3}) {
        Image<float> src(2 * k, k);
        for (int y = 0; y < k; ++y)
            for (int x = 0; x < 2 * k; ++x) src(x, y) = static_cast<float>(100 * y + x);
        Image<float> dst(2, 1);
        resolveCentres(k, std::as_const(src).view(), dst.view());
        EXPECT_EQ(dst(0, 0), src(k / 2, k / 2)) << k;
        EXPECT_EQ(dst(1, 0), src(k + k / 2, k / 2)) << k;
    }
}

// K = 1 is the identity.
TEST(Resolve, OneIsACopy) {
    Image<Rgba16f> src(3, 2);
    for (int i = 0; i < 6; ++i) src.pixels[i] = rgba(0.1f * static_cast<float>(i), 1.0f, -2.0f, 0.25f);
    Image<Rgba16f> dst(3, 2);
    resolveBlocks(1, std::as_const(src).view(), dst.view());
    for (int i = 0; i < 6; ++i) EXPECT_EQ(dst.pixels[i].r.bits, src.pixels[i].r.bits);
}

}  // namespace
}  // namespace ohref::post
