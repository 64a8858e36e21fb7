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


// The texels a PCF kernel reads along one axis (shading/shadow.cpp Taps<K>), clamped to the edge.
template <PcfKernel K>
HWY_INLINE void pcfTaps(DF df, VF u, int size, VI (&out)[K == PcfKernel::Pcf3x3 ? 3 : K == PcfKernel::Pcf2x2 ? 2 : 1]) {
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

    constexpr int kN = K == PcfKernel::Pcf3x3 ? 3 : K == PcfKernel::Pcf2x2 ? 2 : 1;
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

}  // namespace

void ForwardViewVectors(const ForwardParams& params, ForwardChunk& c) {
    const DF df;
    const int lanes = static_cast<int>(hn::Lanes(df));
    const V3 camera = splat(df, params.cameraPosWorld);
    for (int i = 0; i < c.count; i += lanes) {
        const V3 N = load3(df, c.normal, i);
        const V3 V = normalizeOrZero(df, sub(camera, load3(df, c.pos, i)));
        store3(df, V, c.view, i);
        hn::Store(glmMax(dot(N, V), hn::Zero(df)), df, c.NdotV + i);
        if (params.ibl) {
            // glm::reflect(I, N) = I − (N·dot(N, I))·2, with I = −V.
            const V3 I{hn::Neg(V.x), hn::Neg(V.y), hn::Neg(V.z)};
            store3(df, sub(I, mul(mul(N, dot(N, I)), hn::Set(df, 2.0f))), c.reflected, i);
        }
        if (params.shadowMap) {
            // shade(): shadowAmount(…, posWorld, dot(vertex normal, key light)).
            const V3 pos = load3(df, c.pos, i);
            const VF NdotL = dot(load3(df, c.vertexNormal, i), splat(df, params.lights[0].toLight));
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

void forwardViewVectors(const ForwardParams& params, ForwardChunk& c) { HWY_DYNAMIC_DISPATCH(ForwardViewVectors)(params, c); }
void forwardShadeChunk(const ForwardParams& params, ForwardChunk& c) { HWY_DYNAMIC_DISPATCH(ForwardShadeChunk)(params, c); }

}  // namespace ohref::shading::detail
#endif  // HWY_ONCE
