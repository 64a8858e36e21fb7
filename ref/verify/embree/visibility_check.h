// ref/verify/embree/visibility_check.h: an independent oracle for the rasterizer's triangle-ID buffer.
//
// For every pixel centre of a rendered frame, the camera ray is cast with Embree 3 against the
// same skinned, morphed world-space triangles the frame drew (one Embree geometry per draw call,
// geomID = draw index, so a hit (geomID, primID) is source triangle drawBase[geomID] + primID),
// with the same culling: a draw whose cull mode is Back rejects hits on back faces in an
// intersection filter. The ray is the segment between the near and far planes through the pixel
// centre, i.e. the same near/far clipping the rasterizer does. Its nearest hit is compared with
// the source triangle of the rasterizer's winner (docs/raster.md).
//
// The two methods differ by construction only where a pixel centre lies on or very near an
// edge (the rasterizer snaps vertices to 1/256 pixel and applies the top-left rule; Embree
// intersects float triangles) and where two surfaces share a DEPTH_COMPONENT24 code (the first
// submitted wins in the rasterizer, the nearest float t in Embree), which also happens along the
// curve where two surfaces interpenetrate (builtin:human's eyeballs and eyelids): a visibility
// boundary that is no triangle's edge. A disagreement is "on an edge" when the pixel centre lies
// within one pixel (screen space) of an edge of either triangle. At 1920×1080 the default frame
// has one of the second kind, 0.64 px from an edge (eyeball vs eyelid, ~3 depth codes apart);
// every other disagreement there and at 640×360 is within 0.005 px of an edge.
// The check passes with agreement >= 99.9 % of the pixels either method covers and no
// disagreement off an edge; the counting and the thresholds are ref/verify/id_agreement.h's.
// Does not render: the caller passes the frame (ref/frame/frame.h).
#pragma once

#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "ref/scene/scene.h"
#include "ref/verify/id_agreement.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ohref::ref {

inline constexpr double kVisibilityEdgeDistancePx = 1.0;  // "within one pixel of an edge"

// One pixel where the rasterizer and Embree see different source triangles.
struct VisibilityMismatch {
    int x = 0, y = 0;              // pixel, image orientation (row 0 at the top)
    std::uint32_t rasterSource = 0;  // source triangle, or raster::kNoTriangle when none
    std::uint32_t embreeSource = 0;  // likewise
};

// The agreement counts (first: the rasterizer, second: Embree), and how close to the edge
// tolerance the disagreements on an edge come.
struct VisibilityReport : IdAgreement<VisibilityMismatch> {
    // Of the disagreements on an edge, the largest distance from the pixel centre to the nearest
    // edge of the two triangles (0 when none), and where.
    double maxOnEdgeDistancePx = 0.0;
    VisibilityMismatch farthestOnEdge;
};

// Embree's answer alone: for each pixel centre of `frame` (row-major, row 0 at the top), the
// source triangle its camera ray hits first, or raster::kNoTriangle. Runs on the caller's
// oneTBB arena, parallel over rows.
std::vector<std::uint32_t> traceSources(std::span<const Scene> scenes, const Frame& frame);
std::vector<std::uint32_t> traceSources(const Scene& scene, const Frame& frame);

// The rasterizer's answer in the same terms is rasterSources (ref/verify/id_agreement.h).

// Casts one ray per pixel centre of `frame` (rendered from `scenes`, one per character, and `job` by renderFrame)
// and compares. Runs on the caller's oneTBB arena, parallel over rows; the counts and the list of
// first offenders do not depend on the thread count.
VisibilityReport checkVisibility(std::span<const Scene> scenes, const Job& job, const Frame& frame);
VisibilityReport checkVisibility(const Scene& scene, const Job& job, const Frame& frame);

}  // namespace ohref::ref
