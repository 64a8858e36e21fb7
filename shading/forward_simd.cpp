// shading/forward_simd.cpp: the forward pass's two vector stages (shading/forward_chunk.h) with
// Highway, compiled once per target (hwy/foreach_target.h) and chosen at run time
// (HWY_DYNAMIC_DISPATCH). The lane arithmetic is shading/brdf.cpp's, shading/ibl.cpp's
// ambientCombine and forward.cpp's shade(), operation for operation.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "shading/forward_simd.cpp"
#include "raster/simd_targets.h"  // before Highway: which targets are compiled
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "raster/half_simd-inl.h"
#include "raster/simd_math-inl.h"
#include "raster/formats.h"
#include "shading/brdf.h"
#include "shading/forward_chunk.h"
#include "shading/shadow.h"

HWY_BEFORE_NAMESPACE();
namespace ohref::shading::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using raster::HWY_NAMESPACE::floorToInt;
using raster::HWY_NAMESPACE::glmMax;
using raster::HWY_NAMESPACE::glmMin;
using raster::HWY_NAMESPACE::storeHalves;

namespace {

using DF = hn::ScalableTag<float>;
using VF = hn::Vec<DF>;
using DI = hn::RebindToSigned<DF>;
using VI = hn::Vec<DI>;

struct V3 {
    VF x, y, z;
};

HWY_INLINE V3 load3(DF df, const ForwardChunk::Plane (&p)[3], int i) {
    return {hn::Load(df, p[0] + i), hn::Load(df, p[1] + i), hn::Load(df, p[2] + i)};
}

HWY_INLINE void store3(DF df, const V3& v, ForwardChunk::Plane (&p)[3], int i) {
    hn::Store(v.x, df, p[0] + i);
    hn::Store(v.y, df, p[1] + i);
    hn::Store(v.z, df, p[2] + i);
}

HWY_INLINE V3 splat(DF df, glm::vec3 v) { return {hn::Set(df, v.x), hn::Set(df, v.y), hn::Set(df, v.z)}; }

// glm::dot of vec3: (x·x' + y·y') + z·z'.
HWY_INLINE VF dot(const V3& a, const V3& b) {
    return hn::Add(hn::Add(hn::Mul(a.x, b.x), hn::Mul(a.y, b.y)), hn::Mul(a.z, b.z));
}

HWY_INLINE V3 add(const V3& a, const V3& b) { return {hn::Add(a.x, b.x), hn::Add(a.y, b.y), hn::Add(a.z, b.z)}; }
HWY_INLINE V3 sub(const V3& a, const V3& b) { return {hn::Sub(a.x, b.x), hn::Sub(a.y, b.y), hn::Sub(a.z, b.z)}; }
HWY_INLINE V3 mul(const V3& a, const V3& b) { return {hn::Mul(a.x, b.x), hn::Mul(a.y, b.y), hn::Mul(a.z, b.z)}; }
HWY_INLINE V3 mul(const V3& a, VF s) { return {hn::Mul(a.x, s), hn::Mul(a.y, s), hn::Mul(a.z, s)}; }
HWY_INLINE V3 div(const V3& a, VF s) { return {hn::Div(a.x, s), hn::Div(a.y, s), hn::Div(a.z, s)}; }
HWY_INLINE V3 select(hn::Mask<DF> m, const V3& a, const V3& b) {
    return {hn::IfThenElse(m, a.x, b.x), hn::IfThenElse(m, a.y, b.y), hn::IfThenElse(m, a.z, b.z)};
}

// forward.cpp normalizeOrZero: len = sqrt(v·v); len > 0 ? v / len : v.
HWY_INLINE V3 normalizeOrZero(DF df, const V3& v) {
    const VF len = hn::Sqrt(dot(v, v));
    return select(hn::Gt(len, hn::Zero(df)), div(v, len), v);
}

// glm::normalize: v · (1 / sqrt(v·v)).
HWY_INLINE V3 normalize(DF df, const V3& v) { return mul(v, hn::Div(hn::Set(df, 1.0f), hn::Sqrt(dot(v, v)))); }

// brdf.cpp schlickWeight: x = clamp(1 − cosθ, 0, 1) (glm::clamp = min(max(x, 0), 1)); (x²·x²)·x.
HWY_INLINE VF schlickWeight(DF df, VF cosTheta) {
    const VF x = glmMin(glmMax(hn::Sub(hn::Set(df, 1.0f), cosTheta), hn::Zero(df)), hn::Set(df, 1.0f));
    const VF x2 = hn::Mul(x, x);
    return hn::Mul(hn::Mul(x2, x2), x);
}

struct Pixel {
    V3 N, V, albedo;
    VF NdotV, metallic, roughness;
    V3 F0;
};

// brdf.cpp cookTorrance for one light, given N·L before the clamp; {diffuse, specular}.
HWY_INLINE void cookTorrance(DF df, const Pixel& p, const V3& L, VF NdotLRaw, const V3& radiance, V3& diffuseOut,
                             V3& specularOut) {
    const VF one = hn::Set(df, 1.0f), zero = hn::Zero(df);
    const V3 H = normalize(df, add(p.V, L));
    const VF NdotL = glmMax(NdotLRaw, zero);
    // distributionGGX(max(N·H, 0), roughness)
    const VF NdotH = glmMax(dot(p.N, H), zero);
    const VF a = hn::Mul(p.roughness, p.roughness);
    const VF a2 = hn::Mul(a, a);
    const VF NdotH2 = hn::Mul(NdotH, NdotH);
    VF denom = hn::Add(hn::Mul(NdotH2, hn::Sub(a2, one)), one);
    denom = hn::Mul(hn::Mul(hn::Set(df, kPi), denom), denom);
    const VF NDF = hn::Div(a2, denom);
    // geometrySmith(NdotV, NdotL, roughness)
    const VF r = hn::Add(p.roughness, one);
    const VF k = hn::Div(hn::Mul(r, r), hn::Set(df, 8.0f));
    const VF oneMinusK = hn::Sub(one, k);
    const VF ggx2 = hn::Div(p.NdotV, hn::Add(hn::Mul(p.NdotV, oneMinusK), k));
    const VF ggx1 = hn::Div(NdotL, hn::Add(hn::Mul(NdotL, oneMinusK), k));
    const VF G = hn::Mul(ggx1, ggx2);
    // fresnelSchlick(max(H·V, 0), F0) = F0 + (1 − F0)·w
    const VF w = schlickWeight(df, glmMax(dot(H, p.V), zero));
    const V3 ones{one, one, one};
    const V3 F = add(p.F0, mul(sub(ones, p.F0), w));

    const V3 numerator = mul(F, hn::Mul(NDF, G));
    const VF denominator = hn::Add(hn::Mul(hn::Mul(hn::Set(df, 4.0f), p.NdotV), NdotL), hn::Set(df, 0.0001f));
    const V3 specular = div(numerator, denominator);
    const V3 kD = mul(sub(ones, F), hn::Sub(one, p.metallic));
    const V3 diffuse = div(mul(kD, p.albedo), hn::Set(df, kPi));
    diffuseOut = mul(mul(diffuse, radiance), NdotL);
    specularOut = mul(mul(specular, radiance), NdotL);
}


// Taps of a PCF kernel along one axis.
template <PcfKernel K>
constexpr int kPcfTaps = K == PcfKernel::Pcf3x3 ? 3 : K == PcfKernel::Pcf2x2 ? 2 : 1;

// The texels a PCF kernel reads along one axis (shading/shadow.cpp Taps<K>), clamped to the edge.
template <PcfKernel K>
HWY_INLINE void pcfTaps(DF df, VF u, int size, VI (&out)[kPcfTaps<K>]) {
    const DI di;
    const VI zero = hn::Zero(di), last = hn::Set(di, size - 1);
    const VF sizeF = hn::Set(df, static_cast<float>(size));
    const auto clampTexel = [&](VI i) { return hn::Min(hn::Max(i, zero), last); };
    if constexpr (K == PcfKernel::Pcf3x3) {
        // nearestTexel(u + k·texelSize), texelSize = 1/W, k = −1, 0, 1.
        const float texelSize = 1.0f / static_cast<float>(size);
        for (int k = -1; k <= 1; ++k)
            out[k + 1] = clampTexel(floorToInt(df, hn::Mul(hn::Add(u, hn::Set(df, static_cast<float>(k) * texelSize)), sizeF)));
    } else if constexpr (K == PcfKernel::Pcf2x2) {
        const VI i0 = floorToInt(df, hn::Sub(hn::Mul(u, sizeF), hn::Set(df, 0.5f)));
        out[0] = clampTexel(i0);
        out[1] = clampTexel(hn::Add(i0, hn::Set(di, 1)));
    } else {
        out[0] = clampTexel(floorToInt(df, hn::Mul(u, sizeF)));
    }
}

// pcfShadow<K> (shading/shadow.cpp) for a vector of pixels: the light-space position, the
// range test, the bias, then (1/n)·Σ [currentDepth − bias > depth] over the kernel's taps,
// compared in code space for 24-bit codes (shadowCodeBound) and as floats for float32 depth.
template <PcfKernel K>
HWY_INLINE VF pcfShadow(DF df, const ShadowMap& map, const glm::mat4& m, const V3& pos, VF NdotL) {
    const DI di;
    const hn::RebindToUnsigned<DF> du;
    // lightTexCoords: clip = ((m0·x + m1·y) + m2·z) + m3; ndc = clip.xyz / w; ndc·0.5 + 0.5.
    const auto clip = [&](int c) {
        return hn::Add(hn::Add(hn::Add(hn::Mul(hn::Set(df, m[0][c]), pos.x), hn::Mul(hn::Set(df, m[1][c]), pos.y)),
                               hn::Mul(hn::Set(df, m[2][c]), pos.z)),
                       hn::Set(df, m[3][c]));
    };
    const VF w = clip(3);
    const VF half = hn::Set(df, 0.5f), one = hn::Set(df, 1.0f), zero = hn::Zero(df);
    const VF px = hn::Add(hn::Mul(hn::Div(clip(0), w), half), half);
    const VF py = hn::Add(hn::Mul(hn::Div(clip(1), w), half), half);
    const VF pz = hn::Add(hn::Mul(hn::Div(clip(2), w), half), half);
    // Lit beyond the far plane or outside the map, NaN included.
    const auto inside = hn::And(hn::And(hn::Le(pz, one), hn::And(hn::Ge(px, zero), hn::Le(px, one))),
                                hn::And(hn::Ge(py, zero), hn::Le(py, one)));
    if (hn::AllFalse(df, inside)) return zero;
    // shadowBias: max(0.05·(1 − N·L), 0.005)
    const VF bias = glmMax(hn::Mul(hn::Set(df, 0.05f), hn::Sub(one, NdotL)), hn::Set(df, 0.005f));
    const VF threshold = hn::Sub(pz, bias);

    constexpr int kN = kPcfTaps<K>;
    VI s[kN], t[kN];
    pcfTaps<K>(df, hn::IfThenElseZero(inside, px), map.size, s);
    pcfTaps<K>(df, hn::IfThenElseZero(inside, py), map.size, t);
    const std::int32_t* codes = reinterpret_cast<const std::int32_t*>(map.depth.data());
    const bool unorm24 = raster::depthStorage() == raster::DepthStorage::Unorm24;
    VI bound = hn::Zero(di);
    if (unorm24) {
        HWY_ALIGN float lanes[HWY_MAX_BYTES / sizeof(float)];
        HWY_ALIGN std::int32_t bounds[HWY_MAX_BYTES / sizeof(float)];
        hn::Store(threshold, df, lanes);
        for (std::size_t i = 0; i < hn::Lanes(df); ++i) bounds[i] = static_cast<std::int32_t>(shadowCodeBound(lanes[i]));
        bound = hn::Load(di, bounds);
    }
    const VI sizeI = hn::Set(di, map.size), lastRow = hn::Set(di, map.size - 1);
    VF shadowed = zero;
    for (int j = 0; j < kN; ++j) {
        // GL texel (s, t), t counted from the bottom row: row size − 1 − t.
        const VI row = hn::Mul(hn::Sub(lastRow, t[j]), sizeI);
        for (int i = 0; i < kN; ++i) {
            const VI code = hn::GatherIndex(di, codes, hn::Add(row, s[i]));
            const auto hit = unorm24 ? hn::RebindMask(df, hn::Lt(code, bound))
                                     : hn::Gt(threshold, hn::BitCast(df, hn::BitCast(du, code)));
            shadowed = hn::Add(shadowed, hn::IfThenElseZero(hit, one));
        }
    }
    return hn::IfThenElseZero(inside, hn::Div(shadowed, hn::Set(df, static_cast<float>(kN * kN))));
}


// detail::floorSmall: t = (float)(int)x; t > x ? t − 1 : t (not Floor: floorSmall(−0) is +0).
// Lanes whose x is NaN or beyond 2²⁴ (which the scalar form converts with undefined behaviour)
// convert 0 instead, so the gathers stay inside the maps; their colour is still NaN, from the
// weights, which come from the unchanged x.
HWY_INLINE VF floorSmall(DF df, VF x) {
    const DI di;
    const VF safe = hn::IfThenElseZero(hn::Lt(hn::Abs(x), hn::Set(df, 16777216.0f)), x);
    const VF t = hn::ConvertTo(df, hn::ConvertTo(di, safe));
    return hn::IfThenElse(hn::Gt(t, safe), hn::Sub(t, hn::Set(df, 1.0f)), t);
}

// GLSL mix(x, y, a) = x·(1 − a) + y·a (detail::mixVec).
HWY_INLINE VF mix(DF df, VF x, VF y, VF a) { return hn::Add(hn::Mul(x, hn::Sub(hn::Set(df, 1.0f), a)), hn::Mul(y, a)); }
HWY_INLINE V3 mix(DF df, const V3& x, const V3& y, VF a) { return {mix(df, x.x, y.x, a), mix(df, x.y, y.y, a), mix(df, x.z, y.z, a)}; }

// shading::selectFace: the major axis (ties x > y > z), s = ½(sc/|ma| + 1), t = ½(tc/|ma| + 1).
HWY_INLINE VI selectFace(DF df, const V3& d, VF& s, VF& t) {
    const DI di;
    const VF zero = hn::Zero(df);
    const VF ax = hn::Abs(d.x), ay = hn::Abs(d.y), az = hn::Abs(d.z);
    const auto xMajor = hn::And(hn::Ge(ax, ay), hn::Ge(ax, az));
    const auto yMajor = hn::AndNot(xMajor, hn::Ge(ay, az));
    const auto xPos = hn::Ge(d.x, zero), yPos = hn::Ge(d.y, zero), zPos = hn::Ge(d.z, zero);
    const auto faceOf = [&](auto positive, int face) {
        return hn::IfThenElse(hn::RebindMask(di, positive), hn::Set(di, face), hn::Set(di, face + 1));
    };
    const VI face = hn::IfThenElse(hn::RebindMask(di, xMajor), faceOf(xPos, kPosX),
                                   hn::IfThenElse(hn::RebindMask(di, yMajor), faceOf(yPos, kPosY), faceOf(zPos, kPosZ)));
    const VF sc = hn::IfThenElse(xMajor, hn::IfThenElse(xPos, hn::Neg(d.z), d.z),
                                 hn::IfThenElse(yMajor, d.x, hn::IfThenElse(zPos, d.x, hn::Neg(d.x))));
    const VF tc = hn::IfThenElse(yMajor, hn::IfThenElse(yPos, d.z, hn::Neg(d.z)), hn::Neg(d.y));
    const VF ma = hn::IfThenElse(xMajor, ax, hn::IfThenElse(yMajor, ay, az));
    const VF half = hn::Set(df, 0.5f), one = hn::Set(df, 1.0f);
    s = hn::Mul(half, hn::Add(hn::Div(sc, ma), one));
    t = hn::Mul(half, hn::Add(hn::Div(tc, ma), one));
    return face;
}

// SeamlessCube::bilinear for a vector of (face, s, t, level): the padded face's four texels,
// gathered, mixed as detail::mixVec.
HWY_INLINE V3 bilinearCube(DF df, const CubeLanes& cube, VI face, VF s, VF t, VI level) {
    const DI di;
    const VI W = hn::GatherIndex(di, cube.sizes.data(), level);
    const VF Wf = hn::ConvertTo(df, W);
    const VF half = hn::Set(df, 0.5f);
    const VF x = hn::Sub(hn::Mul(s, Wf), half), y = hn::Sub(hn::Mul(t, Wf), half);
    const VF fx = floorSmall(df, x), fy = floorSmall(df, y);
    const VF a = hn::Sub(x, fx), b = hn::Sub(y, fy);
    // i0, j0 ∈ [−1, W − 1] for s, t ∈ [0, 1]; the clamp only keeps other lanes inside the face.
    const VI minusOne = hn::Set(di, -1), oneI = hn::Set(di, 1), three = hn::Set(di, 3);
    const VI i0 = hn::Min(hn::Max(hn::ConvertTo(di, fx), minusOne), hn::Sub(W, oneI));
    const VI j0 = hn::Min(hn::Max(hn::ConvertTo(di, fy), minusOne), hn::Sub(W, oneI));
    const VI stride = hn::Mul(hn::Add(W, hn::Set(di, 2)), three);
    const VI offset = hn::GatherIndex(di, cube.offsets.data(), hn::Add(hn::Mul(level, hn::Set(di, 6)), face));
    const VI r0 = hn::Add(hn::Add(offset, hn::Mul(hn::Add(j0, oneI), stride)), hn::Mul(hn::Add(i0, oneI), three));
    const VI r1 = hn::Add(r0, stride);
    const auto texel = [&](VI index) {
        return V3{hn::GatherIndex(df, cube.texels, index), hn::GatherIndex(df, cube.texels, hn::Add(index, oneI)),
                  hn::GatherIndex(df, cube.texels, hn::Add(index, hn::Set(di, 2)))};
    };
    const V3 t00 = texel(r0), t10 = texel(hn::Add(r0, three)), t01 = texel(r1), t11 = texel(hn::Add(r1, three));
    return mix(df, mix(df, t00, t10, a), mix(df, t01, t11, a), b);
}

// SeamlessCube::sample(dir, lod): λ = clamp(lod, 0, levels − 1), levels floor(λ) and floor(λ) + 1
// mixed by frac(λ), the lower level alone where frac(λ) = 0 or there is no level above.
HWY_INLINE V3 sampleCube(DF df, const CubeLanes& cube, const V3& dir, VF lod) {
    const DI di;
    VF s, t;
    const VI face = selectFace(df, dir, s, t);
    const VF top = hn::Set(df, static_cast<float>(cube.levels - 1)), zero = hn::Zero(df);
    // std::clamp: lod < 0 ? 0 : (top < lod ? top : lod)
    const VF lambda = hn::IfThenElse(hn::Lt(lod, zero), zero, hn::IfThenElse(hn::Lt(top, lod), top, lod));
    const VF fl = floorSmall(df, lambda);
    const VF frac = hn::Sub(lambda, fl);
    const VI topI = hn::Set(di, cube.levels - 1);
    const VI l0 = hn::Min(hn::Max(hn::ConvertTo(di, fl), hn::Zero(di)), topI);
    const V3 c0 = bilinearCube(df, cube, face, s, t, l0);
    const VI above = hn::Add(l0, hn::Set(di, 1));
    const auto lowerOnly = hn::Or(hn::Eq(frac, zero), hn::RebindMask(df, hn::Gt(above, topI)));
    if (hn::AllTrue(df, lowerOnly)) return c0;
    const V3 c1 = bilinearCube(df, cube, face, s, t, hn::Min(above, topI));
    return select(lowerOnly, c0, mix(df, c0, c1, frac));
}

// shading::sampleBrdfLut: bilinear with the edge clamped, floor as std::floor.
HWY_INLINE void sampleBrdfLut(DF df, const IblLanes& ibl, VF NdotV, VF roughness, VF& A, VF& B) {
    const DI di;
    const VF half = hn::Set(df, 0.5f), one = hn::Set(df, 1.0f);
    const VF x = hn::Sub(hn::Mul(NdotV, hn::Set(df, static_cast<float>(ibl.lutWidth))), half);
    const VF y = hn::Sub(hn::Mul(roughness, hn::Set(df, static_cast<float>(ibl.lutHeight))), half);
    const VF limit = hn::Set(df, 16777216.0f);
    const VF fx = hn::Floor(x), fy = hn::Floor(y);
    const VF a = hn::Sub(x, fx), b = hn::Sub(y, fy);
    const auto toInt = [&](VF f) { return hn::ConvertTo(di, hn::IfThenElseZero(hn::Lt(hn::Abs(f), limit), f)); };
    const VI i0 = toInt(fx), j0 = toInt(fy);
    const VI zeroI = hn::Zero(di), oneI = hn::Set(di, 1);
    const VI lastX = hn::Set(di, ibl.lutWidth - 1), lastY = hn::Set(di, ibl.lutHeight - 1);
    const auto clampTo = [&](VI i, VI last) { return hn::Min(hn::Max(i, zeroI), last); };
    const VI ia = clampTo(i0, lastX), ib = clampTo(hn::Add(i0, oneI), lastX);
    const VI ja = clampTo(j0, lastY), jb = clampTo(hn::Add(j0, oneI), lastY);
    const VI widthI = hn::Set(di, ibl.lutWidth), two = hn::Set(di, 2);
    const auto at = [&](VI i, VI j, int channel) {
        return hn::GatherIndex(df, ibl.lut, hn::Add(hn::Mul(hn::Add(hn::Mul(j, widthI), i), two), hn::Set(di, channel)));
    };
    const VF oneMinusA = hn::Sub(one, a), oneMinusB = hn::Sub(one, b);
    VF out[2];
    for (int ch = 0; ch < 2; ++ch) {
        const VF r0 = hn::Add(hn::Mul(at(ia, ja, ch), oneMinusA), hn::Mul(at(ib, ja, ch), a));
        const VF r1 = hn::Add(hn::Mul(at(ia, jb, ch), oneMinusA), hn::Mul(at(ib, jb, ch), a));
        out[ch] = hn::Add(hn::Mul(r0, oneMinusB), hn::Mul(r1, b));
    }
    A = out[0];
    B = out[1];
}

}  // namespace

