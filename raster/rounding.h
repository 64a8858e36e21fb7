// raster/rounding.h: std::llround's value, inline. The window-coordinate snap and the 24-bit
// depth store round a double per vertex and per covered pixel; std::llround is a libm call.
#pragma once

#include <cmath>
#include <cstdint>

namespace ohref::raster {

// std::llround(x): the nearest integer, halves away from zero. Within ±2⁶² the truncation t is
// exact and so is x − t (the fraction's bits are x's own); beyond, and for NaN and ±INF, the libm
// call as before.
inline std::int64_t roundHalfAway(double x) {
    if (!(std::fabs(x) < 0x1p62)) return std::llround(x);
    const auto t = static_cast<std::int64_t>(x);
    const double f = x - static_cast<double>(t);
    return t + (f >= 0.5 ? 1 : 0) - (f <= -0.5 ? 1 : 0);
}

}  // namespace ohref::raster
