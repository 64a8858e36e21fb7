// post/half_simd.cpp: post/half_simd.h, compiled once per Highway target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "post/half_simd.cpp"
#include "raster/simd_targets.h"  // before Highway: which targets are compiled
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "raster/half_simd-inl.h"
#include "post/half_simd.h"

HWY_BEFORE_NAMESPACE();
namespace ohref::post::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using raster::HWY_NAMESPACE::storeHalves;
using raster::HWY_NAMESPACE::loadHalves;

void LoadHalfRow(const std::uint16_t* in, float* out, std::size_t n) {
    const hn::ScalableTag<float> df;
    const std::size_t lanes = hn::Lanes(df);
    std::size_t i = 0;
    for (; i + lanes <= n; i += lanes) hn::StoreU(loadHalves(df, in + i), df, out + i);
    for (; i < n; ++i) out[i] = raster::halfBitsToFloat(in[i]);
}

void StoreHalfRow(const float* in, std::uint16_t* out, std::size_t n) {
    const hn::ScalableTag<float> df;
    const std::size_t lanes = hn::Lanes(df);
    std::size_t i = 0;
    for (; i + lanes <= n; i += lanes) storeHalves(df, hn::LoadU(df, in + i), out + i);
    for (; i < n; ++i) out[i] = raster::Half::fromFloat(in[i]).bits;
}

}  // namespace ohref::post::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ohref::post {

HWY_EXPORT(LoadHalfRow);
HWY_EXPORT(StoreHalfRow);

void loadHalfRow(const std::uint16_t* in, float* out, std::size_t n) { HWY_DYNAMIC_DISPATCH(LoadHalfRow)(in, out, n); }

void storeHalfRow(const float* in, std::uint16_t* out, std::size_t n) { HWY_DYNAMIC_DISPATCH(StoreHalfRow)(in, out, n); }

}  // namespace ohref::post
#endif  // HWY_ONCE
