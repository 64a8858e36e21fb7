// shading/shadow.h: the key light's shadow map and its PCF lookup (docs/pipeline.md §5.3,
// docs/algorithms.md §6 and §9.3).
//
// Fitting: with c and r the centre and radius of the bounding sphere of a world AABB (the union
// of the non-culled meshes' boxes; the caller forms it), the light eye is c − r·dir looking at c,
// up +Y (+Z when |dir·Y| > 0.99), and the projection is the GL orthographic box
// [−r, r]² × [0, 2r] (glm::lookAt, glm::ortho: right-handed, clip z in [−w, w]).
// Rendering: every draw, back-face culling off, through the camera's rasterizer
// (raster/draw.h, raster/rasterizer.h) into a size × size DEPTH_COMPONENT24 map cleared to 1
// (round to nearest, test LESS, no slope bias).
// Lookup: p = clip.xyz/w·0.5 + 0.5 in float32, currentDepth = p.z; p.z > 1 or p.xy outside [0, 1]
// is lit; bias = max(0.05·(1 − N·L), 0.005); each tap is a NEAREST fetch (texel floor(u·W),
// CLAMP_TO_EDGE, as WebGL2 has no border colour) dequantised to code/(2²⁴ − 1) and compared
// strictly, currentDepth − bias > depth. Kernels: 3×3 (high), 2×2 as four taps at texels
// floor(u·W − 0.5) + {0, 1} per axis (medium, §9.3), 1×1 (low).
//
// Orientation, said once: the map's rows are stored as the rasterizer writes images, row 0 at the
// TOP (GL's highest window y). Texture coordinates are GL's: (u, v) = (0, 0) is the bottom-left
// corner of the render target, so texel (s, t) (t counted from the bottom) is stored in row
// size − 1 − t. ShadowMap::texel() takes GL texel coordinates and does that flip.
//
// Not here: the forward pass's use of the term (key light × (1 − shadow)), the job, culling.
#pragma once

#include "raster/draw.h"
#include "raster/image.h"
#include "raster/rasterizer.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <span>

namespace ohref::shading {

struct ShadowFit {
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    glm::vec3 centre{0.0f};
    float radius = 0.0f;
    glm::vec3 eye{0.0f};   // c − r·dir
    glm::vec3 up{0.0f};    // +Y, or +Z when |dir·Y| > 0.99
    glm::vec3 dir{0.0f};   // normalize(keyDirection): the direction the light travels

    glm::mat4 viewProjection() const { return projection * view; }
};

// docs/pipeline.md §5.3. The sphere is the AABB's circumsphere: c = (min + max)/2,
// r = |max − min|/2, in float. Throws std::invalid_argument when the box is empty or a point
// (r not > 0) or not finite, or when the direction is zero or not finite.
ShadowFit fitShadow(glm::vec3 boundsMin, glm::vec3 boundsMax, glm::vec3 keyDirection);

// A square DEPTH_COMPONENT24 map, codes row by row, row 0 at the top (see the orientation note).
struct ShadowMap {
    int size = 0;
    raster::PixelVector<std::uint32_t> depth;  // size × size codes

    // The code of GL texel (s, t), t counted from the bottom row; no bounds check.
    std::uint32_t texel(int s, int t) const { return depth[static_cast<std::size_t>(size - 1 - t) * size + s]; }
};

// Rasterizes `draws` (their cull modes are ignored: the shadow pass culls nothing) with
// fit.viewProjection() into a size × size map. Deterministic for any thread count, as the
// rasterizer is. Throws std::invalid_argument when size is not positive.
ShadowMap renderShadowMap(std::span<const raster::DrawCall> draws, const ShadowFit& fit, int size);
// The same, rasterized into `scratch` (made size × size or cleared; a caller keeps it across
// frames so that its pages are not new each time), whose depth codes the map takes: the caller
// may give them back to `scratch.depth` once the map is done with.
ShadowMap renderShadowMap(std::span<const raster::DrawCall> draws, const ShadowFit& fit, int size,
                          raster::VisibilityBuffer& scratch);

enum class PcfKernel { Pcf3x3, Pcf2x2, Hard1x1 };

struct ShadowParams {
    PcfKernel kernel = PcfKernel::Pcf3x3;
    glm::mat4 lightViewProjection{1.0f};  // ShadowFit::viewProjection()
};

// docs/algorithms.md §6.1 bias: max(0.05·(1 − N·L), 0.005), N and L unit world vectors.
float shadowBias(float NdotL);

// The shadow fraction in [0, 1] of the key light at posWorld (the light is then scaled by
// 1 − shadow). posWorld goes to clip space as the rasterizer transforms vertices
// (raster::transformToClip). Allocates nothing. The kernel is a template parameter so that a
// caller's loop picks it once; shadowAmount() switches on params.kernel.
template <PcfKernel K>
float pcfShadow(const ShadowMap& map, const glm::mat4& lightViewProjection, glm::vec3 posWorld, float NdotL);

float shadowAmount(const ShadowParams& params, const ShadowMap& map, glm::vec3 posWorld, float NdotL);

// The quality presets of docs/pipeline.md, indexed as ref::Quality is (0 high, 1 medium, 2 low):
// 2048² 3×3, 1024² 2×2, 512² 1×1. Throw std::invalid_argument for any other index.
// The PCF comparison `t > fromDepthCode(code)` in code space, for 24-bit depth codes: the number of
// codes c in [0, 2²⁴ − 1] with raster::fromDepth24(c) < t (0 for a NaN t). As fromDepth24 is
// non-decreasing, `t > fromDepth24(code)` is exactly `code < shadowCodeBound(t)`, which lets a
// vector of taps compare gathered codes without converting each one.
std::uint32_t shadowCodeBound(float t);

int shadowMapSize(int qualityIndex);
PcfKernel pcfKernel(int qualityIndex);

}  // namespace ohref::shading
