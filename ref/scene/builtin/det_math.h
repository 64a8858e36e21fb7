// ref/scene/builtin/det_math.h: small deterministic math helpers for the procedural built-ins.
//
// builtin:human (ref/builtin_human*.cpp) and builtin:studio (ref/scene/builtin/builtin_studio.cpp) must give
// the same bits on every machine and with g++ and clang++. IEEE 754 makes +, -, *, / and sqrt
// correctly rounded, but libm's sin/cos/exp/pow are not specified to the last bit and differ
// between glibc, musl, libc++ builds and compiler constant folding. So the built-ins use only
// the basic operations and the polynomials below (evaluated in double, in a fixed order; the
// project builds with -ffp-contract=off so no FMA changes a rounding). Integer hashes replace
// random generators (docs/architecture.md §7). Not for hot render loops: these are for scene generation.
#pragma once

#include <cmath>
#include <cstdint>

namespace ohref::ref::det {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 6.28318530717958647692;

// sin(r) and cos(r) for |r| <= π/4 by their Taylor series up to r^15 / r^14: the first omitted
// term is below (π/4)^17/17! ≈ 2.3e-17, under one double ulp of the result. Horner order fixed.
inline double sinKernel(double r) {
    const double r2 = r * r;
    double p = -1.0 / 1307674368000.0;       // -1/15!
    p = p * r2 + 1.0 / 6227020800.0;         // 1/13!
    p = p * r2 - 1.0 / 39916800.0;           // -1/11!
    p = p * r2 + 1.0 / 362880.0;             // 1/9!
    p = p * r2 - 1.0 / 5040.0;               // -1/7!
    p = p * r2 + 1.0 / 120.0;                // 1/5!
    p = p * r2 - 1.0 / 6.0;                  // -1/3!
    return r + r * (r2 * p);
}

inline double cosKernel(double r) {
    const double r2 = r * r;
    double p = 1.0 / 87178291200.0;          // 1/14!
    p = p * r2 - 1.0 / 479001600.0;          // -1/12!
    p = p * r2 + 1.0 / 3628800.0;            // 1/10!
    p = p * r2 - 1.0 / 40320.0;              // -1/8!
    p = p * r2 + 1.0 / 720.0;                // 1/6!
    p = p * r2 - 1.0 / 24.0;                 // -1/4!
    p = p * r2 + 0.5;                        // 1/2!
    return 1.0 - r2 * p;
}

// Range reduction x = k·π/2 + r with π/2 split in two parts (Cody-Waite): the product k·hi is
// exact for |k| < 2^20, ample for the angles used here (|x| < 1e5). floor is exact in IEEE.
inline void sinCos(double x, double& s, double& c) {
    constexpr double kPiOver2Hi = 1.5707963267341256;   // π/2 rounded to 33 bits
    constexpr double kPiOver2Lo = 6.077100506506192e-11; // π/2 - kPiOver2Hi
    const double k = std::floor(x * (2.0 / kPi) + 0.5);
    const double r = (x - k * kPiOver2Hi) - k * kPiOver2Lo;
    const double sr = sinKernel(r), cr = cosKernel(r);
    const long q = static_cast<long>(k) & 3;
    if (q == 0) { s = sr; c = cr; }
    else if (q == 1) { s = cr; c = -sr; }
    else if (q == 2) { s = -sr; c = -cr; }
    else { s = -cr; c = sr; }
}

inline double sin(double x) { double s, c; sinCos(x, s, c); return s; }
inline double cos(double x) { double s, c; sinCos(x, s, c); return c; }

inline double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

// GLSL smoothstep; exactly 0 at and below e0 and exactly 1 at and above e1 (also when e0 > e1,
// which gives the falling step).
inline double smoothstep(double e0, double e1, double x) {
    const double t = clamp01((x - e0) / (e1 - e0));
    return t * t * (3.0 - 2.0 * t);
}

inline double mix(double a, double b, double t) { return a + (b - a) * t; }

// A compact bump: (1 - q)² for q = (dx/rx)² + (dy/ry)² < 1, else exactly 0. C1 at the rim, peak 1.
inline double bump(double x, double y, double cx, double cy, double rx, double ry) {
    const double dx = (x - cx) / rx, dy = (y - cy) / ry;
    const double q = dx * dx + dy * dy;
    if (q >= 1.0) return 0.0;
    const double a = 1.0 - q;
    return a * a;
}

// A plateau bump: 1 inside `inner` (a fraction of the radius), falling smoothly to 0 at the rim.
inline double plateau(double x, double y, double cx, double cy, double rx, double ry, double inner) {
    const double dx = (x - cx) / rx, dy = (y - cy) / ry;
    const double q = dx * dx + dy * dy;
    if (q >= 1.0) return 0.0;
    return 1.0 - smoothstep(inner, 1.0, std::sqrt(q));
}

// PCG-style integer hash (O'Neill 2014, the "pcg_hash" output permutation), to [0, 1).
inline std::uint32_t hash32(std::uint32_t v) {
    const std::uint32_t state = v * 747796405u + 2891336453u;
    const std::uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

inline double hash01(std::int32_t x, std::int32_t y, std::uint32_t seed) {
    const std::uint32_t h = hash32(static_cast<std::uint32_t>(x) ^ hash32(static_cast<std::uint32_t>(y) + seed * 0x9E3779B9u));
    return static_cast<double>(h >> 8) * (1.0 / 16777216.0);
}

// Value noise on an integer lattice with a smoothstep fade, periodic with `period` cells in x
// (so a texture wrapping in u has no seam). Range [0, 1).
inline double valueNoise(double x, double y, int period, std::uint32_t seed) {
    const double fx = std::floor(x), fy = std::floor(y);
    const double tx = x - fx, ty = y - fy;
    const double sx = tx * tx * (3.0 - 2.0 * tx), sy = ty * ty * (3.0 - 2.0 * ty);
    int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    const auto wrap = [period](int i) { return period > 0 ? ((i % period) + period) % period : i; };
    const int x0 = wrap(ix), x1 = wrap(ix + 1);
    const double a = hash01(x0, iy, seed), b = hash01(x1, iy, seed);
    const double c = hash01(x0, iy + 1, seed), d = hash01(x1, iy + 1, seed);
    return mix(mix(a, b, sx), mix(c, d, sx), sy);
}

}  // namespace ohref::ref::det
