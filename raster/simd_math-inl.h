// raster/simd_math-inl.h: lane helpers that the vector forms share (post/*_simd.cpp,
// shading/forward_simd.cpp), each with the bits of the scalar expression it replaces. A Highway
// per-target header, included once per target like raster/half_simd-inl.h.
#if defined(OHREF_RASTER_SIMD_MATH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef OHREF_RASTER_SIMD_MATH_INL_H_
#undef OHREF_RASTER_SIMD_MATH_INL_H_
#else
#define OHREF_RASTER_SIMD_MATH_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace ohref::raster::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// static_cast<int>(std::floor(x)) for x within int range: truncation, then one down below a
// negative non-integer.
template <class DF>
HWY_INLINE hn::Vec<hn::RebindToSigned<DF>> floorToInt(DF df, hn::Vec<DF> x) {
    const hn::RebindToSigned<DF> di;
    const auto t = hn::ConvertTo(di, x);
    return hn::IfThenElse(hn::RebindMask(di, hn::Lt(x, hn::ConvertTo(df, t))), hn::Sub(t, hn::Set(di, 1)), t);
}

// glm::max(x, y) and std::max(x, y): (x < y) ? y : x, NaN rules included.
template <class V>
HWY_INLINE V glmMax(V x, V y) {
    return hn::IfThenElse(hn::Lt(x, y), y, x);
}

// glm::min(x, y) and std::min(x, y): (y < x) ? y : x.
template <class V>
HWY_INLINE V glmMin(V x, V y) {
    return hn::IfThenElse(hn::Lt(y, x), y, x);
}

}  // namespace ohref::raster::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // OHREF_RASTER_SIMD_MATH_INL_H_
