#include "ref/verify/embree/visibility_check.h"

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
void pixelRay(const Oracle& o, int x, int y, RTCRay& ray) {
    const double ndcX = 2.0 * (x + 0.5) / o.width - 1.0;
    const double ndcY = 2.0 * (o.height - (y + 0.5)) / o.height - 1.0;
    const glm::dvec4 n = o.invViewProjection * glm::dvec4(ndcX, ndcY, -1.0, 1.0);
    const glm::dvec4 f = o.invViewProjection * glm::dvec4(ndcX, ndcY, 1.0, 1.0);
    const glm::dvec3 nearWorld = glm::dvec3(n) / n.w, farWorld = glm::dvec3(f) / f.w;
    ray.org_x = static_cast<float>(nearWorld.x);
    ray.org_y = static_cast<float>(nearWorld.y);
    ray.org_z = static_cast<float>(nearWorld.z);
    ray.dir_x = static_cast<float>(farWorld.x - nearWorld.x);
    ray.dir_y = static_cast<float>(farWorld.y - nearWorld.y);
    ray.dir_z = static_cast<float>(farWorld.z - nearWorld.z);
    ray.tnear = 0.0f;
    ray.tfar = 1.0f;
    ray.time = 0.0f;
    ray.mask = 0xFFFFFFFFu;
    ray.id = 0;
    ray.flags = 0;
}

std::uint32_t embreeSource(const Oracle& o, int x, int y) {
    RTCRayHit rh;
    pixelRay(o, x, y, rh.ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(o.scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return raster::kNoTriangle;
    return o.assembled->drawBase[rh.hit.geomID] + rh.hit.primID;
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

struct RowResult {
    std::uint64_t coveredEither = 0, agree = 0, disagreeOffEdge = 0;
    std::vector<VisibilityMismatch> firstOffEdge;  // at most kVisibilityMaxReported
    double maxOnEdgeDistancePx = 0.0;
    VisibilityMismatch farthestOnEdge;
};

void compareRow(const Oracle& o, const std::uint32_t* rasterRow, const std::uint32_t* rtRow, int y, RowResult& row) {
    for (int x = 0; x < o.width; ++x) {
        const std::uint32_t rasterSource = rasterRow[x], rtSource = rtRow[x];
        if (rasterSource == raster::kNoTriangle && rtSource == raster::kNoTriangle) continue;
        ++row.coveredEither;
        if (rasterSource == rtSource) {
            ++row.agree;
            continue;
        }
        const double distance = std::min(edgeDistancePx(o, rasterSource, x, y), edgeDistancePx(o, rtSource, x, y));
        if (distance <= kVisibilityEdgeDistancePx) {
            if (distance > row.maxOnEdgeDistancePx) {
                row.maxOnEdgeDistancePx = distance;
                row.farthestOnEdge = {x, y, rasterSource, rtSource};
            }
            continue;
        }
        ++row.disagreeOffEdge;
        if (row.firstOffEdge.size() < kVisibilityMaxReported) row.firstOffEdge.push_back({x, y, rasterSource, rtSource});
    }
}

Oracle makeOracle(RTCScene scene, const std::vector<DrawTriangles>& draws, const Frame& frame) {
    const glm::dmat4 viewProjection(frame.cpu.camera.viewProjection());
    return Oracle{scene, &draws, &frame.buffers.draws, viewProjection, glm::inverse(viewProjection),
                  frame.buffers.visibility.width, frame.buffers.visibility.height};
}

}  // namespace

std::vector<std::uint32_t> traceSources(const Scene& scene, const Frame& frame) {
    OHREF_CHECK(frame.buffers.draws.drawBase.size() == frame.drawSources.size() + 1, "check-visibility: draws and sources differ");
    const EmbreeDevicePtr device = newEmbreeDevice("check-visibility");
    const std::vector<DrawTriangles> draws = frameDrawTriangles(scene, frame);
    const EmbreeScenePtr rtScene = buildEmbreeScene(device.get(), draws, "check-visibility");
    const Oracle oracle = makeOracle(rtScene.get(), draws, frame);

    std::vector<std::uint32_t> sources(static_cast<std::size_t>(oracle.width) * oracle.height);
    forEachCheckRow(oracle.height, [&](int y) {
        std::uint32_t* row = sources.data() + static_cast<std::size_t>(y) * oracle.width;
        for (int x = 0; x < oracle.width; ++x) row[x] = embreeSource(oracle, x, y);
    });
    checkEmbree(device.get(), "check-visibility", "trace");
    return sources;
}

std::vector<std::uint32_t> rasterSources(const Frame& frame) {
    const raster::VisibilityBuffer& vis = frame.buffers.visibility;
    std::vector<std::uint32_t> sources(vis.triangle.size());
    for (std::size_t i = 0; i < sources.size(); ++i)
        sources[i] = vis.triangle[i] == raster::kNoTriangle ? raster::kNoTriangle : frame.buffers.draws.triangles[vis.triangle[i]].source;
    return sources;
}

VisibilityReport checkVisibility(const Scene& scene, const Job& job, const Frame& frame) {
    const raster::VisibilityBuffer& vis = frame.buffers.visibility;
    OHREF_CHECK(vis.width == job.width && vis.height == job.height, "check-visibility: frame size is not the job's");
    const std::vector<std::uint32_t> rt = traceSources(scene, frame);
    const std::vector<std::uint32_t> ras = rasterSources(frame);

    // Compare per row; the rows' results are stored by row and summed in row order.
    const std::vector<DrawTriangles> draws = frameDrawTriangles(scene, frame);
    const Oracle oracle = makeOracle(nullptr, draws, frame);  // edges only: no rays from here on
    std::vector<RowResult> rows(static_cast<std::size_t>(vis.height));
    forEachCheckRow(vis.height, [&](int y) {
        const std::size_t start = static_cast<std::size_t>(y) * vis.width;
        compareRow(oracle, ras.data() + start, rt.data() + start, y, rows[y]);
    });

    VisibilityReport report;
    report.pixels = static_cast<std::uint64_t>(vis.width) * static_cast<std::uint64_t>(vis.height);
    for (const RowResult& row : rows) {
        report.coveredEither += row.coveredEither;
        report.agree += row.agree;
        report.disagreeOffEdge += row.disagreeOffEdge;
        for (const VisibilityMismatch& m : row.firstOffEdge)
            if (report.firstOffEdge.size() < kVisibilityMaxReported) report.firstOffEdge.push_back(m);
        if (row.maxOnEdgeDistancePx > report.maxOnEdgeDistancePx) {  // strictly: the first row wins ties
            report.maxOnEdgeDistancePx = row.maxOnEdgeDistancePx;
            report.farthestOnEdge = row.farthestOnEdge;
        }
    }
    report.disagree = report.coveredEither - report.agree;
    return report;
}

}  // namespace ohref::ref
