// post/fxaa_simd.cpp: FXAA's early exit with Highway, compiled once per target
// (hwy/foreach_target.h) and chosen at run time (HWY_DYNAMIC_DISPATCH). The lane arithmetic is
// fxaaPixelShader's first block (post/fxaa.cpp), operation for operation; see post/fxaa_simd.h.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "post/fxaa_simd.cpp"
#include "raster/simd_targets.h"  // before Highway: which targets are compiled
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "post/fxaa_simd.h"
#include "post/unorm8_simd-inl.h"
#include "raster/formats.h"

#include <algorithm>

HWY_BEFORE_NAMESPACE();
namespace ohref::post::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
namespace {

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

// std::max(a, b) = (a < b) ? b : a and std::min(a, b) = (b < a) ? b : a, as selects.
HWY_INLINE VF stdMax(VF a, VF b) { return hn::IfThenElse(hn::Lt(a, b), b, a); }
HWY_INLINE VF stdMin(VF a, VF b) { return hn::IfThenElse(hn::Lt(b, a), b, a); }

// The four texels (RGBA8 as one 32-bit word each, r in the low byte) and eq. 3.23 weights of one fetch.
struct Footprint {
    VI t00, t10, t01, t11;
    VF w00, w10, w01, w11;
};

// post/fxaa.cpp footprint(): weights (1 − a)(1 − b), a(1 − b), (1 − a)b, ab.
HWY_INLINE Footprint footprint(const FxaaEarlyExitArgs& args, int ox, int oy, int x0) {
    const DF df;
    const DI di;
    const FxaaRowFootprint& row = args.rows[oy + 1];
    const VI i0 = hn::LoadU(di, args.columns.i0[ox + 1] + x0), i1 = hn::LoadU(di, args.columns.i1[ox + 1] + x0);
    const VF a = hn::LoadU(df, args.columns.frac[ox + 1] + x0), b = hn::Set(df, row.frac);
    const VF oneMinusA = hn::Sub(hn::Set(df, 1.0f), a), oneMinusB = hn::Sub(hn::Set(df, 1.0f), b);
    // Rgba8 is four bytes, rows start at a multiple of four: one 32-bit gather per texel.
    const auto* row0 = reinterpret_cast<const std::int32_t*>(row.row0);
    const auto* row1 = reinterpret_cast<const std::int32_t*>(row.row1);
    return {hn::GatherIndex(di, row0, i0), hn::GatherIndex(di, row0, i1), hn::GatherIndex(di, row1, i0),
            hn::GatherIndex(di, row1, i1), hn::Mul(oneMinusA, oneMinusB), hn::Mul(a, oneMinusB),
            hn::Mul(oneMinusA, b),         hn::Mul(a, b)};
}

// raster::fromUnorm8 of channel kC: code/255.
template <int kC>
HWY_INLINE VF unorm(VI texel) {
    const DF df;
    const DI di;
    const VI code = hn::And(hn::ShiftRight<8 * kC>(texel), hn::Set(di, 0xFF));
    return hn::Div(hn::ConvertTo(df, code), hn::Set(df, 255.0f));
}

// One channel of the fetch, summed in eq. 3.23's order.
template <int kC>
HWY_INLINE VF blend(const Footprint& f) {
    return hn::Add(hn::Add(hn::Add(hn::Mul(f.w00, unorm<kC>(f.t00)), hn::Mul(f.w10, unorm<kC>(f.t10))),
                           hn::Mul(f.w01, unorm<kC>(f.t01))),
                   hn::Mul(f.w11, unorm<kC>(f.t11)));
}

// The centre fetch's RGBA8 codes, lane by lane.
void storeCentre(VF r, VF g, VF b, VF a, int count, raster::Rgba8* out) {
    const DF df;
    const DI di;
    constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(float);
    if (raster::unorm8Rounding() == raster::Unorm8Rounding::NearestTiesUp) {
        HWY_ALIGN std::int32_t cr[kMax] = {}, cg[kMax] = {}, cb[kMax] = {}, ca[kMax] = {};
        hn::Store(toUnorm8TiesUp(df, r), di, cr);
        hn::Store(toUnorm8TiesUp(df, g), di, cg);
        hn::Store(toUnorm8TiesUp(df, b), di, cb);
        hn::Store(toUnorm8TiesUp(df, a), di, ca);
        for (int k = 0; k < count; ++k)
            out[k] = {static_cast<std::uint8_t>(cr[k]), static_cast<std::uint8_t>(cg[k]), static_cast<std::uint8_t>(cb[k]),
                      static_cast<std::uint8_t>(ca[k])};
        return;
    }
    HWY_ALIGN float fr[kMax] = {}, fg[kMax] = {}, fb[kMax] = {}, fa[kMax] = {};
    hn::Store(r, df, fr);
    hn::Store(g, df, fg);
    hn::Store(b, df, fb);
    hn::Store(a, df, fa);
    for (int k = 0; k < count; ++k)
        out[k] = {raster::toUnorm8(fr[k]), raster::toUnorm8(fg[k]), raster::toUnorm8(fb[k]), raster::toUnorm8(fa[k])};
}

template <int kLuma>
void earlyExitChunk(const FxaaEarlyExitArgs& args, int x0, int n, FxaaEarlyExitRun& run) {
    const DF df;
    const int lanes = static_cast<int>(hn::Lanes(df));
    const VF edgeThreshold = hn::Set(df, args.edgeThreshold), edgeThresholdMin = hn::Set(df, args.edgeThresholdMin);
    HWY_ALIGN std::int32_t exitLanes[HWY_MAX_BYTES / sizeof(float)];
    for (int i = 0; i < n; i += lanes) {
        const int x = x0 + i;
        // Centre and the four direct neighbours (GL offsets: S = (0, 1), E = (1, 0), N = (0, −1), W = (−1, 0))
        const Footprint m = footprint(args, 0, 0, x);
        const VF r = blend<0>(m), g = blend<1>(m), b = blend<2>(m), a = blend<3>(m);
        const VF lumaM = kLuma == 1 ? g : a;
        const VF lumaS = blend<kLuma>(footprint(args, 0, 1, x));
        const VF lumaE = blend<kLuma>(footprint(args, 1, 0, x));
        const VF lumaN = blend<kLuma>(footprint(args, 0, -1, x));
        const VF lumaW = blend<kLuma>(footprint(args, -1, 0, x));
        const VF maxSM = stdMax(lumaS, lumaM), minSM = stdMin(lumaS, lumaM);
        const VF maxESM = stdMax(lumaE, maxSM), minESM = stdMin(lumaE, minSM);
        const VF maxWN = stdMax(lumaN, lumaW), minWN = stdMin(lumaN, lumaW);
        const VF rangeMax = stdMax(maxWN, maxESM), rangeMin = stdMin(minWN, minESM);
        const VF rangeMaxScaled = hn::Mul(rangeMax, edgeThreshold);
        const VF range = hn::Sub(rangeMax, rangeMin);
        const VF rangeMaxClamped = stdMax(edgeThresholdMin, rangeMaxScaled);
        const DI di;
        hn::Store(hn::VecFromMask(di, hn::RebindMask(di, hn::Lt(range, rangeMaxClamped))), di, exitLanes);
        const int count = std::min(lanes, n - i);
        for (int k = 0; k < count; ++k) run.exit[i + k] = exitLanes[k] != 0 ? 1 : 0;
        storeCentre(r, g, b, a, count, run.stored + i);
    }
}

}  // namespace

void FxaaEarlyExit(const FxaaEarlyExitArgs& args, int x0, int n, FxaaEarlyExitRun& run) {
    if (args.lumaFromGreen)
        earlyExitChunk<1>(args, x0, n, run);
    else
        earlyExitChunk<3>(args, x0, n, run);
}

}  // namespace ohref::post::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ohref::post {

HWY_EXPORT(FxaaEarlyExit);

void fxaaEarlyExitSimd(const FxaaEarlyExitArgs& args, int x0, int n, FxaaEarlyExitRun& run) {
    HWY_DYNAMIC_DISPATCH(FxaaEarlyExit)(args, x0, n, run);
}

}  // namespace ohref::post
#endif  // HWY_ONCE
