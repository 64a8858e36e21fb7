#include "post/fxaa.h"
#include "post/fxaa_simd.h"
#include "raster/check.h"
#include "raster/parallel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

namespace ohref::post {

namespace {

// docs/algorithms.md §1.2: FXAA_QUALITY__PS and P0…P(PS−1) of the two presets ohref uses.
struct Preset15 {
    static constexpr int kPS = 8;
    static constexpr std::array<float, kPS> kP = {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 2.0f, 4.0f, 12.0f};
};
struct Preset29 {
    static constexpr int kPS = 12;
    static constexpr std::array<float, kPS> kP = {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 2.0f,
                                                  2.0f, 2.0f, 2.0f, 2.0f, 4.0f, 8.0f};
};

struct Float2 {
    float x, y;
};

// The RGBA8 input as the shader's sampler sees it: codes read as code/255 (a 256-entry table of
// raster::fromUnorm8, built once per pass), size in float for the texel-coordinate transform.
struct Sampler {
    raster::ImageView<const raster::Rgba8> image;
    float width, height;
    const std::array<float, 256>* unorm;
};

// The four texels and GL ES 3.0 eq. 3.23 weights of one bilinear fetch.
struct Footprint {
    const raster::Rgba8 *t00, *t10, *t01, *t11;
    float w00, w10, w01, w11;
};

// floor(x) for |x| < 2³¹, the same value as std::floor: truncate, then step down for a negative
// fraction. At -O2 without SSE4.1, std::floor is a libm call per fetch; this is not.
float floorSmall(float x) {
    const float t = static_cast<float>(static_cast<int>(x));
    return t > x ? t - 1.0f : t;
}

// docs/algorithms.md §7.5 bilinear, CLAMP_TO_EDGE: x = u·W − 0.5, i0 = floor(x), α = frac(x), same in
// y; no weight quantization (§9.10). (u, v) are GL texture coordinates, v = 0 at the bottom, so
// GL texel row j is image row H − 1 − j (§7.1). The search never goes further than 30.5 texels
// off the image, so floorSmall and the float → int conversions are exact. The fetches are forced
// inline: GCC -O2 keeps them out of line, and inlining them takes a 1920×1080 pass from about 260 to
// 100 ms on 2 cores (same bits).
// One axis of it: the clamped texel indices floor(x), floor(x) + 1 and the fraction α = x − floor(x)
// of x = uv·size − 0.5 (the vector early exit's column and row tables are made of these).
struct Axis {
    int i0, i1;
    float frac;
};

[[gnu::always_inline]] inline Axis axisFootprint(float uv, float size, int texels) {
    const float x = (uv * size) - 0.5f;
    const float f = floorSmall(x);
    return {std::clamp(static_cast<int>(f), 0, texels - 1), std::clamp(static_cast<int>(f) + 1, 0, texels - 1), x - f};
}

[[gnu::always_inline]] inline Footprint footprint(const Sampler& s, Float2 uv) {
    const Axis ax = axisFootprint(uv.x, s.width, s.image.width);
    const Axis ay = axisFootprint(uv.y, s.height, s.image.height);
    const float a = ax.frac, b = ay.frac;
    const int h = s.image.height;
    const raster::Rgba8* row0 = s.image.row(h - 1 - ay.i0).data();
    const raster::Rgba8* row1 = s.image.row(h - 1 - ay.i1).data();
    return {row0 + ax.i0,           row0 + ax.i1,     row1 + ax.i0,       row1 + ax.i1,
            (1.0f - a) * (1.0f - b), a * (1.0f - b), (1.0f - a) * b, a * b};
}

enum Channel { kR, kG, kB, kA };

template <Channel kC>
std::uint8_t code(const raster::Rgba8* t) {
    if constexpr (kC == kR) return t->r;
    if constexpr (kC == kG) return t->g;
    if constexpr (kC == kB) return t->b;
    if constexpr (kC == kA) return t->a;
}

// One channel of a bilinear fetch, summed in eq. 3.23's order.
template <Channel kC>
float blend(const Sampler& s, const Footprint& f) {
    const std::array<float, 256>& u = *s.unorm;
    return (((f.w00 * u[code<kC>(f.t00)]) + (f.w10 * u[code<kC>(f.t10)])) + (f.w01 * u[code<kC>(f.t01)])) +
           (f.w11 * u[code<kC>(f.t11)]);
}

// FxaaTexTop: the whole RGBA fetch.
[[gnu::always_inline]] inline raster::Rgba32f fxaaTexTop(const Sampler& s, Float2 uv) {
    const Footprint f = footprint(s, uv);
    return {blend<kR>(s, f), blend<kG>(s, f), blend<kB>(s, f), blend<kA>(s, f)};
}

// FxaaLuma(FxaaTexTop(tex, uv)): only the luma channel is blended (the same bits as that channel
// of the whole fetch, each channel being independent).
template <bool kGreenLuma>
[[gnu::always_inline]] inline float fetchLuma(const Sampler& s, Float2 uv) {
    return blend<kGreenLuma ? kG : kA>(s, footprint(s, uv));
}

// FxaaTexOff(tex, pos, int2(ox, oy), rcpFrame): the header's portable form p + o·r (§1.1).
template <bool kGreenLuma>
float fetchLumaOff(const Sampler& s, Float2 pos, int ox, int oy, Float2 rcp) {
    return fetchLuma<kGreenLuma>(s, {pos.x + (static_cast<float>(ox) * rcp.x), pos.y + (static_cast<float>(oy) * rcp.y)});
}

// GLSL saturate with min/max's NaN behaviour: a NaN gives 0. subpixC is NaN when range = 0 passes
// the early exit (edgeThresholdMin = 0, as the header advises with green luma, on a black
// neighbourhood): |subpixB|·(1/0) = 0·∞.
float fxaaSat(float x) {
    return std::fmin(std::fmax(x, 0.0f), 1.0f);
}

// Lottes, FXAA 3.11 FxaaPixelShader, quality path (docs/algorithms.md §1.3), line for line in the
// header's order and association; the header's unrolled search is the loop over Preset::kP.
template <class Preset, bool kGreenLuma>
raster::Rgba32f fxaaPixelShader(const FxaaParams& params, const Sampler& tex, Float2 pos, Float2 rcp,
                                FxaaTrace* trace) {
    // Centre and the four direct neighbours; early exit on low contrast.
    Float2 posM = pos;
    const raster::Rgba32f rgbyM = fxaaTexTop(tex, posM);
    const float lumaM = kGreenLuma ? rgbyM.g : rgbyM.a;
    float lumaS = fetchLumaOff<kGreenLuma>(tex, posM, 0, 1, rcp);
    const float lumaE = fetchLumaOff<kGreenLuma>(tex, posM, 1, 0, rcp);
    float lumaN = fetchLumaOff<kGreenLuma>(tex, posM, 0, -1, rcp);
    const float lumaW = fetchLumaOff<kGreenLuma>(tex, posM, -1, 0, rcp);
    const float maxSM = std::max(lumaS, lumaM);
    const float minSM = std::min(lumaS, lumaM);
    const float maxESM = std::max(lumaE, maxSM);
    const float minESM = std::min(lumaE, minSM);
    const float maxWN = std::max(lumaN, lumaW);
    const float minWN = std::min(lumaN, lumaW);
    const float rangeMax = std::max(maxWN, maxESM);
    const float rangeMin = std::min(minWN, minESM);
    const float rangeMaxScaled = rangeMax * params.edgeThreshold;
    const float range = rangeMax - rangeMin;
    const float rangeMaxClamped = std::max(params.edgeThresholdMin, rangeMaxScaled);
    const bool earlyExit = range < rangeMaxClamped;
    if (trace) *trace = FxaaTrace{.earlyExit = earlyExit};
    if (earlyExit) return rgbyM;

    // Corners, then the edge direction and the subpixel amount.
    const float lumaNW = fetchLumaOff<kGreenLuma>(tex, posM, -1, -1, rcp);
    const float lumaSE = fetchLumaOff<kGreenLuma>(tex, posM, 1, 1, rcp);
    const float lumaNE = fetchLumaOff<kGreenLuma>(tex, posM, 1, -1, rcp);
    const float lumaSW = fetchLumaOff<kGreenLuma>(tex, posM, -1, 1, rcp);
    const float lumaNS = lumaN + lumaS;
    const float lumaWE = lumaW + lumaE;
    const float subpixRcpRange = 1.0f / range;
    const float subpixNSWE = lumaNS + lumaWE;
    const float edgeHorz1 = (-2.0f * lumaM) + lumaNS;
    const float edgeVert1 = (-2.0f * lumaM) + lumaWE;
    const float lumaNESE = lumaNE + lumaSE;
    const float lumaNWNE = lumaNW + lumaNE;
    const float edgeHorz2 = (-2.0f * lumaE) + lumaNESE;
    const float edgeVert2 = (-2.0f * lumaN) + lumaNWNE;
    const float lumaNWSW = lumaNW + lumaSW;
    const float lumaSWSE = lumaSW + lumaSE;
    const float edgeHorz4 = (std::fabs(edgeHorz1) * 2.0f) + std::fabs(edgeHorz2);
    const float edgeVert4 = (std::fabs(edgeVert1) * 2.0f) + std::fabs(edgeVert2);
    const float edgeHorz3 = (-2.0f * lumaW) + lumaNWSW;
    const float edgeVert3 = (-2.0f * lumaS) + lumaSWSE;
    const float edgeHorz = std::fabs(edgeHorz3) + edgeHorz4;
    const float edgeVert = std::fabs(edgeVert3) + edgeVert4;
    const float subpixNWSWNESE = lumaNWSW + lumaNESE;
    float lengthSign = rcp.x;
    const bool horzSpan = edgeHorz >= edgeVert;
    const float subpixA = (subpixNSWE * 2.0f) + subpixNWSWNESE;

    // The pair (N or S after the swap) with the steeper gradient.
    if (!horzSpan) lumaN = lumaW;
    if (!horzSpan) lumaS = lumaE;
    if (horzSpan) lengthSign = rcp.y;
    const float subpixB = (subpixA * (1.0f / 12.0f)) - lumaM;
    const float gradientN = lumaN - lumaM;
    const float gradientS = lumaS - lumaM;
    float lumaNN = lumaN + lumaM;
    const float lumaSS = lumaS + lumaM;
    const bool pairN = std::fabs(gradientN) >= std::fabs(gradientS);
    const float gradient = std::max(std::fabs(gradientN), std::fabs(gradientS));
    if (pairN) lengthSign = -lengthSign;
    const float subpixC = fxaaSat(std::fabs(subpixB) * subpixRcpRange);

    // Start of the search: half a texel across the edge, one step P0 each way along it.
    Float2 posB = posM;
    Float2 offNP;
    offNP.x = (!horzSpan) ? 0.0f : rcp.x;
    offNP.y = (horzSpan) ? 0.0f : rcp.y;
    if (!horzSpan) posB.x += lengthSign * 0.5f;
    if (horzSpan) posB.y += lengthSign * 0.5f;
    Float2 posN{posB.x - (offNP.x * Preset::kP[0]), posB.y - (offNP.y * Preset::kP[0])};
    Float2 posP{posB.x + (offNP.x * Preset::kP[0]), posB.y + (offNP.y * Preset::kP[0])};
    const float subpixD = ((-2.0f) * subpixC) + 3.0f;
    float lumaEndN = fetchLuma<kGreenLuma>(tex, posN);
    const float subpixE = subpixC * subpixC;
    float lumaEndP = fetchLuma<kGreenLuma>(tex, posP);
    if (!pairN) lumaNN = lumaSS;
    const float gradientScaled = (gradient * 1.0f) / 4.0f;
    const float lumaMM = lumaM - (lumaNN * 0.5f);
    const float subpixF = subpixD * subpixE;
    const bool lumaMLTZero = lumaMM < 0.0f;

    // The end-of-edge search: the header's unrolled steps P1…P(PS−1). The last advance is never
    // re-sampled (§1.3 step 10).
    lumaEndN -= lumaNN * 0.5f;
    lumaEndP -= lumaNN * 0.5f;
    bool doneN = std::fabs(lumaEndN) >= gradientScaled;
    bool doneP = std::fabs(lumaEndP) >= gradientScaled;
    if (!doneN) posN.x -= offNP.x * Preset::kP[1];
    if (!doneN) posN.y -= offNP.y * Preset::kP[1];
    bool doneNP = (!doneN) || (!doneP);
    if (!doneP) posP.x += offNP.x * Preset::kP[1];
    if (!doneP) posP.y += offNP.y * Preset::kP[1];
    for (int k = 2; k < Preset::kPS && doneNP; ++k) {
        if (!doneN) lumaEndN = fetchLuma<kGreenLuma>(tex, posN);
        if (!doneP) lumaEndP = fetchLuma<kGreenLuma>(tex, posP);
        if (!doneN) lumaEndN = lumaEndN - (lumaNN * 0.5f);
        if (!doneP) lumaEndP = lumaEndP - (lumaNN * 0.5f);
        doneN = std::fabs(lumaEndN) >= gradientScaled;
        doneP = std::fabs(lumaEndP) >= gradientScaled;
        if (!doneN) posN.x -= offNP.x * Preset::kP[k];
        if (!doneN) posN.y -= offNP.y * Preset::kP[k];
        doneNP = (!doneN) || (!doneP);
        if (!doneP) posP.x += offNP.x * Preset::kP[k];
        if (!doneP) posP.y += offNP.y * Preset::kP[k];
    }

    // Offset across the edge: towards the nearer end if its span is good, at least subpixH.
    float dstN = posM.x - posN.x;
    float dstP = posP.x - posM.x;
    if (!horzSpan) dstN = posM.y - posN.y;
    if (!horzSpan) dstP = posP.y - posM.y;
    const bool goodSpanN = (lumaEndN < 0.0f) != lumaMLTZero;
    const float spanLength = dstP + dstN;
    const bool goodSpanP = (lumaEndP < 0.0f) != lumaMLTZero;
    const float spanLengthRcp = 1.0f / spanLength;
    const bool directionN = dstN < dstP;
    const float dst = std::min(dstN, dstP);
    const bool goodSpan = directionN ? goodSpanN : goodSpanP;
    const float subpixG = subpixF * subpixF;
    const float pixelOffset = (dst * (-spanLengthRcp)) + 0.5f;
    const float subpixH = subpixG * params.subpix;
    const float pixelOffsetGood = goodSpan ? pixelOffset : 0.0f;
    const float pixelOffsetSubpix = std::max(pixelOffsetGood, subpixH);
    if (!horzSpan) posM.x += pixelOffsetSubpix * lengthSign;
    if (horzSpan) posM.y += pixelOffsetSubpix * lengthSign;

    if (trace) {
        const float texelsAlong = horzSpan ? tex.width : tex.height;
        *trace = FxaaTrace{.earlyExit = false,
                           .horzSpan = horzSpan,
                           .pairN = pairN,
                           .goodSpan = goodSpan,
                           .subpixC = subpixC,
                           .subpixH = subpixH,
                           .dstNTexels = dstN * texelsAlong,
                           .dstPTexels = dstP * texelsAlong,
                           .pixelOffset = pixelOffset,
                           .pixelOffsetSubpix = pixelOffsetSubpix};
    }
    // FXAA_DISCARD == 0: float4(FxaaTexTop(tex, posM).xyz, lumaM).
    const raster::Rgba32f out = fxaaTexTop(tex, posM);
    return {out.r, out.g, out.b, lumaM};
}

// code/255 for every code: raster::fromUnorm8, hoisted out of the fetches.
std::array<float, 256> unormTable() {
    std::array<float, 256> t{};
    for (int c = 0; c < 256; ++c) t[c] = raster::fromUnorm8(static_cast<std::uint8_t>(c));
    return t;
}

// §1.1: pos = pixel-centre UV in GL's orientation, rcpFrame = (1/W, 1/H), float32.
Float2 pixelCentreUv(int x, int y, int width, int height) {
    const int jGl = height - 1 - y;
    return {(static_cast<float>(x) + 0.5f) / static_cast<float>(width),
            (static_cast<float>(jGl) + 0.5f) / static_cast<float>(height)};
}

Float2 rcpFrame(int width, int height) {
    return {1.0f / static_cast<float>(width), 1.0f / static_cast<float>(height)};
}

raster::Rgba8 storeUnorm8(const raster::Rgba32f& c) {
    return {raster::toUnorm8(c.r), raster::toUnorm8(c.g), raster::toUnorm8(c.b), raster::toUnorm8(c.a)};
}

// The scalar pass, one pixel at a time.
template <class Preset, bool kGreenLuma>
void fxaaRowsReference(const FxaaParams& params, const Sampler& tex, raster::ImageView<raster::Rgba8> ldrOut) {
    const Float2 rcp = rcpFrame(ldrOut.width, ldrOut.height);
    // Filter each row; every pixel has one writer, and the input is never written.
    ohref::parallelRows(ldrOut.height, [&](int y) {
        raster::Rgba8* out = ldrOut.row(y).data();
        for (int x = 0; x < ldrOut.width; ++x)
            out[x] = storeUnorm8(fxaaPixelShader<Preset, kGreenLuma>(
                params, tex, pixelCentreUv(x, y, ldrOut.width, ldrOut.height), rcp, nullptr));
    });
}

// The x halves of the early exit's five fetches, per column, for the offsets ox = −1, 0, +1: the
// uv of fetchLumaOff (pos.x + ox·rcp.x; ox = 0 is pos.x itself) through axisFootprint.
struct ColumnTables {
    std::vector<std::int32_t> i0[3], i1[3];
    std::vector<float> frac[3];
    ColumnTables(const Sampler& tex, Float2 rcp) {
        const int w = tex.image.width, h = tex.image.height;
        for (int o = 0; o < 3; ++o) {
            i0[o].assign(w + kFxaaColumnPadding, 0);
            i1[o].assign(w + kFxaaColumnPadding, 0);
            frac[o].assign(w + kFxaaColumnPadding, 0.0f);
            for (int x = 0; x < w; ++x) {
                const Float2 pos = pixelCentreUv(x, 0, w, h);
                const Axis a = axisFootprint(pos.x + (static_cast<float>(o - 1) * rcp.x), tex.width, w);
                i0[o][x] = a.i0;
                i1[o][x] = a.i1;
                frac[o][x] = a.frac;
            }
        }
    }
    FxaaColumns view() const {
        return {{i0[0].data(), i0[1].data(), i0[2].data()}, {i1[0].data(), i1[1].data(), i1[2].data()},
                {frac[0].data(), frac[1].data(), frac[2].data()}};
    }
};

// The pass: the early exit of each run of a row as vectors (post/fxaa_simd.h), which store the
// centre fetch of the pixels that exit; the others run the scalar shader, whose first block gives
// the same decision.
template <class Preset, bool kGreenLuma>
void fxaaRows(const FxaaParams& params, const Sampler& tex, raster::ImageView<raster::Rgba8> ldrOut) {
    const int w = ldrOut.width, h = ldrOut.height;
    const Float2 rcp = rcpFrame(w, h);
    const ColumnTables columns(tex, rcp);
    ohref::parallelRows(h, [&](int y) {
        // The y halves for the offsets oy = −1, 0, +1 (GL rows, mapped to image rows)
        FxaaEarlyExitArgs args{columns.view(), {}, params.edgeThreshold, params.edgeThresholdMin, kGreenLuma};
        const Float2 pos = pixelCentreUv(0, y, w, h);
        for (int o = 0; o < 3; ++o) {
            const Axis a = axisFootprint(pos.y + (static_cast<float>(o - 1) * rcp.y), tex.height, h);
            args.rows[o] = {tex.image.row(h - 1 - a.i0).data(), tex.image.row(h - 1 - a.i1).data(), a.frac};
        }
        raster::Rgba8* out = ldrOut.row(y).data();
        FxaaEarlyExitRun run;
        for (int x0 = 0; x0 < w; x0 += kFxaaChunk) {
            const int n = std::min(kFxaaChunk, w - x0);
            fxaaEarlyExitSimd(args, x0, n, run);
            for (int i = 0; i < n; ++i) {
                const int x = x0 + i;
                out[x] = run.exit[i] ? run.stored[i]
                                     : storeUnorm8(fxaaPixelShader<Preset, kGreenLuma>(params, tex, pixelCentreUv(x, y, w, h),
                                                                                       rcp, nullptr));
            }
        }
    });
}

// The preset and the luma channel, chosen once per call (docs/architecture.md §8).
template <class Fn>
auto dispatch(const FxaaParams& params, Fn&& fn) {
    if (params.preset == FxaaPreset::P15)
        return params.lumaFromGreen ? fn.template operator()<Preset15, true>()
                                    : fn.template operator()<Preset15, false>();
    return params.lumaFromGreen ? fn.template operator()<Preset29, true>()
                                : fn.template operator()<Preset29, false>();
}

}  // namespace

raster::Rgba32f fxaaPixel(const FxaaParams& params, raster::ImageView<const raster::Rgba8> ldrIn, int x, int y,
                          FxaaTrace* trace) {
    OHREF_CHECK(x >= 0 && y >= 0 && x < ldrIn.width && y < ldrIn.height, "fxaa: the pixel inside the image");
    const std::array<float, 256> unorm = unormTable();
    const Sampler tex{ldrIn, static_cast<float>(ldrIn.width), static_cast<float>(ldrIn.height), &unorm};
    const Float2 pos = pixelCentreUv(x, y, ldrIn.width, ldrIn.height);
    const Float2 rcp = rcpFrame(ldrIn.width, ldrIn.height);
    return dispatch(params, [&]<class Preset, bool kGreenLuma>() {
        return fxaaPixelShader<Preset, kGreenLuma>(params, tex, pos, rcp, trace);
    });
}

namespace {

// The pass's checks; false when there is nothing to do (an empty image).
bool checkFxaa(raster::ImageView<const raster::Rgba8> ldrIn, raster::ImageView<raster::Rgba8> ldrOut) {
    OHREF_CHECK(ldrIn.width == ldrOut.width && ldrIn.height == ldrOut.height, "fxaa: the output has the LDR input's size");
    if (ldrIn.width == 0 || ldrIn.height == 0) return false;
    // FXAA reads neighbours (up to 31 texels away), so it cannot run in place.
    const raster::Rgba8* inBegin = ldrIn.data;
    const raster::Rgba8* inEnd = ldrIn.data + (ldrIn.height - 1) * ldrIn.stride + ldrIn.width;
    const raster::Rgba8* outBegin = ldrOut.data;
    const raster::Rgba8* outEnd = ldrOut.data + (ldrOut.height - 1) * ldrOut.stride + ldrOut.width;
    const bool overlap = std::less<const raster::Rgba8*>()(inBegin, outEnd) && std::less<const raster::Rgba8*>()(outBegin, inEnd);
    OHREF_CHECK(!overlap, "fxaa: the output does not overlap the input (the pass cannot run in place)");
    return true;
}

// The pass, with the vector early exit or entirely scalar.
template <bool kVector>
void runFxaa(const FxaaParams& params, raster::ImageView<const raster::Rgba8> ldrIn, raster::ImageView<raster::Rgba8> ldrOut) {
    if (!checkFxaa(ldrIn, ldrOut)) return;
    const std::array<float, 256> unorm = unormTable();
    const Sampler tex{ldrIn, static_cast<float>(ldrIn.width), static_cast<float>(ldrIn.height), &unorm};
    dispatch(params, [&]<class Preset, bool kGreenLuma>() {
        if constexpr (kVector)
            fxaaRows<Preset, kGreenLuma>(params, tex, ldrOut);
        else
            fxaaRowsReference<Preset, kGreenLuma>(params, tex, ldrOut);
    });
}

}  // namespace

void fxaa(const FxaaParams& params, raster::ImageView<const raster::Rgba8> ldrIn,
          raster::ImageView<raster::Rgba8> ldrOut) {
    runFxaa<true>(params, ldrIn, ldrOut);
}

void fxaaReference(const FxaaParams& params, raster::ImageView<const raster::Rgba8> ldrIn,
                   raster::ImageView<raster::Rgba8> ldrOut) {
    runFxaa<false>(params, ldrIn, ldrOut);
}

}  // namespace ohref::post
