// post/unorm8_simd.h: a row of RGBA8 channel stores (raster::toUnorm8) with the post passes'
// vector code (post/unorm8_simd-inl.h), dispatched at run time like the passes: what the tests
// force target by target (FXAA uses the per-target helper inline).
#pragma once

#include <cstddef>
#include <cstdint>

namespace ohref::post {

// out[i] = raster::toUnorm8(in[i]) for i < n, under the active ties rule (a vector under the
// default, the scalar conversion otherwise).
void storeUnorm8Row(const float* in, std::uint8_t* out, std::size_t n);

}  // namespace ohref::post
