#include "raster/formats.h"

#include <bit>
#include <cmath>

namespace ohref::raster {

std::uint16_t floatToHalfBits(float value, HalfRounding rounding) {
    if (rounding == HalfRounding::NearestEven) return Imath::half(value).bits();  // Imath rounds to nearest even

    // Round toward zero, saturating finite values to ±65504 (0x7BFF).
    const std::uint32_t f = std::bit_cast<std::uint32_t>(value);
    const std::uint16_t sign = static_cast<std::uint16_t>((f >> 16) & 0x8000u);
    const std::uint32_t absBits = f & 0x7FFFFFFFu;
    if (absBits >= 0x7F800000u) return absBits == 0x7F800000u ? sign | 0x7C00u : sign | 0x7E00u;  // INF, NaN
    const float a = std::bit_cast<float>(absBits);
    if (a >= 65504.0f) return sign | 0x7BFFu;
    if (a < 6.103515625e-05f) {
        // Subnormal half: m·2⁻²⁴ with m = floor(a·2²⁴); the scaling by a power of two is exact.
        return sign | static_cast<std::uint16_t>(static_cast<std::uint32_t>(a * 16777216.0f));
    }
    // Normal half: rebias the exponent (127 → 15) and drop the 13 low mantissa bits.
    const std::uint32_t exponent = (absBits >> 23) - 127u + 15u;
    const std::uint32_t mantissa = (absBits >> 13) & 0x3FFu;
    return sign | static_cast<std::uint16_t>((exponent << 10) | mantissa);
}

float halfBitsToFloat(std::uint16_t bits) {
    Imath::half h;
    h.setBits(bits);
    return static_cast<float>(h);
}

std::uint8_t toUnorm8(float value) {
    if (!(value > 0.0f)) return 0;  // also NaN
    if (value >= 1.0f) return 255;
    return static_cast<std::uint8_t>(std::lround(value * 255.0f));
}

std::uint32_t toDepth24(float windowZ) {
    if (!(windowZ > 0.0f)) return 0;
    if (windowZ >= 1.0f) return kDepth24Max;
    // Double: z·(2²⁴ − 1) needs 24 bits of integer and the rounding bit below them.
    return static_cast<std::uint32_t>(std::llround(static_cast<double>(windowZ) * kDepth24Max));
}

float fromDepth24(std::uint32_t code) { return static_cast<float>(static_cast<double>(code) / kDepth24Max); }

}  // namespace ohref::raster
