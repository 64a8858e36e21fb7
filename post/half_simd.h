// post/half_simd.h: rows of fp16 render-target values loaded and stored with the post passes'
// vector code (raster/half_simd-inl.h), dispatched at run time like the passes. The passes use the
// per-target helpers inline; these row forms are what the tests force target by target, and
// what a pass uses to widen or narrow a whole buffer.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ohref::post {

// out[i] = raster::halfBitsToFloat(in[i]) for i < n (exact).
void loadHalfRow(const std::uint16_t* in, float* out, std::size_t n);

// out[i] = raster::Half::fromFloat(in[i]).bits for i < n, under the active store rules.
void storeHalfRow(const float* in, std::uint16_t* out, std::size_t n);

}  // namespace ohref::post
