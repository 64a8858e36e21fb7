// post/unorm8_simd-inl.h: the RGBA8 channel store raster::toUnorm8 as a Highway vector. A
// Highway per-target header: included by the post passes' *_simd.cpp files once per target
// (hwy/foreach_target.h), with Highway's toggle guard.
//
// Under the default ties rule (Unorm8Rounding::NearestTiesUp) toUnorm8(v) is 0 unless v > 0 (a
// NaN too), 255 from v ≥ 1 on, else lround(v·255). With x = v·255 (one rounded product, as the
// scalar code forms it) in (0, 255), lround(x) is trunc(x) plus one where x − trunc(x) ≥ 0.5, and
// that difference is exact (x has at most 8 integer bits), so the vector gives lround's bits; it
// does not add 0.5 first (x + 0.5 rounds up below a tie). Other ties rules stay scalar (the caller
// checks raster::unorm8Rounding()).
#if defined(OHREF_POST_UNORM8_SIMD_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef OHREF_POST_UNORM8_SIMD_INL_H_
#undef OHREF_POST_UNORM8_SIMD_INL_H_
#else
#define OHREF_POST_UNORM8_SIMD_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace ohref::post::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Codes 0 … 255 in the int32 lanes.
template <class DF>
HWY_INLINE hn::Vec<hn::RebindToSigned<DF>> toUnorm8TiesUp(DF df, hn::Vec<DF> v) {
    const hn::RebindToSigned<DF> di;
    // Lanes outside (0, 1), NaN included, convert 0 (a float → int conversion out of range is
    // undefined in C++, which Highway's emulated targets use) and are replaced below.
    const auto inside = hn::And(hn::Gt(v, hn::Zero(df)), hn::Lt(v, hn::Set(df, 1.0f)));
    const auto x = hn::IfThenElseZero(inside, hn::Mul(v, hn::Set(df, 255.0f)));
    const auto t = hn::ConvertTo(di, x);  // truncation
    const auto up = hn::RebindMask(di, hn::Ge(hn::Sub(x, hn::ConvertTo(df, t)), hn::Set(df, 0.5f)));
    auto code = hn::IfThenElse(up, hn::Add(t, hn::Set(di, 1)), t);
    code = hn::IfThenElse(hn::RebindMask(di, hn::Ge(v, hn::Set(df, 1.0f))), hn::Set(di, 255), code);
    return hn::IfThenElseZero(hn::RebindMask(di, hn::Gt(v, hn::Zero(df))), code);
}

}  // namespace ohref::post::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // OHREF_POST_UNORM8_SIMD_INL_H_
