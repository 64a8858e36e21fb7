// post/sss_simd.h: the vector form of one SSSSBlurPS pass row (post/sss.h), lanes = consecutive
// pixels of a row, dispatched at run time to the best Highway target the CPU has (SSE4, AVX2,
// AVX-512; the one-lane scalar target as the portable fallback, raster/simd_targets.h).
//
// Same bits as the scalar pass (sssBlurPassReference) on every target: each lane does the scalar
// pixel's float32 operations in its order (no FMA, -ffp-contract=off, IEEE min/max only where the
// scalar clamp sees no NaN), the texel fetches are gathers of the same texels, and the store is
// raster::Half::fromFloat (raster/half_simd-inl.h). Inputs are planes built once per pass
// (sssBlurPass): r, g, b of the pass's input, and `depth`, the view depth on skin pixels and
// kSssNotSkin elsewhere, so one gather answers both "is the texel skin" and "what is its depth"
// (a skin pixel's depth is checked finite and > 0 while the planes are built).
#pragma once

#include "raster/formats.h"

#include <cstddef>
#include <cstdint>

namespace ohref::post {

// The depth plane's value on non-skin pixels: any value ≤ 0 would do, as skin depths are > 0.
inline constexpr float kSssNotSkin = -1.0f;

// What one row of a pass needs. Planes are width × height floats, row-major, tightly packed,
// followed by at least kSssPlanePadding floats of kSssNotSkin (a vector's lanes past the last
// column read there and are never stored).
inline constexpr int kSssPlanePadding = 64;

struct SssRowArgs {
    const float* r;
    const float* g;
    const float* b;
    const float* depth;
    int width, height;
    const float* weightR;  // the kernel (sssKernel): per-tap channel weights and offsets, `taps` each
    const float* weightG;
    const float* weightB;
    const float* offset;
    int taps;
    float sssWidth, d2pw;
    float followScale;  // (kSssFollowSurfaceScale·d2pw)·sssWidth, sssFollowSurface's first products
    bool followSurface, vertical;
    const raster::Rgb16f* in;  // the pass's input (non-skin pixels are copied from it)
    std::ptrdiff_t inStride;
    raster::Rgb16f* out;
    std::ptrdiff_t outStride;
};

// Row y of the pass: skin pixels blurred, every other pixel copied from args.in.
void sssBlurRowSimd(const SssRowArgs& args, int y);

}  // namespace ohref::post
