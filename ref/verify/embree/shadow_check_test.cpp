// ref/verify/embree/shadow_check_test.cpp: the shadow map's hard term against Embree shadow rays.
#include "ref/verify/embree/shadow_check.h"

#include "ref/scene/builtin/builtin_human.h"
#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "tests/support/test_scene_util.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstdio>
#include <sstream>
#include <string>

namespace ohref::ref {
namespace {

std::string describe(const ShadowCheckReport& r) {
    std::ostringstream s;
    s << r.covered << " covered, " << r.facingAway << " facing away, " << r.compared << " compared (map shadows " << r.mapShadowed
      << ", rays shadow " << r.rayShadowed << "), " << r.offEdge() << " off edges agree " << 100.0 * r.agreementOffEdge()
      << " % (map only " << r.mapOnlyOffEdge << ", ray only " << r.rayOnlyOffEdge << ", of which " << r.rayOnlyWithinBiasOffEdge
      << " within the bias), " << r.edge << " at edges agree "
      << 100.0 * r.agreementAtEdge() << " %";
    for (const ShadowMismatch& m : r.firstOffEdge)
        s << "\n  pixel (" << m.x << ", " << m.y << "): " << (m.mapShadowed ? "map shadowed, ray lit" : "map lit, ray shadowed")
          << ", 3x3 term " << m.pcf3x3 << ", occluder at " << m.occluderDistance;
    return s.str();
}

// A 64×64 job looking down −Z at the origin from z = 1, the key light travelling (1, 0, −1).
Job synthJob() {
    Job job = defaultJob();
    job.width = 64;
    job.height = 64;
    job.camera.position = {0.0f, 0.0f, 1.0f};
    job.camera.target = {0.0f, 0.0f, 0.0f};
    job.camera.fovYDegrees = 60.0f;
    job.lighting.key.direction = {1.0f, 0.0f, -1.0f};
    return job;
}

// A receiver at z = −0.2 and, optionally, a small occluder at z = 0 whose shadow falls 0.2 to +x,
// beside it, where the camera sees the receiver. Both face +Z (and the light).
Scene occluderScene(bool withOccluder) {
    Scene scene;
    scene.materials.push_back(Material{});
    Primitive receiver = testing::triangle({0.0f, 0.0f, -0.2f}, 0.45f);
    receiver.material = 0;
    testing::addMeshNode(scene, "receiver", receiver);
    if (withOccluder) {
        Primitive occluder = testing::triangle({-0.12f, 0.0f, 0.0f}, 0.08f);
        occluder.material = 0;
        testing::addMeshNode(scene, "occluder", occluder);
    }
    return scene;
}

// The fit covers the non-culled meshes' boxes only.
TEST(ShadowCheck, CasterBoundsSkipCulledMeshes) {
    PosedScene posed;
    posed.meshes.resize(2);
    posed.meshes[0].worldBounds.extend(glm::vec3(0.0f));
    posed.meshes[0].worldBounds.extend(glm::vec3(1.0f));
    posed.meshes[1].worldBounds.extend(glm::vec3(5.0f));
    posed.meshes[1].culled = true;
    const Aabb b = shadowCasterBounds(posed);
    EXPECT_EQ(b.min, glm::vec3(0.0f));
    EXPECT_EQ(b.max, glm::vec3(1.0f));
    posed.meshes[0].culled = true;
    EXPECT_TRUE(shadowCasterBounds(posed).empty());
}

// A visible shadow: both methods find it, and they agree away from its edges.
TEST(ShadowCheck, OccluderShadowFoundByBoth) {
    const Scene scene = occluderScene(true);
    const Job job = synthJob();
    const Frame frame = renderFrame(scene, job);
    EXPECT_EQ(frame.buffers.shadowMap.size, 2048);
    const ShadowCheckReport r = checkShadows(scene, frame, frame.buffers.shadowFit, frame.buffers.shadowMap);
    EXPECT_GT(r.compared, 500u) << describe(r);
    EXPECT_EQ(r.facingAway, 0u) << describe(r);
    EXPECT_GT(r.rayShadowed, 20u) << describe(r);
    EXPECT_GT(r.mapShadowed, 20u) << describe(r);
    EXPECT_GE(r.agreementOffEdge(), kShadowMinAgreementOffEdge) << describe(r);
    EXPECT_TRUE(r.passes()) << describe(r);
}

// Without the occluder nothing is shadowed, by either method (no self-shadowing of the receiver).
TEST(ShadowCheck, NoOccluderNoShadow) {
    const Scene scene = occluderScene(false);
    const Job job = synthJob();
    const Frame frame = renderFrame(scene, job);
    const ShadowCheckReport r = checkShadows(scene, frame, frame.buffers.shadowFit, frame.buffers.shadowMap);
    EXPECT_GT(r.compared, 500u) << describe(r);
    EXPECT_EQ(r.rayShadowed, 0u) << describe(r);
    EXPECT_EQ(r.mapShadowed, 0u) << describe(r);
    EXPECT_EQ(r.edge, 0u) << describe(r);
    EXPECT_EQ(r.agreementOffEdge(), 1.0) << describe(r);
}

// A receiver facing away from the light is not compared (both methods say unlit).
TEST(ShadowCheck, FacingAwayIsSkipped) {
    const Scene scene = occluderScene(false);
    Job job = synthJob();
    job.lighting.key.direction = {1.0f, 0.0f, 1.0f};  // from behind the receiver
    const Frame frame = renderFrame(scene, job);
    const ShadowCheckReport r = checkShadows(scene, frame, frame.buffers.shadowFit, frame.buffers.shadowMap);
    EXPECT_GT(r.covered, 500u);
    EXPECT_EQ(r.facingAway, r.covered) << describe(r);
    EXPECT_EQ(r.compared, 0u) << describe(r);
}

// Every mesh culled: nothing to fit, so no map, nothing compared, and the check passes. The frame
// is built by hand (a culled mesh, no draws, an empty visibility buffer).
TEST(ShadowCheck, EverythingCulledHasNoMap) {
    const Scene scene = occluderScene(true);
    const Job job = synthJob();
    Frame frame;
    frame.cpu.posed.meshes.resize(1);
    frame.cpu.posed.meshes[0].worldBounds.extend(glm::vec3(1.0f));
    frame.cpu.posed.meshes[0].culled = true;
    frame.buffers.draws.drawBase = {0};
    frame.buffers.visibility = raster::VisibilityBuffer(8, 8);
    const FrameShadow shadow = renderFrameShadow(scene, job, frame);
    EXPECT_EQ(shadow.map.size, 0);
    const ShadowCheckReport r = checkShadows(scene, frame, shadow.fit, shadow.map);
    EXPECT_EQ(r.covered, 0u);
    EXPECT_TRUE(r.passes());
}

// The frame's own shadow pass (ref/frame/frame.cpp) is the one docs/pipeline.md §5.3 describes: redone here
// from the frame's posed meshes, the fit and the map are the same, bit for bit.
TEST(ShadowCheck, FrameShadowPassMatchesAnIndependentRender) {
    const Scene scene = builtinHuman();
    Job job = defaultJob();
    job.width = 320;
    job.height = 180;
    job.quality = Quality::Medium;  // 1024²
    const Frame frame = renderFrame(scene, job);
    const FrameShadow shadow = renderFrameShadow(scene, job, frame);
    EXPECT_EQ(shadow.map.size, 1024);
    EXPECT_EQ(frame.buffers.shadowMap.size, shadow.map.size);
    EXPECT_EQ(frame.buffers.shadowFit.centre, shadow.fit.centre);
    EXPECT_EQ(frame.buffers.shadowFit.radius, shadow.fit.radius);
    EXPECT_TRUE(frame.buffers.shadowFit.viewProjection() == shadow.fit.viewProjection());
    EXPECT_TRUE(frame.buffers.shadowMap.depth == shadow.map.depth);
}

// The check passes on the built-in frame at 640×360: >= 99 % agreement away from edges.
TEST(ShadowCheck, DefaultFrameAt640x360) {
    const Scene scene = builtinHuman();
    Job job = defaultJob();
    job.width = 640;
    job.height = 360;
    const Frame frame = renderFrame(scene, job);
    double shadowMs = 0.0;
    for (const PassTiming& t : frame.timings)
        if (t.pass == "shadow") shadowMs = t.ms;
    const ShadowCheckReport r = checkShadows(scene, frame, frame.buffers.shadowFit, frame.buffers.shadowMap);
    EXPECT_GT(r.covered, 640u * 360u / 4) << describe(r);
    EXPECT_GT(r.rayShadowed, 0u) << describe(r);
    EXPECT_GT(r.mapShadowed, 0u) << describe(r);
    EXPECT_GE(r.agreementOffEdge(), kShadowMinAgreementOffEdge) << describe(r);
    EXPECT_TRUE(r.passes()) << describe(r);
    // Every disagreement away from edges is the bias's light leak, never a false shadow.
    EXPECT_EQ(r.mapOnlyOffEdge, 0u) << describe(r);
    EXPECT_EQ(r.rayOnlyWithinBiasOffEdge, r.rayOnlyOffEdge) << describe(r);
    std::printf("[ info     ] 640x360, shadow map %d^2 (shadow pass %.1f ms): %s\n", frame.buffers.shadowMap.size, shadowMs,
                describe(r).c_str());
}

// docs/architecture.md §7: the report does not depend on the thread count.
TEST(ShadowCheck, SameReportForOneAndThreeThreads) {
    const Scene scene = builtinHuman();
    Job job = defaultJob();
    job.width = 320;
    job.height = 180;
    job.quality = Quality::Low;  // 512²: keeps the test fast
    const Frame frame = renderFrame(scene, job);
    ShadowCheckReport one, three;
    tbb::task_arena(1).execute([&] {
        const FrameShadow shadow = renderFrameShadow(scene, job, frame);
        one = checkShadows(scene, frame, shadow.fit, shadow.map);
    });
    tbb::task_arena(3).execute([&] {
        const FrameShadow shadow = renderFrameShadow(scene, job, frame);
        three = checkShadows(scene, frame, shadow.fit, shadow.map);
    });
    EXPECT_EQ(one.compared, three.compared);
    EXPECT_EQ(one.mapShadowed, three.mapShadowed);
    EXPECT_EQ(one.rayShadowed, three.rayShadowed);
    EXPECT_EQ(one.edge, three.edge);
    EXPECT_EQ(one.agreeOffEdge, three.agreeOffEdge);
    EXPECT_EQ(one.agreeAtEdge, three.agreeAtEdge);
    EXPECT_EQ(one.firstOffEdge.size(), three.firstOffEdge.size());
}

}  // namespace
}  // namespace ohref::ref