void ForwardViewVectors(const ForwardParams& params, const IblLanes* ibl, ForwardChunk& c) {
    const DF df;
    const int lanes = static_cast<int>(hn::Lanes(df));
    const V3 camera = splat(df, params.cameraPosWorld);
    const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    for (int i = 0; i < c.count; i += lanes) {
        // forward.cpp normals(): the vertex normal, then the tangent-space normal map.
        V3 vertexNormal = normalizeOrZero(df, load3(df, c.vertexNormal, i));
        vertexNormal = select(hn::Gt(hn::Load(df, c.flip + i), zero),
                              V3{hn::Neg(vertexNormal.x), hn::Neg(vertexNormal.y), hn::Neg(vertexNormal.z)}, vertexNormal);
        store3(df, vertexNormal, c.vertexNormal, i);
        V3 N = vertexNormal;
        const auto mapped = hn::Gt(hn::Load(df, c.normalMapped + i), zero);
        if (!hn::AllFalse(df, mapped)) {
            const VF two = hn::Set(df, 2.0f);
            const VF x = hn::Sub(hn::Mul(hn::Load(df, c.normalTexel[0] + i), two), one);
            const VF y = hn::Sub(hn::Mul(hn::Load(df, c.normalTexel[1] + i), two), one);
            // std::fmax(0, v): 0 for NaN; v is never −0 here, so the select is exact.
            const VF v = hn::Sub(hn::Sub(one, hn::Mul(x, x)), hn::Mul(y, y));
            const VF z = hn::Sqrt(hn::IfThenElse(hn::Gt(v, zero), v, zero));
            const V3& n = vertexNormal;
            const V3 T{hn::Load(df, c.tangent[0] + i), hn::Load(df, c.tangent[1] + i), hn::Load(df, c.tangent[2] + i)};
            const V3 tan = normalizeOrZero(df, sub(T, mul(n, dot(n, T))));
            // glm::cross(n, tan)·w
            const V3 cross{hn::Sub(hn::Mul(n.y, tan.z), hn::Mul(tan.y, n.z)), hn::Sub(hn::Mul(n.z, tan.x), hn::Mul(tan.z, n.x)),
                           hn::Sub(hn::Mul(n.x, tan.y), hn::Mul(tan.x, n.y))};
            const V3 bit = mul(cross, hn::Load(df, c.tangent[3] + i));
            const VF scale = hn::Load(df, c.normalScale + i);
            N = select(mapped, normalizeOrZero(df, add(add(mul(tan, hn::Mul(x, scale)), mul(bit, hn::Mul(y, scale))), mul(n, z))), N);
        }
        store3(df, N, c.normal, i);
        const V3 V = normalizeOrZero(df, sub(camera, load3(df, c.pos, i)));
        store3(df, V, c.view, i);
        const VF NdotV = glmMax(dot(N, V), zero);
        hn::Store(NdotV, df, c.NdotV + i);
        if (ibl) {
            // ambientIbl: R = glm::reflect(−V, N) = I − (N·dot(N, I))·2 with I = −V; irradiance at
            // N (level 0), prefiltered at R and roughness·maxReflectionLod, the LUT.
            const V3 I{hn::Neg(V.x), hn::Neg(V.y), hn::Neg(V.z)};
            const V3 R = sub(I, mul(mul(N, dot(N, I)), hn::Set(df, 2.0f)));
            const VF roughness = hn::Load(df, c.roughness + i);
            VF s, t;
            const VI face = selectFace(df, N, s, t);
            store3(df, bilinearCube(df, ibl->irradiance, face, s, t, hn::Zero(DI())), c.irradiance, i);
            const VF lod = hn::Mul(roughness, hn::Set(df, static_cast<float>(params.ibl->prefiltered.levels - 1)));
            store3(df, sampleCube(df, ibl->prefiltered, R, lod), c.prefiltered, i);
            VF A, B;
            sampleBrdfLut(df, *ibl, NdotV, roughness, A, B);
            hn::Store(A, df, c.brdfA + i);
            hn::Store(B, df, c.brdfB + i);
        }
        if (params.shadowMap) {
            // shade(): shadowAmount(…, posWorld, dot(vertex normal, key light)).
            const V3 pos = load3(df, c.pos, i);
            const VF NdotL = dot(vertexNormal, splat(df, params.lights[0].toLight));
            const ShadowMap& map = *params.shadowMap;
            const glm::mat4& m = params.shadow.lightViewProjection;
            VF shadow;
            switch (params.shadow.kernel) {
                case PcfKernel::Pcf3x3: shadow = pcfShadow<PcfKernel::Pcf3x3>(df, map, m, pos, NdotL); break;
                case PcfKernel::Pcf2x2: shadow = pcfShadow<PcfKernel::Pcf2x2>(df, map, m, pos, NdotL); break;
                default: shadow = pcfShadow<PcfKernel::Hard1x1>(df, map, m, pos, NdotL); break;
            }
            hn::Store(shadow, df, c.keyShadow + i);
        }
    }
}

