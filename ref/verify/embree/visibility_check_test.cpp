// ref/verify/embree/visibility_check_test.cpp: the Embree oracle against the rasterizer's triangle-ID buffer.
#include "ref/verify/embree/visibility_check.h"

#include "raster/rasterizer.h"
#include "ref/scene/builtin/builtin_human.h"
#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "tests/support/test_scene_util.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <sstream>
#include <string>

namespace ohref::ref {
namespace {

constexpr std::uint32_t kNone = raster::kNoTriangle;

std::string describe(const VisibilityReport& r) {
    std::ostringstream s;
    s << r.pixels << " pixels, " << r.coveredEither << " covered, " << r.agree << " agree, " << r.disagree
      << " disagree, " << r.disagreeOffEdge << " off an edge, farthest on an edge " << r.maxOnEdgeDistancePx << " px at ("
      << r.farthestOnEdge.x << ", " << r.farthestOnEdge.y << ")";
    for (const VisibilityMismatch& m : r.firstOffEdge)
        s << "\n  pixel (" << m.x << ", " << m.y << "): raster " << static_cast<std::int64_t>(m.rasterSource == kNone ? -1 : m.rasterSource)
          << ", embree " << static_cast<std::int64_t>(m.embreeSource == kNone ? -1 : m.embreeSource);
    return s.str();
}

// A 64×64 job looking down −Z at the origin from z = 1.
Job synthJob() {
    Job job = defaultJob();
    job.width = 64;
    job.height = 64;
    job.camera.position = {0.0f, 0.0f, 1.0f};
    job.camera.target = {0.0f, 0.0f, 0.0f};
    job.camera.fovYDegrees = 60.0f;
    return job;
}

// testing::triangle, counter-clockwise seen from +Z; `flip` reverses its winding.
Primitive facingTriangle(float z, float size, bool flip, int material) {
    Primitive p = testing::triangle({0.0f, 0.0f, z}, size);
    if (flip) p.indices = {0, 2, 1};
    p.material = material;
    return p;
}

Scene sceneWithMaterials() {
    Scene scene;
    Material single, both;
    single.name = "single";
    both.name = "double";
    both.doubleSided = true;
    scene.materials = {single, both};
    return scene;
}

struct Answers {
    std::vector<std::uint32_t> raster, embree;
    std::uint32_t rasterAt(int x, int y) const { return raster[static_cast<std::size_t>(y) * 64 + x]; }
    std::uint32_t embreeAt(int x, int y) const { return embree[static_cast<std::size_t>(y) * 64 + x]; }
};

Answers answers(const Scene& scene, const Frame& frame) { return {rasterSources(frame), traceSources(scene, frame)}; }

// Facing (GL: counter-clockwise in window coordinates is front, glFrontFace(GL_CCW)): a
// single-sided triangle is seen from its front by both methods and by neither from its back; a
// doubleSided one is seen both ways by both.
TEST(VisibilityCheck, FacingMatchesTheRasterizerBothWays) {
    struct Case {
        bool flip;
        int material;
        bool seen;
    };
    for (const Case c : {Case{false, 0, true}, Case{true, 0, false}, Case{false, 1, true}, Case{true, 1, true}}) {
        Scene scene = sceneWithMaterials();
        testing::addMeshNode(scene, "tri", facingTriangle(0.0f, 0.3f, c.flip, c.material));
        const Job job = synthJob();
        const Frame frame = renderFrame(scene, job);
        const Answers a = answers(scene, frame);
        const std::uint32_t expected = c.seen ? 0u : kNone;
        SCOPED_TRACE(std::string(c.flip ? "clockwise" : "counter-clockwise") + (c.material ? ", doubleSided" : ", single-sided"));
        EXPECT_EQ(a.rasterAt(32, 32), expected);
        EXPECT_EQ(a.embreeAt(32, 32), expected);
        const VisibilityReport r = checkVisibility(scene, job, frame);
        EXPECT_EQ(r.coveredEither > 0, c.seen) << describe(r);
        EXPECT_EQ(r.disagreeOffEdge, 0u) << describe(r);
    }
}

// Depth: of two overlapping front faces the nearer wins in both, and a nearer back-facing
// single-sided triangle hides nothing (neither method sees it). Sources are draw order.
TEST(VisibilityCheck, NearerTriangleWinsAndBackFaceIsInvisible) {
    Scene scene = sceneWithMaterials();
    testing::addMeshNode(scene, "far", facingTriangle(-0.2f, 0.4f, false, 0));   // source 0
    testing::addMeshNode(scene, "near", facingTriangle(0.0f, 0.2f, false, 0));   // source 1
    testing::addMeshNode(scene, "back", facingTriangle(0.2f, 0.3f, true, 0));    // source 2
    const Job job = synthJob();
    const Frame frame = renderFrame(scene, job);
    const Answers a = answers(scene, frame);
    EXPECT_EQ(a.rasterAt(32, 32), 1u);
    EXPECT_EQ(a.embreeAt(32, 32), 1u);
    // Near the far triangle's bottom corners, outside the near one: the far one.
    EXPECT_EQ(a.rasterAt(18, 48), 0u);
    EXPECT_EQ(a.embreeAt(18, 48), 0u);
    EXPECT_EQ(a.rasterAt(0, 0), kNone);
    EXPECT_EQ(a.embreeAt(0, 0), kNone);
    const VisibilityReport r = checkVisibility(scene, job, frame);
    EXPECT_GE(r.agreement(), 0.99) << describe(r);
    EXPECT_EQ(r.disagreeOffEdge, 0u) << describe(r);
    for (const std::uint32_t s : a.embree) EXPECT_NE(s, 2u);
    for (const std::uint32_t s : a.raster) EXPECT_NE(s, 2u);
}

// The check catches a wrong winner: one interior pixel of the near triangle handed to the far
// one in the triangle-ID buffer is a disagreement off every edge, reported with its sources.
TEST(VisibilityCheck, WrongWinnerInsideATriangleIsReported) {
    Scene scene = sceneWithMaterials();
    testing::addMeshNode(scene, "far", facingTriangle(-0.2f, 0.4f, false, 0));   // source 0
    testing::addMeshNode(scene, "near", facingTriangle(0.0f, 0.2f, false, 0));   // source 1
    const Job job = synthJob();
    Frame frame = renderFrame(scene, job);
    raster::VisibilityBuffer& vis = frame.buffers.visibility;
    const std::uint32_t farSetup = vis.triangleAt(18, 48);
    ASSERT_NE(farSetup, kNone);
    ASSERT_EQ(frame.buffers.draws.triangles[farSetup].source, 0u);
    vis.triangle[32 * 64 + 32] = farSetup;
    const VisibilityReport r = checkVisibility(scene, job, frame);
    EXPECT_EQ(r.disagreeOffEdge, 1u) << describe(r);
    ASSERT_EQ(r.firstOffEdge.size(), 1u) << describe(r);
    EXPECT_EQ(r.firstOffEdge[0].x, 32);
    EXPECT_EQ(r.firstOffEdge[0].y, 32);
    EXPECT_EQ(r.firstOffEdge[0].rasterSource, 0u);
    EXPECT_EQ(r.firstOffEdge[0].embreeSource, 1u);
    EXPECT_FALSE(r.passes());
}

// The check passes on the built-in frame: >= 99.9 % of covered pixels agree and every
// disagreement lies within one pixel of an edge.
void expectFrameAgrees(const Job& job) {
    const Scene scene = builtinHuman();
    const Frame frame = renderFrame(scene, job);
    const VisibilityReport r = checkVisibility(scene, job, frame);
    EXPECT_EQ(r.pixels, static_cast<std::uint64_t>(job.width) * job.height);
    EXPECT_GT(r.coveredEither, r.pixels / 2) << describe(r);
    EXPECT_GE(r.agreement(), kVisibilityMinAgreement) << describe(r);
    EXPECT_EQ(r.disagreeOffEdge, 0u) << describe(r);
    EXPECT_TRUE(r.passes()) << describe(r);
    std::printf("[ info     ] %dx%d: %s, agreement %.4f %%\n", job.width, job.height, describe(r).c_str(), 100.0 * r.agreement());
}

TEST(VisibilityCheck, DefaultFrameAt640x360) {
    Job job = defaultJob();
    job.width = 640;
    job.height = 360;
    expectFrameAgrees(job);
}

TEST(VisibilityCheck, DefaultFrameAt1920x1080) { expectFrameAgrees(defaultJob()); }

// Quality low rasterizes at half the canvas: the check traces the frame at that size.
TEST(VisibilityCheck, LowQualityTracesTheHalfSizeFrame) {
    Job job = defaultJob();
    job.width = 640;
    job.height = 360;
    job.quality = Quality::Low;
    const Scene scene = builtinHuman();
    const Frame frame = renderFrame(scene, job);
    ASSERT_EQ(frame.shadingWidth, 320);
    const VisibilityReport r = checkVisibility(scene, job, frame);
    EXPECT_EQ(r.pixels, 320u * 180u);
    EXPECT_GT(r.coveredEither, r.pixels / 2) << describe(r);
    EXPECT_TRUE(r.passes()) << describe(r);
}

// The idle clip at t = 1.5 s: head turn, jaw and morph weights active, so the triangles are
// the skinned, morphed ones, not the bind pose.
TEST(VisibilityCheck, IdleClipAtOneAndAHalfSeconds) {
    Job job = defaultJob();
    job.width = 640;
    job.height = 360;
    job.pose.time = 1.5f;
    expectFrameAgrees(job);
}

// docs/architecture.md §7: the report does not depend on the thread count.
TEST(VisibilityCheck, SameReportForOneAndThreeThreads) {
    const Scene scene = builtinHuman();
    Job job = defaultJob();
    job.width = 320;
    job.height = 180;
    const Frame frame = renderFrame(scene, job);
    VisibilityReport one, three;
    tbb::task_arena(1).execute([&] { one = checkVisibility(scene, job, frame); });
    tbb::task_arena(3).execute([&] { three = checkVisibility(scene, job, frame); });
    EXPECT_EQ(one.coveredEither, three.coveredEither);
    EXPECT_EQ(one.agree, three.agree);
    EXPECT_EQ(one.disagreeOffEdge, three.disagreeOffEdge);
    EXPECT_EQ(one.firstOffEdge.size(), three.firstOffEdge.size());
    EXPECT_EQ(one.maxOnEdgeDistancePx, three.maxOnEdgeDistancePx);
}

// A job of two characters with scenes of their own: each draw is traced with its own
// character's scene. Both scenes' mesh 0 is a triangle seen from its back; character 1's material
// is doubleSided, character 0's is not (and its mesh 1 is a front-facing triangle on the left).
// Read from character 0's scene, character 1's triangle would be culled by Embree where the
// rasterizer draws it.
TEST(VisibilityCheck, EachCharacterIsTracedWithItsOwnScene) {
    Scene a = sceneWithMaterials(), b = sceneWithMaterials();
    const auto backFacing = [](float x, int material) {
        Primitive p = testing::triangle({x, 0.0f, 0.0f}, 0.2f);
        p.indices = {0, 2, 1};
        p.material = material;
        return p;
    };
    testing::addMeshNode(a, "hidden", backFacing(0.0f, 0));                           // source 0: culled by both
    testing::addMeshNode(a, "left", facingTriangle(0.0f, 0.2f, false, 0));           // source 1
    a.nodes.back().translation = {-0.3f, 0.0f, 0.0f};
    testing::addMeshNode(b, "right", backFacing(0.3f, 1));                            // source 2
    Job job = synthJob();
    job.characters = {CharacterDesc{}, CharacterDesc{}};
    const std::vector<Scene> scenes{a, b};
    const Frame frame = renderFrame(scenes, job);
    ASSERT_EQ(frame.drawSources.size(), 3u);
    const std::vector<std::uint32_t> raster = rasterSources(frame), embree = traceSources(scenes, frame);
    std::size_t seen[3] = {0, 0, 0};
    for (std::size_t i = 0; i < raster.size(); ++i) {
        EXPECT_EQ(raster[i], embree[i]) << "pixel " << i % 64 << ", " << i / 64;
        if (embree[i] < 3u) ++seen[embree[i]];
    }
    EXPECT_EQ(seen[0], 0u);
    EXPECT_GT(seen[1], 20u);
    EXPECT_GT(seen[2], 20u) << "character 1's back-facing doubleSided triangle";
    const VisibilityReport r = checkVisibility(scenes, job, frame);
    EXPECT_EQ(r.disagreeOffEdge, 0u) << describe(r);
    EXPECT_TRUE(r.passes()) << describe(r);
}

}  // namespace
}  // namespace ohref::ref
