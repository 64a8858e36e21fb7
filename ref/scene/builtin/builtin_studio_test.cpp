// ref/scene/builtin/builtin_studio_test.cpp: builtin:studio's size, range and light placement.
#include "ref/scene/builtin/builtin_studio.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace ohref::ref {
namespace {

// The pixel a direction maps to by docs/algorithms.md §9.8 (libm is fine in a test).
raster::Rgb32f lookup(const EnvironmentImage& env, double dx, double dy, double dz) {
    const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
    dx /= len, dy /= len, dz /= len;
    const double pi = 3.14159265358979323846;
    const double u = 0.5 + std::atan2(dz, dx) / (2.0 * pi), v = std::acos(dy) / pi;
    const int x = std::min(env.width - 1, static_cast<int>(u * env.width));
    const int y = std::min(env.height - 1, static_cast<int>(v * env.height));
    return env(x, y);
}

double luminance(const raster::Rgb32f& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

// environment.h: equirectangular 2:1, linear radiance: finite, non-negative, HDR peaks.
TEST(BuiltinStudio, SizeRangeAndPeak) {
    const EnvironmentImage env = builtinStudio(256);
    ASSERT_EQ(env.width, 256);
    ASSERT_EQ(env.height, 128);
    float peak = 0.0f, low = 1e9f;
    for (const raster::Rgb32f& p : env.pixels) {
        for (float c : {p.r, p.g, p.b}) {
            ASSERT_TRUE(std::isfinite(c));
            ASSERT_GE(c, 0.0f);
            peak = std::max(peak, c);
            low = std::min(low, c);
        }
    }
    EXPECT_GT(peak, 3.0f);
    EXPECT_LT(peak, 10.0f);
    EXPECT_GE(low, 0.012f);  // the dim room, never black
}

// The key soft box sits where the default key light comes from, -(-1,-1,-1); the rim box
// behind (-Z); the strip where the fill comes from, (-1, 0.5, 1).
TEST(BuiltinStudio, LightsWhereTheDefaultLightsComeFrom) {
    const EnvironmentImage env = builtinStudio(512);
    EXPECT_GT(luminance(lookup(env, 1, 1, 1)), 3.0);
    EXPECT_GT(luminance(lookup(env, 0, 0.35, -1)), 2.0);
    EXPECT_GT(luminance(lookup(env, -1, 0.5, 1)), 1.5);
    // Away from the boxes: the room only.
    EXPECT_LT(luminance(lookup(env, -1, 0.2, -0.3)), 0.35);
}

// Vertical gradient: brighter overhead than at the horizon, darkest at the floor.
TEST(BuiltinStudio, DownIsDimmerThanUp) {
    const EnvironmentImage env = builtinStudio(256);
    const double up = luminance(lookup(env, 0.01, 1, 0)), horizon = luminance(lookup(env, -1, 0, -0.3)),
                 down = luminance(lookup(env, 0.01, -1, 0));
    EXPECT_GT(up, horizon);
    EXPECT_GT(horizon, down);
    EXPECT_NEAR(down, 0.015, 0.003);
}

// Determinism: the same bits twice (the CI compares g++ and clang++ builds too).
TEST(BuiltinStudio, Deterministic) {
    const EnvironmentImage a = builtinStudio(128), b = builtinStudio(128);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(raster::Rgb32f)), 0);
}

TEST(BuiltinStudio, RejectsOddWidth) { EXPECT_THROW(builtinStudio(7), std::invalid_argument); }

}  // namespace
}  // namespace ohref::ref
