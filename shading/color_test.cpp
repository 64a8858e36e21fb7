#include "shading/color.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace ohref::shading {
namespace {

// Tolerance for values quoted to 7-8 significant digits: a few float ulps near 1.
constexpr float kTol = 2e-7f;

// docs/algorithms.md §7.6 decode: c = 0.5 is ((0.5 + 0.055) / 1.055)^2.4 = 0.52607^2.4 = 0.21404114.
TEST(Color, SrgbToLinearHalf) {
    EXPECT_NEAR(srgbToLinear(0.5f), 0.21404114f, kTol);
}

// docs/algorithms.md §7.6: the linear segment below 0.04045 is c / 12.92, and the curve's ends are exact.
TEST(Color, SrgbToLinearLinearSegmentAndEnds) {
    EXPECT_EQ(srgbToLinear(0.0f), 0.0f);
    EXPECT_EQ(srgbToLinear(1.0f), 1.0f);
    EXPECT_NEAR(srgbToLinear(0.04f), 0.04f / 12.92f, 1e-9f);
    // 0.04045 / 12.92 = 0.00313080 and ((0.04045 + 0.055) / 1.055)^2.4 = 0.00313080: continuous.
    EXPECT_NEAR(srgbToLinear(0.04045f), 0.0031308050f, 1e-9f);
}

// docs/algorithms.md §7.6 test values of the 8-bit table: 10, 64, 128, 188, 255.
TEST(Color, Srgb8ToLinearMatchesAlgorithmsTable) {
    EXPECT_NEAR(srgb8ToLinear(10), 0.0030353f, 1e-7f);
    EXPECT_NEAR(srgb8ToLinear(64), 0.0512695f, 1e-7f);
    EXPECT_NEAR(srgb8ToLinear(128), 0.2158605f, 1e-7f);
    EXPECT_NEAR(srgb8ToLinear(188), 0.5028865f, 1e-7f);
    EXPECT_EQ(srgb8ToLinear(255), 1.0f);
    EXPECT_EQ(srgb8ToLinear(0), 0.0f);
}

// Every table entry is the float one-rounding of the double curve at v / 255 (the "exact table").
TEST(Color, Srgb8TableIsSingleRoundingOfCurve) {
    for (int v = 0; v < 256; ++v) {
        const double c = v / 255.0;
        const double exact = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
        EXPECT_EQ(srgb8ToLinear(static_cast<std::uint8_t>(v)), static_cast<float>(exact)) << "v = " << v;
    }
}

// docs/algorithms.md §7.6 encode: 0.18 -> 0.4613561, 0.5 -> 0.7353570; 12.92·l below 0.0031308.
TEST(Color, LinearToSrgbMatchesAlgorithmsValues) {
    EXPECT_NEAR(linearToSrgb(0.18f), 0.4613561f, kTol);
    EXPECT_NEAR(linearToSrgb(0.5f), 0.7353570f, kTol);
    EXPECT_NEAR(linearToSrgb(0.002f), 0.02584f, 1e-8f);
    EXPECT_EQ(linearToSrgb(0.0f), 0.0f);
    EXPECT_NEAR(linearToSrgb(1.0f), 1.0f, 1e-7f);
}

// Decode then encode is the identity up to float rounding, over the whole 8-bit range.
TEST(Color, EncodeInvertsDecode) {
    for (int v = 0; v < 256; ++v) {
        const float c = v / 255.0f;
        EXPECT_NEAR(linearToSrgb(srgbToLinear(c)), c, 3e-7f) << "v = " << v;
    }
}

// "#fff5e6" (the key light): bytes 255, 245, 230 are 1, 0.96078431, 0.90196078 encoded.
TEST(Color, ParseHexColorRrggbb) {
    const auto c = parseHexColor("#fff5e6");
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->r, 1.0f);
    EXPECT_NEAR(c->g, 0.96078431f, kTol);
    EXPECT_NEAR(c->b, 0.90196078f, kTol);
    EXPECT_EQ(c->a, 1.0f);
}

