// shading/forward_chunk.h: the forward pass's batch of pixels (shading/forward.h), structure of
// arrays, and the two vector stages that shade it (shading/forward_simd.cpp).
//
// forwardPass walks a row and gathers up to kForwardChunk covered pixels: their interpolated
// attributes and material texture fetches are scalar, per pixel, with the reference's functions;
// everything after (the shadow taps, the IBL cube and LUT fetches as gathers, the lighting) runs a
// vector of pixels at a time. Every lane does the scalar pixel's float32
// operations in its order (forwardPassReference): no FMA, no approximate reciprocal or square
// root, glm's min/max/clamp as selects, a skipped light kept out of the sum by a select, and the
// fp16 stores of raster::Half::fromFloat (raster/half_simd-inl.h). So the vector form gives the
// reference's bits on every Highway target (raster/simd_targets.h).
#pragma once

#include "shading/cubemap.h"
#include "shading/forward.h"

#include <vector>

#include <cstdint>

namespace ohref::shading::detail {

// Pixels per batch, and the lanes past the last pixel that the widest vector may read (kept
// finite: they hold copies of pixel 0 and are never stored).
inline constexpr int kForwardChunk = 64;
inline constexpr int kForwardChunkLanes = kForwardChunk + 16;

struct alignas(64) ForwardChunk {
    using Plane = float[kForwardChunkLanes];
    int count = 0;
    int x[kForwardChunk];
    bool skin[kForwardChunk];

    // Inputs: the scalar gather (pixelInputs), world space.
    alignas(64) Plane pos[3];
    alignas(64) Plane vertexNormal[3];  // interpolated; normalised (and reversed) by stage 1
    alignas(64) Plane tangent[4];
    alignas(64) Plane normalTexel[2];
    alignas(64) Plane normalScale;
    alignas(64) Plane flip, normalMapped;  // 1 or 0
    alignas(64) Plane albedo[3];
    alignas(64) Plane emissive[3];
    alignas(64) Plane metallic, roughness, ao;

    // forwardViewVectors: the shading normal (normal-mapped), V, NdotV = max(N·V, 0), with an IBL
    // its fetches, and with a shadow map the key light's shadow fraction (shading/shadow.cpp
    // pcfShadow, the taps gathered).
    alignas(64) Plane normal[3];
    alignas(64) Plane view[3];
    alignas(64) Plane NdotV;
    alignas(64) Plane keyShadow;

    alignas(64) Plane irradiance[3];
    alignas(64) Plane prefiltered[3];
    alignas(64) Plane brdfA, brdfB;

    // forwardShadeChunk: the fp16 bits of HDR_COLOR's rgb and SSS_ACCUM, and the linear view depth.
    alignas(64) std::uint16_t color[3][kForwardChunkLanes];
    alignas(64) std::uint16_t diffuse[3][kForwardChunkLanes];
    alignas(64) Plane viewDepth;
};

// The attributes and material inputs of one pixel of one triangle: interpolation and the texture
// fetches (forward.h's per-pixel order, up to the normal's normalisation and normal mapping).
struct PixelInputs {
    glm::vec3 posWorld;
    glm::vec3 rawNormal;     // the interpolated vertex normal, not yet normalised
    bool flip;               // a double-sided material's back face: the normal reversed
    glm::vec4 tangent;       // interpolated xyz, w the handedness
    bool normalMapped;       // a normal texture and a tangent with w ≠ 0
    glm::vec2 normalTexel;   // its R and G
    float normalScale;
    glm::vec3 albedo;
    glm::vec3 emissive;
    float metallic, roughness, ao;
};

// A cube as the vector stage reads it: SeamlessCube's padded texels and per-level tables.
struct CubeLanes {
    const float* texels = nullptr;
    std::vector<std::int32_t> offsets;  // level·6 + face
    std::vector<std::int32_t> sizes;    // W of each level
    int levels = 0;
    explicit CubeLanes(const SeamlessCube& cube);
};

// The IBL maps for the vector stage (built once per pass): the irradiance and prefiltered cubes
// with their seamless borders (the bits of sampleCube, shading/cubemap.h) and the BRDF LUT.
struct IblLanes {
    SeamlessCube irradianceCube, prefilteredCube;
    CubeLanes irradiance, prefiltered;
    const float* lut;  // RG floats, row-major
    int lutWidth, lutHeight;
    explicit IblLanes(const IblMaps& maps);
};

// Copies pixel 0's inputs into lanes count … kForwardChunkLanes − 1.
void padChunk(ForwardChunk& c);

// Vector stage 1: the vertex normal normalised (reversed on a double-sided back face) and the
// shading normal mapped from it, V = normalizeOrZero(camera − pos), NdotV, the key light's PCF shadow fraction
// when params.shadowMap, and with an IBL (`ibl`, built from params.ibl) R and ambientIbl's three
// fetches: irradiance(N), prefiltered(R, roughness·(levels − 1)), the LUT at (NdotV, roughness).
void forwardViewVectors(const ForwardParams& params, const IblLanes* ibl, ForwardChunk& c);

// Vector stage 2: the three lights (the key one scaled by 1 − keyShadow), the IBL's combine when
// params.ibl (irradiance, prefiltered, brdfA/B filled), the sums in shade()'s order, and the outputs.
void forwardShadeChunk(const ForwardParams& params, ForwardChunk& c);

}  // namespace ohref::shading::detail
