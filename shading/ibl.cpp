#include "shading/ibl.h"

#include "raster/formats.h"
#include "shading/brdf.h"
#include "raster/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>

namespace ohref::shading {

namespace {

// Runs body(face, y) for every row of every face of a size² level: one task per (face, row) in
// fixed blocks of 2 rows, so the partition does not depend on the thread count and every texel
// has one writer (docs/architecture.md §7). No reduction crosses a task.
template <class Body>
void forEachFaceRow(int size, const Body& body) {
    ohref::parallelFor(
        tbb::blocked_range<int>(0, 6 * size, 2),
        [&](const tbb::blocked_range<int>& r) {
            for (int fy = r.begin(); fy != r.end(); ++fy) body(fy / size, fy % size);
        },
        tbb::simple_partitioner());
}

// The GGX half vectors of one roughness around N = +Z, in sample order, exactly as the shader
// builds them (importanceSampleGGX with its up = (1, 0, 0) frame for N = +Z).
std::vector<glm::vec3> brdfHalfVectors(float roughness, int sampleCount) {
    std::vector<glm::vec3> H(static_cast<std::size_t>(sampleCount));
    const auto N = static_cast<std::uint32_t>(sampleCount);
    for (std::uint32_t i = 0; i < N; ++i)
        H[i] = importanceSampleGGX(hammersley(i, N), glm::vec3(0.0f, 0.0f, 1.0f), roughness);
    return H;
}

// shading::geometrySchlickGGX's formula, x/(x(1 − k) + k), here so that it inlines into the LUT's
// 268M-iteration loop (brdf.cpp is another translation unit); same operations, same bits.
inline float schlickG1(float NdotX, float k) { return NdotX / ((NdotX * (1.0f - k)) + k); }

// docs/algorithms.md §4.2 IntegrateBRDF given the half vectors (see integrateBrdf for the derivation).
glm::vec2 integrateBrdfWith(float NdotV, float roughness, const std::vector<glm::vec3>& halfVectors) {
    const glm::vec3 V(std::sqrt(1.0f - (NdotV * NdotV)), 0.0f, NdotV);
    const float k = (roughness * roughness) / 2.0f;  // the IBL k = α/2 (Karis 2013)
    // G1(n·v) does not depend on the sample: computed once (same bits as in the loop).
    const float ggxV = schlickG1(std::max(V.z, 0.0f), k);
    float A = 0.0f, B = 0.0f;
    for (const glm::vec3& H : halfVectors) {
        const glm::vec3 L = glm::normalize(((2.0f * glm::dot(V, H)) * H) - V);
        const float NdotL = std::max(L.z, 0.0f);
        const float NdotH = std::max(H.z, 0.0f);
        const float VdotH = std::max(glm::dot(V, H), 0.0f);
        if (NdotL > 0.0f) {
            // GeometrySmith: ggx1 (light) · ggx2 (view), both with the IBL k.
            const float G = schlickG1(NdotL, k) * ggxV;
            const float G_Vis = (G * VdotH) / (NdotH * NdotV);
            // pow(1 − VdotH, 5) as the exact product (x²·x²)·x, as shading/brdf.cpp does.
            const float x = 1.0f - VdotH, x2 = x * x;
            const float Fc = (x2 * x2) * x;
            A += (1.0f - Fc) * G_Vis;
            B += Fc * G_Vis;
        }
    }
    const float n = static_cast<float>(halfVectors.size());
    return {A / n, B / n};
}

glm::vec2 toVec2(const Rg32f& c) { return {c.r, c.g}; }

}  // namespace

// docs/algorithms.md §4.1 (LearnOpenGL RadicalInverse_VdC): reverse the 32 bits of i, times 2^−32.
glm::vec2 hammersley(std::uint32_t i, std::uint32_t N) {
    std::uint32_t bits = i;
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    const float vdc = static_cast<float>(bits) * 2.3283064365386963e-10f;
    return {static_cast<float>(i) / static_cast<float>(N), vdc};
}

// Karis 2013 / LearnOpenGL ImportanceSampleGGX, docs/algorithms.md §4.1. The GGX pdf of the half
// vector is D(h)·cosθ_h; inverting its CDF in cos²θ gives
//   cosθ = sqrt((1 − ξ₂)/(1 + (α² − 1)·ξ₂)),  φ = 2π·ξ₁,
// and H is rotated from the tangent frame (up = Z unless |N.z| ≥ 0.999, T = up × N, B = N × T).
glm::vec3 importanceSampleGGX(glm::vec2 Xi, glm::vec3 N, float roughness) {
    const float a = roughness * roughness;
    const float phi = (2.0f * kIblPi) * Xi.x;
    const float cosTheta = std::sqrt((1.0f - Xi.y) / (1.0f + (((a * a) - 1.0f) * Xi.y)));
    const float sinTheta = std::sqrt(1.0f - (cosTheta * cosTheta));
    const glm::vec3 H(std::cos(phi) * sinTheta, std::sin(phi) * sinTheta, cosTheta);
    const glm::vec3 up = std::fabs(N.z) < 0.999f ? glm::vec3(0.0f, 0.0f, 1.0f) : glm::vec3(1.0f, 0.0f, 0.0f);
    const glm::vec3 tangent = glm::normalize(glm::cross(up, N));
    const glm::vec3 bitangent = glm::cross(N, tangent);
    return glm::normalize(((tangent * H.x) + (bitangent * H.y)) + (N * H.z));
}

// Karis 2013 split sum, LearnOpenGL 2.2.1.brdf.fs, docs/algorithms.md §4.2. With f = D·G·F/(4·n·l·n·v)
// and Schlick F = F0 + (1 − F0)·Fc, Fc = (1 − v·h)^5, the integral ∫ f·n·l dl splits into
//   F0·∫ (f/F)(1 − Fc)·n·l + ∫ (f/F)·Fc·n·l = F0·A + B.
// Sampling h with pdf_h = D·n·h, so pdf_l = D·n·h/(4·v·h), each sample weighs
//   (f/F)·n·l/pdf_l = G·v·h/(n·h·n·v) = G_Vis   (D, the 4 and n·l cancel);
// hence  A = (1/N)·Σ (1 − Fc)·G_Vis,  B = (1/N)·Σ Fc·G_Vis  over samples with n·l > 0.
// Sums in float, as the shader (1024 terms; the spec's float32 and float64 agree to ≤ 3e-7).
glm::vec2 integrateBrdf(float NdotV, float roughness, int sampleCount) {
    return integrateBrdfWith(NdotV, roughness, brdfHalfVectors(roughness, sampleCount));
}

// LearnOpenGL 2.2.1.prefilter.fs, docs/algorithms.md §4.3, in the tangent frame of N = V = R = +Z:
// H from importanceSampleGGX's (φ, θ) without the frame, L = normalize(2(V·H)H − V), so
// N·L = 2(N·H)² − 1. Filtered importance sampling (Křivánek & Colbert 2007): the sample's solid
// angle saSample = 1/(N·pdf + 1e-4) with pdf = D·n·h/(4·h·v) + 1e-4 is compared with one texel
// of the source, saTexel = 4π/(6·W²):  mip = 0.5·log2(saSample/saTexel), 0 for roughness 0.
std::vector<PrefilterSample> prefilterSampleSet(float roughness, int sampleCount, int environmentSize) {
    std::vector<PrefilterSample> samples;
    samples.reserve(static_cast<std::size_t>(sampleCount));
    const float a = roughness * roughness;
    const float W = static_cast<float>(environmentSize);
    const float saTexel = (4.0f * kIblPi) / ((6.0f * W) * W);
    const auto N = static_cast<std::uint32_t>(sampleCount);
    for (std::uint32_t i = 0; i < N; ++i) {
        const glm::vec2 Xi = hammersley(i, N);
        const float phi = (2.0f * kIblPi) * Xi.x;
        const float cosTheta = std::sqrt((1.0f - Xi.y) / (1.0f + (((a * a) - 1.0f) * Xi.y)));
        const float sinTheta = std::sqrt(1.0f - (cosTheta * cosTheta));
        const glm::vec3 H(std::cos(phi) * sinTheta, std::sin(phi) * sinTheta, cosTheta);
        const glm::vec3 L = glm::normalize(((2.0f * H.z) * H) - glm::vec3(0.0f, 0.0f, 1.0f));
        const float NdotL = std::max(L.z, 0.0f);
        if (!(NdotL > 0.0f)) continue;
        const float NdotH = std::max(H.z, 0.0f), HdotV = NdotH;
        const float D = distributionGGX(NdotH, roughness);
        const float pdf = ((D * NdotH) / (4.0f * HdotV)) + 0.0001f;
        const float saSample = 1.0f / ((static_cast<float>(sampleCount) * pdf) + 0.0001f);
        const float mip = roughness == 0.0f ? 0.0f : 0.5f * std::log2(saSample / saTexel);
        samples.push_back({L, NdotL, mip});
    }
    return samples;
}

// docs/algorithms.md §4.4, the loops of irradiance_convolution.fs with their float loop variables:
// φ += 0.025 while φ < 2π (252 steps), θ += 0.025 while θ < π/2 (63 steps).
std::vector<IrradianceSample> irradianceSampleSet() {
    std::vector<IrradianceSample> samples;
    samples.reserve(252 * 63);
    const float sampleDelta = 0.025f;
    for (float phi = 0.0f; phi < 2.0f * kIblPi; phi += sampleDelta)
        for (float theta = 0.0f; theta < 0.5f * kIblPi; theta += sampleDelta) {
            const glm::vec3 dir(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
            samples.push_back({dir, std::cos(theta) * std::sin(theta)});
        }
    return samples;
}

// Irradiance E(N) = ∫ L(l)·(n·l) dl over the hemisphere. In (φ, θ) with dl = sinθ dθ dφ, a
// Riemann sum with steps Δφ = Δθ = 0.025 and count = 252·63 samples reads
//   E ≈ Δφ·Δθ·Σ L·cosθ·sinθ ≈ π²·Σ L·cosθ·sinθ / count   (Δφ·Δθ·count ≈ 2π·π/2 = π²),
// and the shader stores E/π (Lambert's 1/π folded in), so
//   irradiance = π·Σ L(dir)·cosθ·sinθ / count.
// For L ≡ 1 this is 0.997211, not 1 (the Riemann bias; docs/algorithms.md §4.4). Frame per §9.4:
// right = normalize(up × N), up' = N × right, up = Z when |N.y| > 0.999, else Y. The sum runs in
// double (15 876 terms of float products, each exact in double): a constant environment then gives
// π·c·Σw/count with one final rounding, the same value for every texel and any summation length.
// The environment is read at the fixed LOD log2(envSize/size) (header: the one departure).
CubeMap convolveIrradiance(const CubeMap& environment, int size) {
    CubeMap out = makeCubeMap(size, 1);
    const std::vector<IrradianceSample> samples = irradianceSampleSet();
    const SeamlessCube env(environment);
    const int lod = std::clamp(static_cast<int>(std::log2(static_cast<double>(environment.size) / size) + 0.5),
                               0, environment.levels - 1);
    const double count = static_cast<double>(samples.size());
    forEachFaceRow(size, [&](int face, int y) {
        for (int x = 0; x < size; ++x) {
            const glm::vec3 N = texelDirection(face, x, y, size);
            const glm::vec3 up = std::fabs(N.y) > 0.999f ? glm::vec3(0.0f, 0.0f, 1.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
            const glm::vec3 right = glm::normalize(glm::cross(up, N));
            const glm::vec3 up2 = glm::cross(N, right);
            glm::dvec3 sum(0.0);
            for (const IrradianceSample& s : samples) {
                const glm::vec3 dir = ((right * s.dir.x) + (up2 * s.dir.y)) + (N * s.dir.z);
                sum += glm::dvec3(env.sampleLevel(dir, lod)) * static_cast<double>(s.weight);
            }
            out.faces[face][0](x, y) = roundToRgb16f(glm::vec3((static_cast<double>(kIblPi) * sum) / count));
        }
    });
    return out;
}

// Prefiltered radiance (Karis 2013 split sum, first factor), docs/algorithms.md §4.3:
//   P(R) = Σ env(L_k, mip_k)·(n·l_k) / Σ (n·l_k)   over the valid GGX samples, N = V = R.
// The sample set (L in the tangent frame, n·l, mip) is built once per level and rotated into the
// texel's frame (up = Z unless |R.z| ≥ 0.999, T = normalize(up × R), B = R × T, as
// importanceSampleGGX). Both sums run in double: every term env·n·l is exact in double, so a
// constant c gives c·Σ(n·l)/Σ(n·l), which rounds back to exactly c (the spec's requirement; in
// float the two 1024-term sums round differently and the ratio can miss c by an ulp).
// Roughness 0 (level 0): every sample is H = N exactly (cosθ = sqrt((1 − ξ)/(1 − ξ)) = 1), so
// L = R, n·l = 1, mip 0, and the 1024 equal terms give exactly env(R) at LOD 0: one lookup.
CubeMap prefilterSpecular(const CubeMap& environment, int size, int levels, int sampleCount) {
    CubeMap out = makeCubeMap(size, levels);
    const SeamlessCube env(environment);
    for (int level = 0; level < levels; ++level) {
        const float roughness = levels > 1 ? static_cast<float>(level) / static_cast<float>(levels - 1) : 0.0f;
        const std::vector<PrefilterSample> samples = prefilterSampleSet(roughness, sampleCount, environment.size);
        const int W = out.levelSize(level);
        forEachFaceRow(W, [&](int face, int y) {
            for (int x = 0; x < W; ++x) {
                const glm::vec3 R = texelDirection(face, x, y, W);
                if (roughness == 0.0f) {
                    out.faces[face][level](x, y) = roundToRgb16f(env.sample(R, 0.0f));
                    continue;
                }
                const glm::vec3 up = std::fabs(R.z) < 0.999f ? glm::vec3(0.0f, 0.0f, 1.0f) : glm::vec3(1.0f, 0.0f, 0.0f);
                const glm::vec3 T = glm::normalize(glm::cross(up, R));
                const glm::vec3 B = glm::cross(R, T);
                glm::dvec3 sum(0.0);
                double totalWeight = 0.0;
                for (const PrefilterSample& s : samples) {
                    const glm::vec3 L = ((T * s.L.x) + (B * s.L.y)) + (R * s.L.z);
                    sum += glm::dvec3(env.sample(L, s.mip)) * static_cast<double>(s.NdotL);
                    totalWeight += static_cast<double>(s.NdotL);
                }
                out.faces[face][level](x, y) = roundToRgb16f(glm::vec3(sum / totalWeight));
            }
        });
    }
    return out;
}

// docs/algorithms.md §4.2: texel (x, y) holds IntegrateBRDF(u = (x + 0.5)/W, v = (y + 0.5)/W), stored
// RG16F. The half vectors depend only on the row's roughness: built once per row, then each
// texel runs exactly integrateBrdf's loop (same bits as integrateBrdf).
raster::Image<Rg32f> buildBrdfLut(int size, int sampleCount) {
    raster::Image<Rg32f> lut(size, size);
    ohref::parallelFor(
        tbb::blocked_range<int>(0, size, 2),
        [&](const tbb::blocked_range<int>& r) {
            for (int y = r.begin(); y != r.end(); ++y) {
                const float roughness = (static_cast<float>(y) + 0.5f) / static_cast<float>(size);
                const std::vector<glm::vec3> H = brdfHalfVectors(roughness, sampleCount);
                for (int x = 0; x < size; ++x) {
                    const float NdotV = (static_cast<float>(x) + 0.5f) / static_cast<float>(size);
                    const glm::vec2 ab = integrateBrdfWith(NdotV, roughness, H);
                    lut(x, y) = {raster::Half::fromFloat(ab.x).toFloat(), raster::Half::fromFloat(ab.y).toFloat()};
                }
            }
        },
        tbb::simple_partitioner());
    return lut;
}

IblMaps buildIbl(const raster::Image<raster::Rgb32f>& source, const IblSizes& sizes) {
    // A non-finite texel becomes what an RGB16F store saturates to (±INF → ±65504, NaN → 0), so
    // that an infinite or NaN environment lights with the largest finite radiance, never NaN.
    raster::Image<raster::Rgb32f> finite;
    const bool allFinite = std::all_of(source.pixels.begin(), source.pixels.end(), [](const raster::Rgb32f& p) {
        return std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b);
    });
    if (!allFinite) {
        finite = source;
        for (raster::Rgb32f& p : finite.pixels)
            for (float* c : {&p.r, &p.g, &p.b}) *c = std::isnan(*c) ? 0.0f : std::clamp(*c, -65504.0f, 65504.0f);
    }
    const raster::Image<raster::Rgb32f>& equirect = allFinite ? source : finite;
    IblMaps maps;
    maps.environment = equirectToCube(equirect, sizes.environment);
    maps.irradiance = convolveIrradiance(maps.environment, sizes.irradiance);
    maps.prefiltered = prefilterSpecular(maps.environment, sizes.prefiltered, sizes.prefilteredLevels, sizes.sampleCount);
    maps.brdfLut = buildBrdfLut(sizes.brdfLut, sizes.sampleCount);
    return maps;
}

// docs/algorithms.md §7.5 bilinear with CLAMP_TO_EDGE: x = u·W − 0.5, i0 = floor(x), α = frac(x).
glm::vec2 sampleBrdfLut(const raster::Image<Rg32f>& lut, float NdotV, float roughness) {
    const int W = lut.width, H = lut.height;
    const float x = (NdotV * static_cast<float>(W)) - 0.5f;
    const float y = (roughness * static_cast<float>(H)) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float a = x - fx, b = y - fy;
    const int i0 = static_cast<int>(fx), j0 = static_cast<int>(fy);
    const int ia = std::clamp(i0, 0, W - 1), ib = std::clamp(i0 + 1, 0, W - 1);
    const int ja = std::clamp(j0, 0, H - 1), jb = std::clamp(j0 + 1, 0, H - 1);
    const glm::vec2 r0 = (toVec2(lut(ia, ja)) * (1.0f - a)) + (toVec2(lut(ib, ja)) * a);
    const glm::vec2 r1 = (toVec2(lut(ia, jb)) * (1.0f - a)) + (toVec2(lut(ib, jb)) * a);
    return (r0 * (1.0f - b)) + (r1 * b);
}

// LearnOpenGL 2.2.1.pbr.fs ambient, docs/algorithms.md §4.5, in the shader's order:
//   F = fresnelSchlickRoughness(NdotV, F0, r), kD = (1 − F)(1 − metallic),
//   diffuse = kD·(irradiance·albedo), specular = prefiltered·(F·A + B).
// The shader multiplies (kD·diffuse + specular) by ao; ohref follows docs/pipeline.md §5.4 instead
// (baked occlusion multiplies diffuse terms only), so the caller applies it to `diffuse`.
AmbientIbl ambientCombine(const AmbientInputs& in) {
    const glm::vec3 F0 = baseReflectivity(in.albedo, in.metallic);
    const glm::vec3 F = fresnelSchlickRoughness(in.NdotV, F0, in.roughness);
    const glm::vec3 kD = (glm::vec3(1.0f) - F) * (1.0f - in.metallic);
    AmbientIbl out;
    out.diffuse = kD * (in.irradiance * in.albedo);
    out.specular = in.prefiltered * ((F * in.brdf.x) + glm::vec3(in.brdf.y));
    return out;
}

AmbientIbl ambientIbl(const IblMaps& maps, glm::vec3 N, glm::vec3 V, glm::vec3 albedo, float metallic,
                      float roughness) {
    const float maxReflectionLod = static_cast<float>(maps.prefiltered.levels - 1);
    AmbientInputs in;
    in.NdotV = std::max(glm::dot(N, V), 0.0f);
    in.albedo = albedo;
    in.metallic = metallic;
    in.roughness = roughness;
    const glm::vec3 R = glm::reflect(-V, N);
    in.irradiance = sampleCube(maps.irradiance, N, 0.0f);
    in.prefiltered = sampleCube(maps.prefiltered, R, roughness * maxReflectionLod);
    in.brdf = sampleBrdfLut(maps.brdfLut, in.NdotV, roughness);
    return ambientCombine(in);
}

}  // namespace ohref::shading
