// post/fxaa_simd.h: the vector form of FXAA's early exit (post/fxaa.h), lanes = consecutive pixels
// of a row, dispatched at run time to the best Highway target the CPU has (raster/simd_targets.h).
//
// Most pixels of a frame take the shader's early exit (too little local contrast): their result is
// the centre fetch rgbyM. This computes, for a run of a row, the centre fetch (all four channels)
// and the four direct neighbours' luma, and the early-exit test, with the scalar shader's bits on
// every target: each bilinear fetch is the scalar footprint's (post/fxaa.cpp axisFootprint, the
// texel indices and fractions taken from per-column and per-row tables the scalar code fills),
// the same weights and eq. 3.23 sum order, code/255 as a correctly rounded division, no FMA, and
// min/max as std::min/std::max's selects (not the CPU's min/max, which differ on a NaN). The
// pixels that do not exit, and every store, stay with the scalar code (post/fxaa.cpp).
#pragma once

#include "raster/image.h"

#include <cstdint>

namespace ohref::post {

// Pixels per call; the column tables hold kFxaaColumnPadding entries past the last column
// (index 0, fraction 0), so a vector's lanes past the row's end fetch a valid texel.
inline constexpr int kFxaaChunk = 256;
inline constexpr int kFxaaColumnPadding = 64;

// One axis of the bilinear footprints of a fetch offset (−1, 0, +1, at index offset + 1): the two
// clamped texel indices and the fraction; per column for x, per row for y (image rows, mapped
// from GL's).
struct FxaaColumns {
    const std::int32_t* i0[3];
    const std::int32_t* i1[3];
    const float* frac[3];
};
struct FxaaRowFootprint {
    const raster::Rgba8* row0;
    const raster::Rgba8* row1;
    float frac;
};

struct FxaaEarlyExitArgs {
    FxaaColumns columns;
    FxaaRowFootprint rows[3];  // GL offset oy = −1, 0, +1
    float edgeThreshold, edgeThresholdMin;
    bool lumaFromGreen;
};

// What a run gives: exit[i] = 1 where pixel x0 + i takes the early exit, else 0, and its centre
// fetch rgbyM as raster::toUnorm8 codes (post/unorm8_simd-inl.h under the default ties rule, the
// scalar store otherwise): the pixel's output when it exits.
struct FxaaEarlyExitRun {
    std::uint8_t exit[kFxaaChunk];
    raster::Rgba8 stored[kFxaaChunk];
};

// Pixels [x0, x0 + n) of the row, n ≤ kFxaaChunk.
void fxaaEarlyExitSimd(const FxaaEarlyExitArgs& args, int x0, int n, FxaaEarlyExitRun& run);

}  // namespace ohref::post
