#include "raster/formats.h"

#include <cmath>

namespace ohref::raster {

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
