// raster/half_simd-inl.h: fp16 render-target loads and stores, a vector of lanes at a time, with the
// same bits as raster::Half (raster/formats.h). A Highway per-target header: included by the vector
// forms' *_simd.cpp files once per target (hwy/foreach_target.h), inside HWY_NAMESPACE.
//
// Loads are exact (every half is a float32): the integer rebias below, not Highway's PromoteTo,
// whose emulation for targets without F16C turns INF and NaN into finite numbers. A store is
// raster::Half::fromFloat lane by lane: under the default store rules (toward zero, finite overflow
// saturated, detail::halfStoreIsDefault) the vector form of floatToHalfBits below, integer
// operations and one exact multiply by 2²⁴; under any other HalfStore the lanes go through the
// scalar floatToHalfBits(v, halfStore()).
#if defined(OHREF_RASTER_HALF_SIMD_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef OHREF_RASTER_HALF_SIMD_INL_H_
#undef OHREF_RASTER_HALF_SIMD_INL_H_
#else
#define OHREF_RASTER_HALF_SIMD_INL_H_
#endif

#include "raster/formats.h"

#include <hwy/highway.h>

#include <cstddef>
#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace ohref::raster::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// binary16 bits (in the low 16 bits of u32 lanes) → float32, exactly: normal halves rebias the
// exponent (15 → 127), INF and NaN keep an all-ones exponent and the mantissa shifted up (as
// Imath's table), subnormals are m·2⁻²⁴ (an exact int → float conversion and power-of-two scale).
template <class DF>
HWY_INLINE hn::Vec<DF> halfBitsToFloat(DF df, hn::Vec<hn::RebindToUnsigned<DF>> h) {
    const hn::RebindToUnsigned<DF> du;
    const hn::RebindToSigned<DF> di;
    const auto sign = hn::ShiftLeft<16>(hn::And(h, hn::Set(du, 0x8000u)));
    const auto exponent = hn::And(hn::ShiftRight<10>(h), hn::Set(du, 0x1Fu));
    const auto mantissa = hn::And(h, hn::Set(du, 0x3FFu));
    const auto normal = hn::Or(hn::ShiftLeft<23>(hn::Add(exponent, hn::Set(du, 112u))), hn::ShiftLeft<13>(mantissa));
    const auto special = hn::Or(hn::Set(du, 0x7F800000u), hn::ShiftLeft<13>(mantissa));
    const auto subnormal =
        hn::BitCast(du, hn::Mul(hn::ConvertTo(df, hn::BitCast(di, mantissa)), hn::Set(df, 5.9604644775390625e-08f)));
    auto bits = hn::IfThenElse(hn::RebindMask(du, hn::Eq(hn::BitCast(di, exponent), hn::Set(di, 0))), subnormal, normal);
    bits = hn::IfThenElse(hn::RebindMask(du, hn::Eq(hn::BitCast(di, exponent), hn::Set(di, 31))), special, bits);
    return hn::BitCast(df, hn::Or(bits, sign));
}

// Lanes(df) halves from `in` (unaligned) as float32.
template <class DF>
HWY_INLINE hn::Vec<DF> loadHalves(DF df, const std::uint16_t* HWY_RESTRICT in) {
    const hn::RebindToUnsigned<DF> du;
    const hn::Rebind<std::uint16_t, DF> du16;
    return halfBitsToFloat(df, hn::PromoteTo(du, hn::LoadU(du16, in)));
}

// raster::floatToHalfBits(v, HalfRounding::TowardZero) per lane, as u32 lanes: NaN → sign|0x7E00,
// ±INF → sign|0x7C00, |v| ≥ 65504 → sign|0x7BFF, |v| < 2⁻¹⁴ → sign|floor(|v|·2²⁴), otherwise the
// exponent rebiased (127 → 15) and the 13 low mantissa bits dropped.
template <class DF>
HWY_INLINE hn::Vec<hn::RebindToUnsigned<DF>> halfBitsTowardZero(DF df, hn::Vec<DF> v) {
    const hn::RebindToUnsigned<DF> du;
    const hn::RebindToSigned<DF> di;
    const auto f = hn::BitCast(du, v);
    const auto sign = hn::And(hn::ShiftRight<16>(f), hn::Set(du, 0x8000u));
    const auto absBits = hn::And(f, hn::Set(du, 0x7FFFFFFFu));
    const auto a = hn::BitCast(df, absBits);
    const auto absInt = hn::BitCast(di, absBits);  // ≤ 0x7FFFFFFF: signed compares order it
    // The normal half: ((e − 112) << 10) | (m >> 13) is (absBits − (112 << 23)) >> 13.
    auto bits = hn::ShiftRight<13>(hn::Sub(absBits, hn::Set(du, 112u << 23)));
    // Only the subnormal lanes are converted (the others, NaN and INF included, convert 0: a float
    // → int conversion out of range is undefined in C++, which Highway's emulated targets use).
    const auto small = hn::Lt(a, hn::Set(df, 6.103515625e-05f));
    const auto subnormal = hn::BitCast(du, hn::ConvertTo(di, hn::IfThenElseZero(small, hn::Mul(a, hn::Set(df, 16777216.0f)))));
    bits = hn::IfThenElse(hn::RebindMask(du, small), subnormal, bits);
    bits = hn::IfThenElse(hn::RebindMask(du, hn::Ge(a, hn::Set(df, 65504.0f))), hn::Set(du, 0x7BFFu), bits);
    bits = hn::IfThenElse(hn::RebindMask(du, hn::Eq(absInt, hn::Set(di, 0x7F800000))), hn::Set(du, 0x7C00u), bits);
    bits = hn::IfThenElse(hn::RebindMask(du, hn::Gt(absInt, hn::Set(di, 0x7F800000))), hn::Set(du, 0x7E00u), bits);
    return hn::Or(bits, sign);
}

// Stores Lanes(df) values as raster::Half::fromFloat would, to `out` (unaligned).
template <class DF>
HWY_INLINE void storeHalves(DF df, hn::Vec<DF> v, std::uint16_t* HWY_RESTRICT out) {
    const hn::RebindToSigned<DF> di;
    const hn::Rebind<std::uint16_t, DF> du16;
    if (detail::halfStoreIsDefault) {
        hn::StoreU(hn::DemoteTo(du16, hn::BitCast(di, halfBitsTowardZero(df, v))), du16, out);
        return;
    }
    HWY_ALIGN float lanes[HWY_MAX_BYTES / sizeof(float)];
    hn::Store(v, df, lanes);
    for (std::size_t i = 0; i < hn::Lanes(df); ++i) out[i] = floatToHalfBits(lanes[i], halfStore());
}

}  // namespace ohref::raster::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // OHREF_RASTER_HALF_SIMD_INL_H_