void ForwardShadeChunk(const ForwardParams& params, ForwardChunk& c) {
    const DF df;
    const int lanes = static_cast<int>(hn::Lanes(df));
    const VF one = hn::Set(df, 1.0f), zero = hn::Zero(df);
    const V3 zeros{zero, zero, zero}, ones{one, one, one};
    for (int i = 0; i < c.count; i += lanes) {
        Pixel p;
        p.N = load3(df, c.normal, i);
        p.V = load3(df, c.view, i);
        p.albedo = load3(df, c.albedo, i);
        p.NdotV = hn::Load(df, c.NdotV + i);
        p.metallic = hn::Load(df, c.metallic + i);
        p.roughness = hn::Load(df, c.roughness + i);
        // baseReflectivity: (0.04·(1 − metallic)) + albedo·metallic
        const VF oneMinusMetallic = hn::Sub(one, p.metallic);
        const VF F0base = hn::Mul(hn::Set(df, 0.04f), oneMinusMetallic);
        p.F0 = add(V3{F0base, F0base, F0base}, mul(p.albedo, p.metallic));

        // Direct light: a light behind the surface is left out of the sums (shade() skips it).
        V3 diffuse = zeros, specular = zeros;
        for (std::size_t l = 0; l < params.lights.size(); ++l) {
            const DirectionalLight& light = params.lights[l];
            const V3 L = splat(df, light.toLight);
            const VF NdotLRaw = dot(p.N, L);
            const auto lit = hn::Gt(NdotLRaw, zero);
            if (hn::AllFalse(df, lit)) continue;
            V3 radiance = splat(df, light.radiance);
            if (l == 0 && params.shadowMap) radiance = mul(radiance, hn::Sub(one, hn::Load(df, c.keyShadow + i)));
            V3 d, s;
            cookTorrance(df, p, L, NdotLRaw, radiance, d, s);
            diffuse = select(lit, add(diffuse, d), diffuse);
            specular = select(lit, add(specular, s), specular);
        }
        const VF ao = hn::Load(df, c.ao + i);
        const V3 directDiffuse = mul(diffuse, ao);

        // ambientIbl's combine (ibl.cpp ambientCombine), occlusion on its diffuse part.
        V3 iblDiffuse = zeros, iblSpecular = zeros;
        if (params.ibl) {
            const VF w = schlickWeight(df, p.NdotV);
            const VF oneMinusRoughness = hn::Sub(one, p.roughness);
            const V3 roughMax{glmMax(oneMinusRoughness, p.F0.x), glmMax(oneMinusRoughness, p.F0.y),
                              glmMax(oneMinusRoughness, p.F0.z)};
            const V3 F = add(p.F0, mul(sub(roughMax, p.F0), w));
            const V3 kD = mul(sub(ones, F), oneMinusMetallic);
            iblDiffuse = mul(mul(kD, mul(load3(df, c.irradiance, i), p.albedo)), ao);
            const VF A = hn::Load(df, c.brdfA + i), B = hn::Load(df, c.brdfB + i);
            iblSpecular = mul(load3(df, c.prefiltered, i), add(mul(F, A), V3{B, B, B}));
        }
        const V3 color = add(add(add(iblDiffuse, iblSpecular), add(directDiffuse, specular)), load3(df, c.emissive, i));
        const V3 totalDiffuse = add(directDiffuse, iblDiffuse);
        storeHalves(df, color.x, c.color[0] + i);
        storeHalves(df, color.y, c.color[1] + i);
        storeHalves(df, color.z, c.color[2] + i);
        storeHalves(df, totalDiffuse.x, c.diffuse[0] + i);
        storeHalves(df, totalDiffuse.y, c.diffuse[1] + i);
        storeHalves(df, totalDiffuse.z, c.diffuse[2] + i);
        // Linear view depth: −(((v02·x + v12·y) + v22·z) + v32).
        const glm::mat4& m = params.view;
        const V3 pos = load3(df, c.pos, i);
        const VF depth = hn::Add(hn::Add(hn::Add(hn::Mul(hn::Set(df, m[0][2]), pos.x), hn::Mul(hn::Set(df, m[1][2]), pos.y)),
                                         hn::Mul(hn::Set(df, m[2][2]), pos.z)),
                                 hn::Set(df, m[3][2]));
        hn::Store(hn::Neg(depth), df, c.viewDepth + i);
    }
}

}  // namespace ohref::shading::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ohref::shading::detail {

HWY_EXPORT(ForwardViewVectors);
HWY_EXPORT(ForwardShadeChunk);

void forwardViewVectors(const ForwardParams& params, const IblLanes* ibl, ForwardChunk& c) {
    HWY_DYNAMIC_DISPATCH(ForwardViewVectors)(params, ibl, c);
}
void forwardShadeChunk(const ForwardParams& params, ForwardChunk& c) { HWY_DYNAMIC_DISPATCH(ForwardShadeChunk)(params, c); }

}  // namespace ohref::shading::detail
#endif  // HWY_ONCE
