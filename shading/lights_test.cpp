#include "shading/lights.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace ohref::shading {
namespace {

// docs/pipeline.md §3, the engine's three lights, in the order key, fill, rim.
const std::array<glm::vec3, 3> kDirections = {glm::vec3(-1.0f, -1.0f, -1.0f), glm::vec3(1.0f, -0.5f, -1.0f),
                                              glm::vec3(0.0f, 0.0f, 1.0f)};
const std::array<std::string_view, 3> kColors = {"#fff5e6", "#e6f0ff", "#ffffff"};
const std::array<float, 3> kIntensities = {1.0f, 0.4f, 0.6f};

// Float rounding of a unit vector from glm::normalize (one sqrt, one divide, one multiply).
constexpr float kUnitTol = 2e-7f;

// The default key light: direction [-1,-1,-1] travels down, so L = (1,1,1)/√3; "#fff5e6" decodes
// by the sRGB curve: 0xf5 = 245 → ((245/255 + 0.055)/1.055)^2.4 = 0.91309865,
// 0xe6 = 230 → 0.79129794, 0xff → 1 (computed in double from docs/algorithms.md §7.6).
TEST(Lights, DefaultKeyLight) {
    const DirectionalLight key = makeDirectionalLight({-1.0f, -1.0f, -1.0f}, "#fff5e6", 1.0f);
    const float invSqrt3 = 0.57735026919f;
    EXPECT_NEAR(key.toLight.x, invSqrt3, kUnitTol);
    EXPECT_NEAR(key.toLight.y, invSqrt3, kUnitTol);
    EXPECT_NEAR(key.toLight.z, invSqrt3, kUnitTol);
    EXPECT_EQ(key.radiance.r, 1.0f);
    EXPECT_NEAR(key.radiance.g, 0.91309865f, 1e-7f);
    EXPECT_NEAR(key.radiance.b, 0.79129794f, 1e-7f);
}

// The default fill: [1, −0.5, −1] has length 1.5, so L = (−2/3, 1/3, 2/3); "#e6f0ff" × 0.4 with
// 0xe6 → 0.79129794 and 0xf0 = 240 → 0.87136712 (double sRGB curve).
TEST(Lights, DefaultFillLight) {
    const DirectionalLight fill = makeDirectionalLight(kDirections[1], kColors[1], kIntensities[1]);
    EXPECT_NEAR(fill.toLight.x, -2.0f / 3.0f, kUnitTol);
    EXPECT_NEAR(fill.toLight.y, 1.0f / 3.0f, kUnitTol);
    EXPECT_NEAR(fill.toLight.z, 2.0f / 3.0f, kUnitTol);
    EXPECT_NEAR(fill.radiance.r, 0.79129794f * 0.4f, 1e-7f);
    EXPECT_NEAR(fill.radiance.g, 0.87136712f * 0.4f, 1e-7f);
    EXPECT_EQ(fill.radiance.b, 0.4f);
}

// The default rim: [0, 0, 1] travels along +Z, so it shines from −Z (behind a character facing
// +Z); exact values: a unit axis normalises to itself, white decodes to exactly 1.
TEST(Lights, DefaultRimLightIsExact) {
    const DirectionalLight rim = makeDirectionalLight(kDirections[2], kColors[2], kIntensities[2]);
    EXPECT_EQ(rim.toLight, glm::vec3(0.0f, 0.0f, -1.0f));
    EXPECT_EQ(rim.radiance, glm::vec3(0.6f));
}

// The rig keeps key, fill, rim in order, each as makeDirectionalLight builds it.
TEST(Lights, RigKeepsOrder) {
    const LightRig rig = makeLightRig(kDirections, kColors, kIntensities);
    for (int i = 0; i < 3; ++i) {
        const DirectionalLight& got = i == 0 ? rig.key : i == 1 ? rig.fill : rig.rim;
        const DirectionalLight one = makeDirectionalLight(kDirections[i], kColors[i], kIntensities[i]);
        EXPECT_EQ(got.toLight, one.toLight) << "light " << i;
        EXPECT_EQ(got.radiance, one.radiance) << "light " << i;
    }
}

// The direction's length does not matter (L is normalised); the intensity scales linearly.
TEST(Lights, LengthIgnoredIntensityScales) {
    const DirectionalLight a = makeDirectionalLight({0.0f, -4.0f, 0.0f}, "#808080", 2.0f);
    const DirectionalLight b = makeDirectionalLight({0.0f, -1.0f, 0.0f}, "#808080", 1.0f);
    EXPECT_EQ(a.toLight, glm::vec3(0.0f, 1.0f, 0.0f));
    EXPECT_EQ(a.toLight, b.toLight);
    EXPECT_EQ(a.radiance, b.radiance * 2.0f);
    // 0x80 = 128 → 0.2158605 (docs/algorithms.md §7.6 test value).
    EXPECT_NEAR(b.radiance.r, 0.2158605f, 1e-7f);
}

// Bad colours, zero or non-finite directions and non-finite intensities are refused, not
// repaired; one bad light refuses the rig.
TEST(Lights, RejectsWhatItCannotUse) {
    const float inf = std::numeric_limits<float>::infinity();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const glm::vec3 down(0.0f, 0.0f, -1.0f);
    EXPECT_THROW(makeDirectionalLight(down, "fff5e6", 1.0f), std::invalid_argument);
    EXPECT_THROW(makeDirectionalLight(down, "#fff5e", 1.0f), std::invalid_argument);
    EXPECT_THROW(makeDirectionalLight(down, "#gggggg", 1.0f), std::invalid_argument);
    EXPECT_THROW(makeDirectionalLight({0.0f, 0.0f, 0.0f}, "#ffffff", 1.0f), std::invalid_argument);
    EXPECT_THROW(makeDirectionalLight({1e-30f, 0.0f, 0.0f}, "#ffffff", 1.0f), std::invalid_argument);  // v·v = 0
    EXPECT_THROW(makeDirectionalLight({1e30f, 1e30f, 0.0f}, "#ffffff", 1.0f), std::invalid_argument);  // v·v = INF
    EXPECT_THROW(makeDirectionalLight({nan, 0.0f, -1.0f}, "#ffffff", 1.0f), std::invalid_argument);
    EXPECT_THROW(makeDirectionalLight({inf, 0.0f, -1.0f}, "#ffffff", 1.0f), std::invalid_argument);
    EXPECT_THROW(makeDirectionalLight(down, "#ffffff", nan), std::invalid_argument);
    EXPECT_THROW(makeLightRig(kDirections, {"#fff5e6", "#e6f0ff", "white"}, kIntensities), std::invalid_argument);
}

// The message names the offending value, for the caller to prefix with its place.
TEST(Lights, MessageNamesTheValue) {
    try {
        makeDirectionalLight({0.0f, 0.0f, -1.0f}, "white", 1.0f);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), "light colour \"white\": expected \"#rrggbb\"");
    }
}

// Intensity 0 is a valid light that contributes nothing; "#rrggbbaa" ignores alpha.
TEST(Lights, ZeroIntensityAndAlphaIgnored) {
    EXPECT_EQ(makeDirectionalLight({0.0f, 0.0f, -1.0f}, "#ffffff", 0.0f).radiance, glm::vec3(0.0f));
    EXPECT_EQ(makeDirectionalLight(kDirections[0], "#fff5e600", 1.0f).radiance,
              makeDirectionalLight(kDirections[0], kColors[0], kIntensities[0]).radiance);
}

}  // namespace
}  // namespace ohref::shading
