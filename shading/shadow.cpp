#include "shading/shadow.h"

#include "raster/formats.h"
#include "raster/rasterizer.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ohref::shading {

namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string describe(glm::vec3 v) {
    return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
}

// docs/algorithms.md §6.1, as the tutorial's fragment shader writes it:
//   projCoords = fragPosLightSpace.xyz / fragPosLightSpace.w; projCoords = projCoords * 0.5 + 0.5;
// in float32, each operation rounded (no FMA). The position goes to clip space exactly as the
// rasterizer transforms the map's vertices, so a point on an occluder meets its own depth.
glm::vec3 lightTexCoords(const glm::mat4& lightViewProjection, glm::vec3 posWorld) {
    const glm::vec4 clip = raster::transformToClip(lightViewProjection, posWorld);
    const glm::vec3 ndc(clip.x / clip.w, clip.y / clip.w, clip.z / clip.w);
    return ndc * 0.5f + 0.5f;
}

// NEAREST with CLAMP_TO_EDGE (docs/algorithms.md §7.5): texel floor(u·W), then clamp(i, 0, W − 1).
int nearestTexel(float u, int size) {
    const int i = static_cast<int>(std::floor(u * static_cast<float>(size)));
    return std::clamp(i, 0, size - 1);
}

// The N texels a kernel reads along one axis, in GL texel coordinates (clamped to the edge).
template <PcfKernel K>
struct Taps;

// 3×3 (§6.1): fetches at u + k·texelSize, k = −1, 0, 1, texelSize = 1/W in float as
// `1.0 / textureSize(shadowMap, 0)` gives it.
template <>
struct Taps<PcfKernel::Pcf3x3> {
    static constexpr int kCount = 3;
    static void along(float u, int size, int (&out)[kCount]) {
        const float texelSize = 1.0f / static_cast<float>(size);
        for (int k = -1; k <= 1; ++k) out[k + 1] = nearestTexel(u + static_cast<float>(k) * texelSize, size);
    }
};

// 2×2 (§9.3): texels floor(u·W − 0.5) and +1, clamped to the edge.
template <>
struct Taps<PcfKernel::Pcf2x2> {
    static constexpr int kCount = 2;
    static void along(float u, int size, int (&out)[kCount]) {
        const int i0 = static_cast<int>(std::floor(u * static_cast<float>(size) - 0.5f));
        out[0] = std::clamp(i0, 0, size - 1);
        out[1] = std::clamp(i0 + 1, 0, size - 1);
    }
};

// 1×1 (§6.1 with one tap): texel floor(u·W).
template <>
struct Taps<PcfKernel::Hard1x1> {
    static constexpr int kCount = 1;
    static void along(float u, int size, int (&out)[kCount]) { out[0] = nearestTexel(u, size); }
};

}  // namespace

