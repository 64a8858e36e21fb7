// post/dof_simd.cpp: the DoF gather with Highway, compiled once per target (hwy/foreach_target.h)
// and chosen at run time (HWY_DYNAMIC_DISPATCH). The lane arithmetic is gather()'s (post/dof.cpp),
// operation for operation; see post/dof_simd.h.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "post/dof_simd.cpp"
#include "raster/simd_targets.h"  // before Highway: which targets are compiled
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "post/dof_simd.h"
#include "raster/half_simd-inl.h"
#include "raster/simd_math-inl.h"

#include <algorithm>
#include <cstring>

HWY_BEFORE_NAMESPACE();
namespace ohref::post::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using raster::HWY_NAMESPACE::storeHalves;
using raster::HWY_NAMESPACE::floorToInt;
namespace {

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;


// GLSL mix(a, b, t) = a·(1 − t) + b·t with s = 1 − t.
HWY_INLINE VF mix(VF a, VF b, VF s, VF t) { return hn::Add(hn::Mul(a, s), hn::Mul(b, t)); }

// One bilinear channel: mix(mix(t00, t10, α), mix(t01, t11, α), β).
HWY_INLINE VF bilinear(DF df, const float* plane, VI i00, VI i10, VI i01, VI i11, VF s, VF alpha, VF t, VF beta) {
    const VF top = mix(hn::GatherIndex(df, plane, i00), hn::GatherIndex(df, plane, i10), s, alpha);
    const VF bottom = mix(hn::GatherIndex(df, plane, i01), hn::GatherIndex(df, plane, i11), s, alpha);
    return mix(top, bottom, t, beta);
}

void gatherVector(const DofRowArgs& a, int x0, int y, int n) {
    const DF df;
    const DI di;
    const std::size_t centreIndex = static_cast<std::size_t>(y) * a.width + x0;
    const VF coc = hn::LoadU(df, a.coc + centreIndex);
    const auto active = hn::Gt(coc, hn::Zero(df));
    const raster::Rgba16f* in = a.in + y * a.inStride + x0;
    raster::Rgba16f* out = a.out + y * a.outStride + x0;
    if (hn::AllFalse(df, active)) {
        std::memcpy(out, in, static_cast<std::size_t>(n) * sizeof(raster::Rgba16f));
        return;
    }
    const VF cx = hn::Add(hn::Iota(df, static_cast<float>(x0)), hn::Set(df, 0.5f));
    const VF cy = hn::Set(df, static_cast<float>(y) + 0.5f);
    const VI lastX = hn::Set(di, a.width - 1), lastY = hn::Set(di, a.height - 1), zero = hn::Zero(di);
    const VI one = hn::Set(di, 1), widthI = hn::Set(di, a.width);
    const VF oneF = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f);
    // The centre tap, weight 1
    VF sumR = hn::LoadU(df, a.r + centreIndex), sumG = hn::LoadU(df, a.g + centreIndex);
    VF sumB = hn::LoadU(df, a.b + centreIndex), sumA = hn::LoadU(df, a.a + centreIndex);
    VF weight = oneF;
    for (int i = 0; i < kDofTaps; ++i) {
        const VF r = hn::Mul(hn::Set(df, a.radius[i]), coc);
        const VF px = hn::Add(cx, hn::Mul(r, hn::Set(df, a.cosTheta[i])));
        const VF py = hn::Add(cy, hn::Mul(r, hn::Set(df, a.sinTheta[i])));
        // NEAREST, CLAMP_TO_EDGE: is the tap's pixel background?
        const VI mx = hn::Min(hn::Max(floorToInt(df, px), zero), lastX);
        const VI my = hn::Min(hn::Max(floorToInt(df, py), zero), lastY);
        const VF m = hn::GatherIndex(df, a.coc, hn::Add(hn::Mul(my, widthI), mx));
        const auto counts = hn::And(hn::Ge(m, hn::Zero(df)), active);
        if (hn::AllFalse(df, counts)) continue;
        // LINEAR, CLAMP_TO_EDGE at p − 0.5
        const VF x = hn::Sub(px, half), yy = hn::Sub(py, half);
        const VI i0 = floorToInt(df, x), j0 = floorToInt(df, yy);
        const VF alpha = hn::Sub(x, hn::ConvertTo(df, i0)), beta = hn::Sub(yy, hn::ConvertTo(df, j0));
        const VI xa = hn::Min(hn::Max(i0, zero), lastX), xb = hn::Min(hn::Max(hn::Add(i0, one), zero), lastX);
        const VI ya = hn::Mul(hn::Min(hn::Max(j0, zero), lastY), widthI);
        const VI yb = hn::Mul(hn::Min(hn::Max(hn::Add(j0, one), zero), lastY), widthI);
        const VI i00 = hn::Add(ya, xa), i10 = hn::Add(ya, xb), i01 = hn::Add(yb, xa), i11 = hn::Add(yb, xb);
        const VF s = hn::Sub(oneF, alpha), t = hn::Sub(oneF, beta);
        sumR = hn::IfThenElse(counts, hn::Add(sumR, bilinear(df, a.r, i00, i10, i01, i11, s, alpha, t, beta)), sumR);
        sumG = hn::IfThenElse(counts, hn::Add(sumG, bilinear(df, a.g, i00, i10, i01, i11, s, alpha, t, beta)), sumG);
        sumB = hn::IfThenElse(counts, hn::Add(sumB, bilinear(df, a.b, i00, i10, i01, i11, s, alpha, t, beta)), sumB);
        sumA = hn::IfThenElse(counts, hn::Add(sumA, bilinear(df, a.a, i00, i10, i01, i11, s, alpha, t, beta)), sumA);
        weight = hn::IfThenElse(counts, hn::Add(weight, oneF), weight);
    }

    // Σ weight·tap / Σ weight, one RGBA16F store per gathered pixel; the others are copies
    constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(float);
    std::uint16_t hr[kMax], hg[kMax], hb[kMax], ha[kMax];
    HWY_ALIGN std::int32_t gathered[kMax];
    storeHalves(df, hn::Div(sumR, weight), hr);
    storeHalves(df, hn::Div(sumG, weight), hg);
    storeHalves(df, hn::Div(sumB, weight), hb);
    storeHalves(df, hn::Div(sumA, weight), ha);
    hn::Store(hn::VecFromMask(di, hn::RebindMask(di, active)), di, gathered);
    for (int i = 0; i < n; ++i)
        out[i] = gathered[i] != 0 ? raster::Rgba16f{{hr[i]}, {hg[i]}, {hb[i]}, {ha[i]}} : in[i];
}

}  // namespace

void DofRow(const DofRowArgs& a, int y) {
    const int lanes = static_cast<int>(hn::Lanes(DF()));
    for (int x = 0; x < a.width; x += lanes) gatherVector(a, x, y, std::min(lanes, a.width - x));
}

}  // namespace ohref::post::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ohref::post {

HWY_EXPORT(DofRow);

void dofRowSimd(const DofRowArgs& args, int y) {
    HWY_DYNAMIC_DISPATCH(DofRow)(args, y);
}

}  // namespace ohref::post
#endif  // HWY_ONCE
