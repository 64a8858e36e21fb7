// ref/verify/embree/shadow_check.h: an independent oracle for the key light's shadow map (docs/pipeline.md §5.3,
// docs/algorithms.md §6): shadow rays cast with Embree 3 against the frame's triangles.
//
// The check works from the frame's visibility buffer and the frame's own shadow pass
// (FrameBuffers::shadowFit, shadowMap). For every pixel covered by a mesh it reconstructs the visible surface point
// as shading/forward.cpp does (perspective-correct barycentrics of the winning triangle's source,
// raster::sourceBarycentrics, applied to the posed positions and normals; the normal reversed on
// the back face of a doubleSided material) and skips it when N·L <= 0 (the surface faces away from
// the key light: both methods say unlit). Otherwise it compares two answers:
//  - the map's: the 1×1 (hard) term of the shadow map fitted and rendered as docs/pipeline.md §5.3
//    says, from the frame's non-culled meshes, at the job's preset size (2048² at high), with the
//    dynamic bias of §6.1; shadowed when the term is 1;
//  - Embree's: rtcOccluded1 from the point moved kShadowRayOffset × r along the normal (r the
//    fitted sphere's radius, 1.509 on builtin:human: 1e-4·r is 0.15 mm, a tenth of a 2048² texel)
//    towards L = −normalize(key direction), up to the light's eye plane (tfar = the point's depth
//    from the eye, at most 2r), against all triangles with no culling, as the shadow pass draws them.
// A pixel is on a shadow edge when its 3×3 PCF term is strictly between 0 and 1: the difference
// there is what PCF is for. The check passes with agreement >= 99 % away from edges.
// Measured on the default job at 640×360: 99.296 % away from edges (1582 of 224760 pixels), 86.76 %
// at edges (302 pixels); at 1920×1080 99.294 % and 84.57 % (docs/shadows.md). Every disagreement
// away from edges is a ray blocked by an occluder nearer than the bias (bias·2r + the offset):
// the light leak the dynamic bias accepts by design; the map never shadows a point the ray finds free.
// Does not render the frame: the caller passes it (ref/frame/frame.h).
#pragma once

#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "ref/scene/scene.h"
#include "ref/pose/skinning.h"
#include "shading/shadow.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ohref::ref {

inline constexpr double kShadowMinAgreementOffEdge = 0.99;  // agreement away from edges to pass
inline constexpr float kShadowRayOffset = 1e-4f;           // × the fitted radius, along N
inline constexpr std::size_t kShadowMaxReported = 10;


// The shadow pass redone from the frame's pieces, independently of ref/frame/frame.cpp: the fit to
// shadowCasterBounds and the key direction, and the map of every draw of the frame at
// shadowMapSize(job quality). It must equal the frame's own shadow_depth bit for bit (tested).
// When every mesh is culled there is nothing to fit: the map is empty (size 0), and the frame
// has no pixel to look it up.
struct FrameShadow {
    shading::ShadowFit fit;
    shading::ShadowMap map;
};
FrameShadow renderFrameShadow(std::span<const Scene> scenes, const Job& job, const Frame& frame);
FrameShadow renderFrameShadow(const Scene& scene, const Job& job, const Frame& frame);

// One compared pixel where the map's 1×1 term and Embree disagree.
struct ShadowMismatch {
    int x = 0, y = 0;          // pixel, image orientation (row 0 at the top)
    bool mapShadowed = false;  // the 1×1 term says shadowed (so Embree says lit)
    float pcf3x3 = 0.0f;
    float occluderDistance = 0.0f;  // when the ray is blocked: the nearest hit's distance (world units)
};

struct ShadowCheckReport {
    std::uint64_t covered = 0;     // pixels covered by a mesh
    std::uint64_t facingAway = 0;  // of those, N·L <= 0: not compared (both unlit)
    std::uint64_t compared = 0;    // covered − facingAway
    std::uint64_t rayShadowed = 0;  // of the compared, Embree finds an occluder
    std::uint64_t mapShadowed = 0;  // of the compared, the 1×1 term is 1
    std::uint64_t edge = 0;        // of the compared, 0 < 3×3 term < 1
    std::uint64_t agreeOffEdge = 0, agreeAtEdge = 0;
    std::uint64_t mapOnlyOffEdge = 0;  // off edges: the map shadows, the ray is free
    std::uint64_t rayOnlyOffEdge = 0;  // off edges: the ray is blocked, the map says lit
    // Of those, the occluder is nearer than the bias in world units (bias·2r + the ray offset):
    // the light leak ("peter-panning") that the dynamic bias accepts by design (docs/algorithms.md §6.5).
    std::uint64_t rayOnlyWithinBiasOffEdge = 0;
    std::vector<ShadowMismatch> firstOffEdge;  // up to kShadowMaxReported, in row order

    std::uint64_t offEdge() const { return compared - edge; }
    double agreementOffEdge() const { return offEdge() ? static_cast<double>(agreeOffEdge) / static_cast<double>(offEdge()) : 1.0; }
    double agreementAtEdge() const { return edge ? static_cast<double>(agreeAtEdge) / static_cast<double>(edge) : 1.0; }
    bool passes() const { return agreementOffEdge() >= kShadowMinAgreementOffEdge; }
};

// Compares, for every pixel of `frame` (rendered from `scene` by renderFrame), the 1×1 term of
// `map` (fitted by `fit`; normally the frame's own) with an Embree shadow ray, as the header
// says. Runs on the caller's oneTBB arena, parallel over rows; the report does not depend on the
// thread count.
// `scenes`: one per character of the frame's job.
ShadowCheckReport checkShadows(std::span<const Scene> scenes, const Frame& frame, const shading::ShadowFit& fit, const shading::ShadowMap& map);
ShadowCheckReport checkShadows(const Scene& scene, const Frame& frame, const shading::ShadowFit& fit, const shading::ShadowMap& map);

}  // namespace ohref::ref