ShadowFit fitShadow(glm::vec3 boundsMin, glm::vec3 boundsMax, glm::vec3 keyDirection) {
    if (!finite(boundsMin) || !finite(boundsMax) || boundsMin.x > boundsMax.x || boundsMin.y > boundsMax.y ||
        boundsMin.z > boundsMax.z)
        throw std::invalid_argument("shadow fit: bounds " + describe(boundsMin) + " .. " + describe(boundsMax) +
                                    ": expected a finite, non-empty box");
    const float dirLength2 = glm::dot(keyDirection, keyDirection);
    if (!finite(keyDirection) || !(dirLength2 > 0.0f) || !std::isfinite(dirLength2))
        throw std::invalid_argument("shadow fit: key direction " + describe(keyDirection) + ": expected a finite, non-zero vector");

    // docs/pipeline.md §5.3: the AABB's bounding sphere, the eye on it against the light.
    ShadowFit fit;
    fit.centre = (boundsMin + boundsMax) * 0.5f;
    fit.radius = glm::length(boundsMax - boundsMin) * 0.5f;
    if (!(fit.radius > 0.0f) || !std::isfinite(fit.radius))
        throw std::invalid_argument("shadow fit: bounds " + describe(boundsMin) + " .. " + describe(boundsMax) +
                                    ": expected a box of positive size");
    fit.dir = glm::normalize(keyDirection);
    fit.up = std::abs(fit.dir.y) > 0.99f ? glm::vec3(0.0f, 0.0f, 1.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    fit.eye = fit.centre - fit.radius * fit.dir;
    fit.view = glm::lookAt(fit.eye, fit.centre, fit.up);
    fit.projection = glm::ortho(-fit.radius, fit.radius, -fit.radius, fit.radius, 0.0f, 2.0f * fit.radius);
    return fit;
}

ShadowMap renderShadowMap(std::span<const raster::DrawCall> draws, const ShadowFit& fit, int size) {
    raster::VisibilityBuffer vis;
    return renderShadowMap(draws, fit, size, vis);
}

ShadowMap renderShadowMap(std::span<const raster::DrawCall> draws, const ShadowFit& fit, int size,
                          raster::VisibilityBuffer& scratch) {
    if (size <= 0) throw std::invalid_argument("shadow map: size " + std::to_string(size) + ": expected a positive size");
    // docs/pipeline.md §5.3: no back-face culling in the shadow pass, whatever the material says.
    std::vector<raster::DrawCall> unculled(draws.begin(), draws.end());
    for (raster::DrawCall& d : unculled) d.cull = raster::CullMode::None;
    const raster::AssembledDraws assembled = raster::assembleDraws(unculled, fit.viewProjection(), size, size);
    const std::size_t texels = static_cast<std::size_t>(size) * size;
    if (scratch.width == size && scratch.height == size && scratch.depth.size() == texels && scratch.triangle.size() == texels)
        scratch.clear();  // depth 1
    else
        scratch = raster::VisibilityBuffer(size, size);
    raster::rasterizeVisibility(assembled.triangles, scratch);
    return ShadowMap{size, std::move(scratch.depth)};  // the triangle IDs are not needed
}

float shadowBias(float NdotL) {
    // docs/algorithms.md §6.1: dynamic bias from N·L, no slope bias at render time.
    return std::max(0.05f * (1.0f - NdotL), 0.005f);
}

// docs/algorithms.md §6.1 and §9.3: shadow = (1/n)·Σ [currentDepth − bias > depthFetch], n taps.
template <PcfKernel K>
float pcfShadow(const ShadowMap& map, const glm::mat4& lightViewProjection, glm::vec3 posWorld, float NdotL) {
    const glm::vec3 p = lightTexCoords(lightViewProjection, posWorld);
    // Beyond the far plane, or outside the map in u or v (WebGL2 has no border colour): lit.
    // Written as !(inside) so that a NaN coordinate is lit rather than an out-of-range fetch.
    if (!(p.z <= 1.0f)) return 0.0f;
    if (!(p.x >= 0.0f && p.x <= 1.0f && p.y >= 0.0f && p.y <= 1.0f)) return 0.0f;
    const float currentDepth = p.z;
    const float bias = shadowBias(NdotL);

    constexpr int kN = Taps<K>::kCount;
    int s[kN], t[kN];
    Taps<K>::along(p.x, map.size, s);
    Taps<K>::along(p.y, map.size, t);  // t counted from the bottom row: GL texture coordinates
    int shadowed = 0;
    for (int i = 0; i < kN; ++i)
        for (int j = 0; j < kN; ++j) shadowed += currentDepth - bias > raster::fromDepthCode(map.texel(s[i], t[j])) ? 1 : 0;
    // The tutorial sums 0.0/1.0 in float and divides by 9.0: the same float as count/n.
    return static_cast<float>(shadowed) / static_cast<float>(kN * kN);
}

template float pcfShadow<PcfKernel::Pcf3x3>(const ShadowMap&, const glm::mat4&, glm::vec3, float);
template float pcfShadow<PcfKernel::Pcf2x2>(const ShadowMap&, const glm::mat4&, glm::vec3, float);
template float pcfShadow<PcfKernel::Hard1x1>(const ShadowMap&, const glm::mat4&, glm::vec3, float);

float shadowAmount(const ShadowParams& params, const ShadowMap& map, glm::vec3 posWorld, float NdotL) {
    switch (params.kernel) {
        case PcfKernel::Pcf3x3: return pcfShadow<PcfKernel::Pcf3x3>(map, params.lightViewProjection, posWorld, NdotL);
        case PcfKernel::Pcf2x2: return pcfShadow<PcfKernel::Pcf2x2>(map, params.lightViewProjection, posWorld, NdotL);
        case PcfKernel::Hard1x1: return pcfShadow<PcfKernel::Hard1x1>(map, params.lightViewProjection, posWorld, NdotL);
    }
    throw std::invalid_argument("shadowAmount: unknown PCF kernel");
}

std::uint32_t shadowCodeBound(float t) {
    constexpr std::uint32_t kCodes = raster::kDepth24Max + 1;
    if (!(t > 0.0f)) return 0;  // fromDepth24(0) = 0; NaN compares false
    if (t > 1.0f) return kCodes;
    // An estimate within a code or two of the bound, then the exact edge: bound − 1 is below t,
    // bound is not.
    std::uint32_t c = static_cast<std::uint32_t>(static_cast<double>(t) * raster::kDepth24Max);
    if (c > raster::kDepth24Max) c = raster::kDepth24Max;
    while (c > 0 && !(raster::fromDepth24(c - 1) < t)) --c;
    while (c < kCodes && raster::fromDepth24(c) < t) ++c;
    return c;
}

int shadowMapSize(int qualityIndex) {
    // docs/pipeline.md §4: shadow map 2048² / 1024² / 512².
    switch (qualityIndex) {
        case 0: return 2048;
        case 1: return 1024;
        case 2: return 512;
    }
    throw std::invalid_argument("shadow map size: quality index " + std::to_string(qualityIndex) + ": expected 0, 1 or 2");
}

PcfKernel pcfKernel(int qualityIndex) {
    // docs/pipeline.md §4: PCF 3×3 / 2×2 / 1×1.
    switch (qualityIndex) {
        case 0: return PcfKernel::Pcf3x3;
        case 1: return PcfKernel::Pcf2x2;
        case 2: return PcfKernel::Hard1x1;
    }
    throw std::invalid_argument("PCF kernel: quality index " + std::to_string(qualityIndex) + ": expected 0, 1 or 2");
}

}  // namespace ohref::shading
