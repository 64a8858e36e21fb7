#include "shading/color.h"

#include <array>
#include <cmath>

namespace ohref::shading {

namespace {

// docs/algorithms.md §7.6 decode, in double: the curve's constants are decimal, and a single rounding
// at the end makes the float result independent of powf's accuracy on the host.
double srgbToLinearD(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// One hex digit's value, or -1.
int hexDigit(char ch) {
    if (ch >= '0' && ch <= '9') return ch - '0';
    if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
    if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
    return -1;
}

// The bytes of "#rrggbb" / "#rrggbbaa" (alpha 255 when absent), or nullopt.
std::optional<std::array<std::uint8_t, 4>> parseHexBytes(std::string_view hex) {
    if ((hex.size() != 7 && hex.size() != 9) || hex[0] != '#') return std::nullopt;
    std::array<std::uint8_t, 4> bytes{0, 0, 0, 255};
    const size_t count = (hex.size() - 1) / 2;
    for (size_t i = 0; i < count; ++i) {
        const int hi = hexDigit(hex[1 + 2 * i]);
        const int lo = hexDigit(hex[2 + 2 * i]);
        if (hi < 0 || lo < 0) return std::nullopt;
        bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
    }
    return bytes;
}

// The 256-entry decode table (docs/algorithms.md §7.6: "GPUs effectively use an exact 256-entry
// table"). A constant of the curve, built once; not state.
const std::array<float, 256>& srgb8Table() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int v = 0; v < 256; ++v) t[v] = static_cast<float>(srgbToLinearD(v / 255.0));
        return t;
    }();
    return table;
}

}  // namespace

float srgbToLinear(float c) {
    return static_cast<float>(srgbToLinearD(c));
}

glm::vec3 srgbToLinear(glm::vec3 c) {
    return {srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b)};
}

// docs/algorithms.md §7.6 encode, in double for the same reason as the decode.
float linearToSrgb(float linear) {
    const double l = linear;
    return static_cast<float>(l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055);
}

float srgb8ToLinear(std::uint8_t v) {
    return srgb8Table()[v];
}

std::optional<glm::vec4> parseHexColor(std::string_view hex) {
    const auto bytes = parseHexBytes(hex);
    if (!bytes) return std::nullopt;
    return glm::vec4((*bytes)[0] / 255.0f, (*bytes)[1] / 255.0f, (*bytes)[2] / 255.0f,
                     (*bytes)[3] / 255.0f);
}

std::optional<glm::vec3> hexToLinear(std::string_view hex) {
    const auto bytes = parseHexBytes(hex);
    if (!bytes) return std::nullopt;
    return glm::vec3(srgb8ToLinear((*bytes)[0]), srgb8ToLinear((*bytes)[1]), srgb8ToLinear((*bytes)[2]));
}

std::optional<glm::vec4> hexToLinearRgba(std::string_view hex) {
    const auto bytes = parseHexBytes(hex);
    if (!bytes) return std::nullopt;
    return glm::vec4(srgb8ToLinear((*bytes)[0]), srgb8ToLinear((*bytes)[1]), srgb8ToLinear((*bytes)[2]),
                     (*bytes)[3] / 255.0f);
}

// Rec. ITU-R BT.709 luma coefficients applied to linear RGB; float, in the shader's order.
float luminanceRec709(glm::vec3 linear) {
    return ((0.2126f * linear.r) + (0.7152f * linear.g)) + (0.0722f * linear.b);
}

}  // namespace ohref::shading
