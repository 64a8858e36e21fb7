// post/sss_simd.cpp: SSSSBlurPS rows with Highway, compiled once per target (hwy/foreach_target.h)
// and chosen at run time (HWY_DYNAMIC_DISPATCH). The lane arithmetic is ssssBlurPixel's
// (post/sss.cpp), operation for operation; see post/sss_simd.h.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "post/sss_simd.cpp"
#include "raster/simd_targets.h"  // before Highway: which targets are compiled
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "raster/half_simd-inl.h"
#include "post/sss_simd.h"

#include <algorithm>
#include <cstring>

HWY_BEFORE_NAMESPACE();
namespace ohref::post::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using raster::HWY_NAMESPACE::storeHalves;
namespace {

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

// The lanes of pixels x0 … x0 + Lanes − 1 of row y, one tap at a time.
template <bool kVertical, bool kFollowSurface>
void blurVector(const SssRowArgs& a, int x0, int y, int n) {
    const DF df;
    const DI di;
    const std::size_t centreIndex = static_cast<std::size_t>(y) * a.width + x0;
    const VF depthM = hn::LoadU(df, a.depth + centreIndex);
    const auto skin = hn::Gt(depthM, hn::Zero(df));
    const raster::Rgb16f* in = a.in + y * a.inStride + x0;
    raster::Rgb16f* out = a.out + y * a.outStride + x0;
    if (hn::AllFalse(df, skin)) {
        std::memcpy(out, in, static_cast<std::size_t>(n) * sizeof(raster::Rgb16f));
        return;
    }
    const VF rM = hn::LoadU(df, a.r + centreIndex), gM = hn::LoadU(df, a.g + centreIndex),
             bM = hn::LoadU(df, a.b + centreIndex);
    // sssStepPx: (((sssWidth·(d2pw/depthM))·1)·(1/3))·H
    VF stepPx = hn::Mul(hn::Set(df, a.sssWidth), hn::Div(hn::Set(df, a.d2pw), depthM));
    stepPx = hn::Mul(stepPx, hn::Set(df, 1.0f));
    stepPx = hn::Mul(stepPx, hn::Set(df, 1.0f / 3.0f));
    stepPx = hn::Mul(stepPx, hn::Set(df, static_cast<float>(a.height)));
    const int extent = kVertical ? a.height : a.width;
    const VF centre = kVertical ? hn::Set(df, static_cast<float>(y)) : hn::Iota(df, static_cast<float>(x0));
    const VF lo = hn::Set(df, -1.0f), hi = hn::Set(df, static_cast<float>(extent));
    const VI zeroI = hn::Zero(di), lastI = hn::Set(di, extent - 1), oneI = hn::Set(di, 1);
    const VF one = hn::Set(df, 1.0f);
    // Gathers: along the row from its start, or down the column from row 0 (index i·W + lane).
    const std::size_t baseOffset = kVertical ? static_cast<std::size_t>(x0) : static_cast<std::size_t>(y) * a.width;
    const float *r = a.r + baseOffset, *g = a.g + baseOffset, *b = a.b + baseOffset, *depth = a.depth + baseOffset;
    const VI laneI = hn::Iota(di, 0);
    const VI widthI = hn::Set(di, a.width);

    // Accumulate the centre sample
    VF sumR = hn::Mul(rM, hn::Set(df, a.weightR[0]));
    VF sumG = hn::Mul(gM, hn::Set(df, a.weightG[0]));
    VF sumB = hn::Mul(bM, hn::Set(df, a.weightB[0]));
    for (int i = 1; i < a.taps; ++i) {
        // p = clamp(centre + a_i·step, −1, extent) (no NaN: depthM is finite and > 0 on skin lanes)
        const VF p = hn::Min(hn::Max(hn::Add(centre, hn::Mul(hn::Set(df, a.offset[i]), stepPx)), lo), hi);
        const VI t = hn::ConvertTo(di, p);  // truncation, then one down below a negative p
        const VI i0 = hn::IfThenElse(hn::RebindMask(di, hn::Lt(p, hn::ConvertTo(df, t))), hn::Sub(t, oneI), t);
        const VF alpha = hn::Sub(p, hn::ConvertTo(df, i0));
        const VF beta = hn::Sub(one, alpha);
        VI ia = hn::Min(hn::Max(i0, zeroI), lastI);
        VI ib = hn::Min(hn::Max(hn::Add(i0, oneI), zeroI), lastI);
        if constexpr (kVertical) {
            ia = hn::Add(hn::Mul(ia, widthI), laneI);
            ib = hn::Add(hn::Mul(ib, widthI), laneI);
        }
        const VF da = hn::GatherIndex(df, depth, ia), db = hn::GatherIndex(df, depth, ib);
        const auto skinA = hn::Gt(da, hn::Zero(df)), skinB = hn::Gt(db, hn::Zero(df));
        // Non-skin texels take the centre's colour (and depth)
        const VF ra = hn::IfThenElse(skinA, hn::GatherIndex(df, r, ia), rM);
        const VF ga = hn::IfThenElse(skinA, hn::GatherIndex(df, g, ia), gM);
        const VF ba = hn::IfThenElse(skinA, hn::GatherIndex(df, b, ia), bM);
        const VF rb = hn::IfThenElse(skinB, hn::GatherIndex(df, r, ib), rM);
        const VF gb = hn::IfThenElse(skinB, hn::GatherIndex(df, g, ib), gM);
        const VF bb = hn::IfThenElse(skinB, hn::GatherIndex(df, b, ib), bM);
        VF cr = hn::Add(hn::Mul(ra, beta), hn::Mul(rb, alpha));
        VF cg = hn::Add(hn::Mul(ga, beta), hn::Mul(gb, alpha));
        VF cb = hn::Add(hn::Mul(ba, beta), hn::Mul(bb, alpha));
        if constexpr (kFollowSurface) {
            const VF d = hn::Add(hn::Mul(hn::IfThenElse(skinA, da, depthM), beta),
                                 hn::Mul(hn::IfThenElse(skinB, db, depthM), alpha));
            // saturate(followScale·|depthM − depth|): finite, so min/max are fmin/fmax
            const VF s = hn::Min(hn::Max(hn::Mul(hn::Set(df, a.followScale), hn::Abs(hn::Sub(depthM, d))), hn::Zero(df)), one);
            const VF sInv = hn::Sub(one, s);
            cr = hn::Add(hn::Mul(cr, sInv), hn::Mul(rM, s));
            cg = hn::Add(hn::Mul(cg, sInv), hn::Mul(gM, s));
            cb = hn::Add(hn::Mul(cb, sInv), hn::Mul(bM, s));
        }
        sumR = hn::Add(sumR, hn::Mul(hn::Set(df, a.weightR[i]), cr));
        sumG = hn::Add(sumG, hn::Mul(hn::Set(df, a.weightG[i]), cg));
        sumB = hn::Add(sumB, hn::Mul(hn::Set(df, a.weightB[i]), cb));
    }

    // One RGB16F store per skin pixel; the others are copies of the input
    constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(float);
    std::uint16_t hr[kMax], hg[kMax], hb[kMax];
    HWY_ALIGN std::int32_t isSkin[kMax];
    storeHalves(df, sumR, hr);
    storeHalves(df, sumG, hg);
    storeHalves(df, sumB, hb);
    hn::Store(hn::VecFromMask(di, hn::RebindMask(di, skin)), di, isSkin);
    for (int i = 0; i < n; ++i)
        out[i] = isSkin[i] != 0 ? raster::Rgb16f{{hr[i]}, {hg[i]}, {hb[i]}} : in[i];
}

template <bool kVertical, bool kFollowSurface>
void blurRow(const SssRowArgs& a, int y) {
    const int lanes = static_cast<int>(hn::Lanes(DF()));
    for (int x = 0; x < a.width; x += lanes) blurVector<kVertical, kFollowSurface>(a, x, y, std::min(lanes, a.width - x));
}

}  // namespace

void SssBlurRow(const SssRowArgs& a, int y) {
    if (a.vertical)
        a.followSurface ? blurRow<true, true>(a, y) : blurRow<true, false>(a, y);
    else
        a.followSurface ? blurRow<false, true>(a, y) : blurRow<false, false>(a, y);
}

}  // namespace ohref::post::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ohref::post {

HWY_EXPORT(SssBlurRow);

void sssBlurRowSimd(const SssRowArgs& args, int y) {
    HWY_DYNAMIC_DISPATCH(SssBlurRow)(args, y);
}

}  // namespace ohref::post
#endif  // HWY_ONCE
