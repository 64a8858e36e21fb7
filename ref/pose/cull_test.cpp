#include "ref/pose/cull.h"

#include "tests/support/test_scene_util.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

namespace ohref::ref {
namespace {

Aabb box(glm::vec3 lo, glm::vec3 hi) {
    Aabb b;
    b.extend(lo);
    b.extend(hi);
    return b;
}

// The default camera looks down -Z from z = 0.75: a box at the target is inside, boxes behind
// the camera, beyond far, or far to the side are outside.
TEST(Cull, BoxesAgainstTheDefaultFrustum) {
    const CameraDesc desc;
    const auto planes = frustumPlanes(makeCamera(desc, 1920, 1080).viewProjection());
    EXPECT_FALSE(outsideFrustum(box({-0.1f, 1.5f, -0.1f}, {0.1f, 1.7f, 0.1f}), planes));
    EXPECT_TRUE(outsideFrustum(box({-0.1f, 1.5f, 2.0f}, {0.1f, 1.7f, 2.2f}), planes));     // behind
    EXPECT_TRUE(outsideFrustum(box({-0.1f, 1.5f, -30.0f}, {0.1f, 1.7f, -25.0f}), planes));  // beyond far
    EXPECT_TRUE(outsideFrustum(box({5.0f, 1.5f, -0.1f}, {5.2f, 1.7f, 0.1f}), planes));      // right
    EXPECT_FALSE(outsideFrustum(box({-10.0f, -10.0f, -1.0f}, {10.0f, 10.0f, 0.0f}), planes));  // contains it
    EXPECT_TRUE(outsideFrustum(Aabb{}, planes));  // empty
}

// docs/pipeline.md §5.1: a mesh moved outside the frustum is culled, the other is kept.
TEST(Cull, MeshMovedOutsideTheFrustumIsCulled) {
    Scene scene;
    testing::addMeshNode(scene, "inside", testing::triangle({0, 1.55f, 0}));
    testing::addMeshNode(scene, "outside", testing::triangle({0, 1.55f, 0}));
    PoseFrame pose;
    pose.nodeWorld = {glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), glm::vec3(100, 0, 0))};
    PosedScene posed = skinScene(scene, pose, MorphOrder::AfterSkinning);
    EXPECT_EQ(cullMeshes(posed, makeCamera(CameraDesc{}, 640, 480)), 1);
    EXPECT_FALSE(posed.meshes[0].culled);
    EXPECT_TRUE(posed.meshes[1].culled);
}

// Clip space is OpenGL's: a point on the near plane maps to z_ndc = -1, on the far plane to +1.
TEST(Cull, ProjectionIsGlClipSpace) {
    CameraDesc desc;
    desc.position = {0, 0, 0};
    desc.target = {0, 0, -1};
    desc.near = 0.1f;
    desc.far = 100.0f;
    const glm::mat4 vp = makeCamera(desc, 100, 100).viewProjection();
    const glm::vec4 n = vp * glm::vec4(0, 0, -0.1f, 1);
    const glm::vec4 f = vp * glm::vec4(0, 0, -100.0f, 1);
    EXPECT_NEAR(n.z / n.w, -1.0f, 1e-5f);
    EXPECT_NEAR(f.z / f.w, 1.0f, 1e-5f);
    // docs/algorithms.md §7.8: eye z = -1 gives z_ndc = 0.801801802.
    const glm::vec4 m = vp * glm::vec4(0, 0, -1.0f, 1);
    EXPECT_NEAR(m.z / m.w, 0.801801802f, 1e-5f);
}

}  // namespace
}  // namespace ohref::ref
