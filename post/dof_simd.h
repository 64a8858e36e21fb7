// post/dof_simd.h: the vector form of the DoF gather (post/dof.h), lanes = consecutive pixels of a
// row, dispatched at run time to the best Highway target the CPU has (post/simd_targets.h).
//
// Same bits as the scalar gather (dofReference) on every target: each lane does the scalar
// pixel's float32 operations in tap order (no FMA, -ffp-contract=off), a tap whose nearest pixel
// is not background leaves the lane's sum and weight untouched (a select, not an add of 0, so a
// −0 sum stays −0), the fetches are gathers of the same texels, and the store is
// raster::Half::fromFloat (post/half_simd-inl.h). The CoC is the scalar circleOfConfusion, per pixel.
#pragma once

#include "post/dof.h"

#include <cstddef>
#include <cstdint>

namespace ohref::post {

// Planes are width × height, row-major, tightly packed, followed by kDofPlanePadding zeros.
inline constexpr int kDofPlanePadding = 64;

struct DofRowArgs {
    const float* r;  // hdrIn as float32 planes (exact)
    const float* g;
    const float* b;
    const float* a;
    const std::int32_t* background;  // backgroundMask as 0/1
    const float* coc;                // per pixel: the CoC of a background pixel, 0 elsewhere
    int width, height;
    const float* radius;  // the unit spiral (kDofTaps each)
    const float* cosTheta;
    const float* sinTheta;
    const raster::Rgba16f* in;  // pixels with coc 0 (or not > 0) are copied from it
    std::ptrdiff_t inStride;
    raster::Rgba16f* out;
    std::ptrdiff_t outStride;
};

// Row y of the pass.
void dofRowSimd(const DofRowArgs& args, int y);

}  // namespace ohref::post
