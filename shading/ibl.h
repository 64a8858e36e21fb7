// shading/ibl.h: split-sum image-based lighting — the maps built from an environment and the
// ambient term of the forward pass.
//
// docs/algorithms.md §4 (Karis 2013; LearnOpenGL 2.2.1 brdf.fs, prefilter.fs,
// irradiance_convolution.fs, pbr.fs) with §9.4 (normalised irradiance frame) and §9.8 (sizes):
//   environment  512² RGB16F cube, full box mip chain (shading/cubemap.h, from the equirect);
//   irradiance   32² RGB16F cube, 1 level: the §4.4 Riemann sum, step 0.025, 252 × 63 samples;
//   prefiltered  128² RGB16F cube, 5 levels, level m = roughness m/4: §4.3, 1024 GGX samples,
//                filtered importance sampling against saTexel of the 512² source;
//   brdfLut      512² RG16F: texel (x, y) = IntegrateBRDF((x + 0.5)/512, (y + 0.5)/512), so
//                row 0 is roughness ≈ 0 — GL's v = 0 (the bottom row of the GL texture).
// Every stored value is rounded through fp16 (raster::Half, halfStore()) as the GPU stores it.
// The shaders' π is 3.14159265359.
//
// One departure, documented in docs/ibl.md: the irradiance shader's texture() picks its level
// from implicit derivatives; the reference samples the environment at the fixed LOD
// log2(512/32) = 4, the level at which one irradiance texel step moves the sample by about one
// environment texel (the derivative estimate at a face centre).
//
// Not here: caching (ref/frame/ibl_cache.h), the direct lights, occlusion and SSS (the forward pass;
// docs/pipeline.md §5.4: baked occlusion multiplies the diffuse IBL term only).
#pragma once

#include "shading/cubemap.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace ohref::shading {

// π as the IBL shaders write it.
inline constexpr float kIblPi = 3.14159265359f;

// A two-channel float texel (the LUT's R = scale A, G = bias B); trivial as raster's pixels.
struct Rg32f {
    float r, g;
    friend bool operator==(const Rg32f&, const Rg32f&) = default;
};

// Sizes of the generated maps; the defaults are docs/algorithms.md §9.8's (smaller ones are for tests).
struct IblSizes {
    int environment = 512;
    int irradiance = 32;
    int prefiltered = 128;
    int prefilteredLevels = 5;
    int brdfLut = 512;
    int sampleCount = 1024;  // GGX samples of the prefilter and the LUT
};

struct IblMaps {
    CubeMap environment;
    CubeMap irradiance;
    CubeMap prefiltered;
    raster::Image<Rg32f> brdfLut;  // row 0 = roughness 0 (GL v = 0), column 0 = NdotV 0
};

// docs/algorithms.md §4.1: Xi_i = (i/N, VdC(i)), VdC = 32-bit bit reversal × 2^−32.
glm::vec2 hammersley(std::uint32_t i, std::uint32_t N);

// docs/algorithms.md §4.1: GGX half vector around N in world space (α = roughness²), as the shader.
glm::vec3 importanceSampleGGX(glm::vec2 Xi, glm::vec3 N, float roughness);

// docs/algorithms.md §4.2 IntegrateBRDF with `sampleCount` samples: (A, B), in float as the shader.
glm::vec2 integrateBrdf(float NdotV, float roughness, int sampleCount = 1024);

// One prefilter sample in the tangent frame of N = V = R: L (unit), NdotL > 0 and the source mip.
struct PrefilterSample {
    glm::vec3 L;
    float NdotL;
    float mip;
};

// docs/algorithms.md §4.3: the valid samples (NdotL > 0) of one roughness, in sample order. They do
// not depend on the texel except through the frame rotation, so they are built once per level.
std::vector<PrefilterSample> prefilterSampleSet(float roughness, int sampleCount, int environmentSize);

// One irradiance sample: direction in the (right, up, N) frame and weight cosθ·sinθ.
struct IrradianceSample {
    glm::vec3 dir;
    float weight;
};

// docs/algorithms.md §4.4: the 252 × 63 samples of the Riemann sum (loop variables in float).
std::vector<IrradianceSample> irradianceSampleSet();

// The maps of one equirect (row 0 = top, docs/algorithms.md §9.8). Deterministic for any thread count.
// Non-finite texels are read as an RGB16F store saturates them: ±INF as ±65504, NaN as 0.
IblMaps buildIbl(const raster::Image<raster::Rgb32f>& equirect, const IblSizes& sizes = {});

// The bytes of the maps buildIbl(…, sizes) returns: the environment cube with its full chain, the
// irradiance cube's one level (convolveIrradiance), the prefiltered cube's levels, the BRDF LUT.
inline std::uint64_t iblMapsBytes(const IblSizes& sizes = {}) {
    return cubeMapBytes(sizes.environment, fullMipLevels(sizes.environment)) + cubeMapBytes(sizes.irradiance, 1) +
           cubeMapBytes(sizes.prefiltered, sizes.prefilteredLevels) +
           static_cast<std::uint64_t>(sizes.brdfLut) * static_cast<std::uint64_t>(sizes.brdfLut) * sizeof(Rg32f);
}

// The parts, for tests and for ref/ibl_cache's LUT reuse.
CubeMap convolveIrradiance(const CubeMap& environment, int size);
CubeMap prefilterSpecular(const CubeMap& environment, int size, int levels, int sampleCount);
raster::Image<Rg32f> buildBrdfLut(int size, int sampleCount);

// texture(brdfLUT, vec2(NdotV, roughness)).rg: bilinear, CLAMP_TO_EDGE (docs/algorithms.md §7.5).
glm::vec2 sampleBrdfLut(const raster::Image<Rg32f>& lut, float NdotV, float roughness);

// The ambient term split as the forward pass needs it (SSS_ACCUM takes the diffuse part, and
// occlusion multiplies only it): ambient = diffuse + specular, no ao applied.
struct AmbientIbl {
    glm::vec3 diffuse{0.0f};   // kD·(irradiance·albedo), kD = (1 − F)(1 − metallic)
    glm::vec3 specular{0.0f};  // prefiltered·(F·A + B)
};

struct AmbientInputs {
    float NdotV = 1.0f;  // max(N·V, 0)
    glm::vec3 albedo{1.0f};
    float metallic = 0.0f;
    float roughness = 1.0f;
    glm::vec3 irradiance{0.0f};   // irradiance cube at N
    glm::vec3 prefiltered{0.0f};  // prefiltered cube at R, LOD roughness·4
    glm::vec2 brdf{0.0f};         // LUT at (NdotV, roughness)
};

// docs/algorithms.md §4.5 (LearnOpenGL 2.2.1.pbr.fs) from looked-up values.
AmbientIbl ambientCombine(const AmbientInputs& in);

// docs/algorithms.md §4.5 with the lookups: irradiance at N, prefiltered at R = reflect(−V, N) with
// LOD roughness·MAX_REFLECTION_LOD (4), LUT at (max(N·V, 0), roughness). N, V unit.
AmbientIbl ambientIbl(const IblMaps& maps, glm::vec3 N, glm::vec3 V, glm::vec3 albedo, float metallic,
                      float roughness);

}  // namespace ohref::shading
