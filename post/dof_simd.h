// post/dof_simd.h: the vector form of the DoF gather (post/dof.h), lanes = consecutive pixels of a
// row, dispatched at run time to the best Highway target the CPU has (raster/simd_targets.h).
//
// Same bits as the scalar gather (dofReference) on every target: each lane does the scalar
// pixel's float32 operations in tap order (no FMA, -ffp-contract=off), a tap whose nearest pixel
// is not background leaves the lane's sum and weight untouched (a select, not an add of 0, so a
// −0 sum stays −0), the fetches are gathers of the same texels, and the store is
// raster::Half::fromFloat (raster/half_simd-inl.h). The CoC is the scalar circleOfConfusion, per pixel.
#pragma once

#include "post/dof.h"

#include <cstddef>
#include <cstdint>

namespace ohref::post {

// Planes are width × height, row-major, tightly packed; the CoC plane is followed by
// kDofPlanePadding zeros (a vector's lanes past the last pixel read 0: nothing to gather).
inline constexpr int kDofPlanePadding = 64;

struct DofRowArgs {
    const float* r;  // hdrIn as float32 planes (exact)
    const float* g;
    const float* b;
    const float* a;
    // Per pixel: the CoC of a background pixel (finite, ≥ 0: maxBlur·saturate), −1 on character
    // pixels; coc ≥ 0 is the background test of a tap's nearest pixel.
    const float* coc;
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
