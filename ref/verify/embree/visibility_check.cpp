#include "ref/verify/embree/visibility_check.h"

#include "raster/parallel.h"
#include "ref/verify/embree/embree_scene.h"
#include "ref/io/error.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <limits>

namespace ohref::ref {

namespace {

// What one pixel needs besides the Embree scene: the frame's triangles and the camera.
struct Oracle {
    RTCScene scene;
    const std::vector<DrawTriangles>* draws;
    const raster::AssembledDraws* assembled;
    glm::dmat4 viewProjection;     // the rasterizer's float matrix, widened
    glm::dmat4 invViewProjection;  // its inverse, in double
    int width, height;
};

// The camera ray through the centre of pixel (x, y), image orientation: GL window
// (x + 0.5, H − (y + 0.5)) → NDC → world at z_ndc = −1 and +1. Double, so that the ray is as
// exact as the matrices; the segment [0, 1] between the planes is the near/far clipping.
CheckRay pixelRay(const Oracle& o, int x, int y) {
    const double ndcX = 2.0 * (x + 0.5) / o.width - 1.0;
    const double ndcY = 2.0 * (o.height - (y + 0.5)) / o.height - 1.0;
    const glm::dvec4 n = o.invViewProjection * glm::dvec4(ndcX, ndcY, -1.0, 1.0);
    const glm::dvec4 f = o.invViewProjection * glm::dvec4(ndcX, ndcY, 1.0, 1.0);
    const glm::dvec3 nearWorld = glm::dvec3(n) / n.w, farWorld = glm::dvec3(f) / f.w;
    return {glm::vec3(nearWorld), glm::vec3(farWorld - nearWorld), 0.0f, 1.0f};
}

std::uint32_t embreeSource(const Oracle& o, int x, int y) {
    const CheckHit hit = nearestHit(o.scene, pixelRay(o, x, y));
    if (!hit.hit()) return raster::kNoTriangle;
    return o.assembled->drawBase[hit.geomID] + hit.primID;
}

double segmentDistance(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b) {
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

// Distance in pixels from the centre of pixel (x, y) to the nearest edge of source triangle s,
// in window coordinates (image orientation); infinite for no triangle. A triangle with a vertex
// outside the near or far plane (w <= 0 included) is clipped by both methods and its projected
// edges are not the edges it is drawn with (the clip adds one), so every pixel of it counts as
// on an edge (distance 0).
double edgeDistancePx(const Oracle& o, std::uint32_t s, int x, int y) {
    if (s == raster::kNoTriangle) return std::numeric_limits<double>::infinity();
    const std::uint32_t d = o.assembled->drawOf(s);
    const std::uint32_t t = s - o.assembled->drawBase[d];
    glm::dvec2 win[3];
    for (int k = 0; k < 3; ++k) {
        const glm::dvec4 clip = o.viewProjection * glm::dvec4((*o.draws)[d].vertex(t, k), 1.0);
        if (clip.w <= 0.0 || clip.z < -clip.w || clip.z > clip.w) return 0.0;
        win[k] = {(clip.x / clip.w + 1.0) * 0.5 * o.width, o.height - (clip.y / clip.w + 1.0) * 0.5 * o.height};
    }
    const glm::dvec2 p(x + 0.5, y + 0.5);
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) nearest = std::min(nearest, segmentDistance(p, win[k], win[(k + 1) % 3]));
    return nearest;
}

// Counts one row into `row`: a disagreement is on an edge when the pixel centre lies within
// kVisibilityEdgeDistancePx of an edge of either triangle; the farthest such pixel is kept.
void compareRow(const Oracle& o, const std::uint32_t* rasterRow, const std::uint32_t* rtRow, int y, VisibilityReport& row) {
    countIdAgreementRow(rasterRow, rtRow, o.width, y, [&](int x, std::uint32_t rasterSource, std::uint32_t rtSource) {
        const double distance = std::min(edgeDistancePx(o, rasterSource, x, y), edgeDistancePx(o, rtSource, x, y));
        if (!(distance <= kVisibilityEdgeDistancePx)) return false;
        if (distance > row.maxOnEdgeDistancePx) {
            row.maxOnEdgeDistancePx = distance;
            row.farthestOnEdge = {x, y, rasterSource, rtSource};
        }
        return true;
    }, row);
}

Oracle makeOracle(RTCScene scene, const std::vector<DrawTriangles>& draws, const Frame& frame) {
    const glm::dmat4 viewProjection(frame.cpu.camera.viewProjection());
    return Oracle{scene, &draws, &frame.buffers.draws, viewProjection, glm::inverse(viewProjection),
                  frame.buffers.visibility.width, frame.buffers.visibility.height};
}

}  // namespace

std::vector<std::uint32_t> traceSources(const Scene& scene, const Frame& frame) { return traceSources({&scene, 1}, frame); }

VisibilityReport checkVisibility(const Scene& scene, const Job& job, const Frame& frame) {
    return checkVisibility({&scene, 1}, job, frame);
}

std::vector<std::uint32_t> traceSources(std::span<const Scene> scenes, const Frame& frame) {
    OHREF_CHECK(frame.buffers.draws.drawBase.size() == frame.drawSources.size() + 1, "check-visibility: draws and sources differ");
    const EmbreeDevicePtr device = newEmbreeDevice("check-visibility");
    const std::vector<DrawTriangles> draws = frameDrawTriangles(scenes, frame);
    const EmbreeScenePtr rtScene = buildEmbreeScene(device.get(), draws, "check-visibility");
    const Oracle oracle = makeOracle(rtScene.get(), draws, frame);

    std::vector<std::uint32_t> sources(static_cast<std::size_t>(oracle.width) * oracle.height);
    ohref::parallelRows(oracle.height, [&](int y) {
        std::uint32_t* row = sources.data() + static_cast<std::size_t>(y) * oracle.width;
        for (int x = 0; x < oracle.width; ++x) row[x] = embreeSource(oracle, x, y);
    }, kCheckRowGrain);
    checkEmbree(device.get(), "check-visibility", "trace");
    return sources;
}

VisibilityReport checkVisibility(std::span<const Scene> scenes, const Job&, const Frame& frame) {
    const raster::VisibilityBuffer& vis = frame.buffers.visibility;
    // The raster pass ran at the shading size (half the canvas at quality low, K× with supersampling).
    OHREF_CHECK(vis.width == frame.shadingWidth && vis.height == frame.shadingHeight, "check-visibility: the visibility buffer is not the shading size");
    const std::vector<std::uint32_t> rt = traceSources(scenes, frame);
    const std::vector<std::uint32_t> ras = rasterSources(frame);

    // Compare per row; the rows' results are stored by row and summed in row order.
    const std::vector<DrawTriangles> draws = frameDrawTriangles(scenes, frame);
    const Oracle oracle = makeOracle(nullptr, draws, frame);  // edges only: no rays from here on
    std::vector<VisibilityReport> rows(static_cast<std::size_t>(vis.height));
    ohref::parallelRows(vis.height, [&](int y) {
        const std::size_t start = static_cast<std::size_t>(y) * vis.width;
        compareRow(oracle, ras.data() + start, rt.data() + start, y, rows[y]);
    }, kCheckRowGrain);

    VisibilityReport report;
    for (const VisibilityReport& row : rows) {
        report.add(row);
        if (row.maxOnEdgeDistancePx > report.maxOnEdgeDistancePx) {  // strictly: the first row wins ties
            report.maxOnEdgeDistancePx = row.maxOnEdgeDistancePx;
            report.farthestOnEdge = row.farthestOnEdge;
        }
    }
    return report;
}

}  // namespace ohref::ref