// Digits are case-insensitive, and "#rrggbbaa" carries alpha as byte / 255 (0x80 -> 0.50196078).
TEST(Color, ParseHexColorCaseAndAlpha) {
    const auto lower = parseHexColor("#e6f0ff80");
    const auto upper = parseHexColor("#E6F0FF80");
    ASSERT_TRUE(lower.has_value());
    ASSERT_TRUE(upper.has_value());
    EXPECT_EQ(*lower, *upper);
    EXPECT_EQ(lower->r, 230.0f / 255.0f);
    EXPECT_EQ(lower->g, 240.0f / 255.0f);
    EXPECT_EQ(lower->b, 1.0f);
    EXPECT_NEAR(lower->a, 0.50196078f, kTol);
    EXPECT_EQ(parseHexColor("#000000")->r, 0.0f);
}

// Anything but '#' and 6 or 8 hex digits is rejected.
TEST(Color, ParseHexColorRejectsMalformed) {
    for (const std::string bad : {"fff5e6", "#ff", "#gg0000", "", "#", "#fff", "#fff5e6a", "#fff5e6aa0",
                                  " #fff5e6", "#fff5e6 ", "#ff f5e", "#-12345", "0xfff5e6"})
        EXPECT_FALSE(parseHexColor(bad).has_value()) << '"' << bad << '"';
    EXPECT_FALSE(hexToLinear("#gg0000").has_value());
    EXPECT_FALSE(hexToLinearRgba("fff5e6").has_value());
}

// docs/pipeline.md §1: "#fff5e6" in linear is (1, 0.91309865, 0.79129794):
// ((245/255 + 0.055) / 1.055)^2.4 = 0.9628275^2.4 and ((230/255 + 0.055) / 1.055)^2.4 = 0.9070719^2.4.
TEST(Color, HexToLinearKeyLightColour) {
    const auto c = hexToLinear("#fff5e6");
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->r, 1.0f);
    EXPECT_NEAR(c->g, 0.91309865f, kTol);
    EXPECT_NEAR(c->b, 0.79129794f, kTol);
    // The same through the two-step path, which rounds the encoded value to float first.
    const glm::vec3 twoStep = srgbToLinear(glm::vec3(*parseHexColor("#fff5e6")));
    EXPECT_NEAR(twoStep.g, c->g, 2e-7f);
    EXPECT_NEAR(twoStep.b, c->b, 2e-7f);
}

// The background form: rgb decoded, alpha kept linear; "#rrggbb" means alpha 1.
TEST(Color, HexToLinearRgbaKeepsAlphaLinear) {
    const auto c = hexToLinearRgba("#80808080");
    ASSERT_TRUE(c.has_value());
    EXPECT_NEAR(c->r, 0.21586050f, kTol);  // ((128/255 + 0.055) / 1.055)^2.4
    EXPECT_EQ(c->g, c->r);
    EXPECT_EQ(c->b, c->r);
    EXPECT_EQ(c->a, 128.0f / 255.0f);
    EXPECT_EQ(hexToLinearRgba("#ffffff")->a, 1.0f);
}

// Rec.709: the weights sum to 1 (white has luminance 1) and (0.5, 0.25, 1) gives
// 0.1063 + 0.1788 + 0.0722 = 0.3573.
TEST(Color, LuminanceRec709) {
    EXPECT_NEAR(luminanceRec709(glm::vec3(1.0f)), 1.0f, 1e-7f);
    EXPECT_NEAR(luminanceRec709({0.5f, 0.25f, 1.0f}), 0.3573f, 1e-7f);
    EXPECT_EQ(luminanceRec709({1.0f, 0.0f, 0.0f}), 0.2126f);
    EXPECT_EQ(luminanceRec709({0.0f, 1.0f, 0.0f}), 0.7152f);
    EXPECT_EQ(luminanceRec709({0.0f, 0.0f, 1.0f}), 0.0722f);
}

}  // namespace
}  // namespace ohref::shading
