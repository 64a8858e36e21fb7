// post/unorm8_simd.cpp: post/unorm8_simd.h, compiled once per Highway target.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "post/unorm8_simd.cpp"
#include "raster/simd_targets.h"  // before Highway: which targets are compiled
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "post/unorm8_simd-inl.h"
#include "post/unorm8_simd.h"
#include "raster/formats.h"

HWY_BEFORE_NAMESPACE();
namespace ohref::post::HWY_NAMESPACE {

void StoreUnorm8Row(const float* in, std::uint8_t* out, std::size_t n) {
    std::size_t i = 0;
    if (raster::unorm8Rounding() == raster::Unorm8Rounding::NearestTiesUp) {
        const hn::ScalableTag<float> df;
        const hn::RebindToSigned<decltype(df)> di;
        const std::size_t lanes = hn::Lanes(df);
        HWY_ALIGN std::int32_t codes[HWY_MAX_BYTES / sizeof(float)];
        for (; i + lanes <= n; i += lanes) {
            hn::Store(toUnorm8TiesUp(df, hn::LoadU(df, in + i)), di, codes);
            for (std::size_t k = 0; k < lanes; ++k) out[i + k] = static_cast<std::uint8_t>(codes[k]);
        }
    }
    for (; i < n; ++i) out[i] = raster::toUnorm8(in[i]);
}

}  // namespace ohref::post::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ohref::post {

HWY_EXPORT(StoreUnorm8Row);

void storeUnorm8Row(const float* in, std::uint8_t* out, std::size_t n) { HWY_DYNAMIC_DISPATCH(StoreUnorm8Row)(in, out, n); }

}  // namespace ohref::post
#endif  // HWY_ONCE
