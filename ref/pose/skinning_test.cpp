#include "ref/pose/skinning.h"

#include "tests/support/test_scene_util.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

namespace ohref::ref {
namespace {

using testing::addMeshNode;
using testing::addNode;
using testing::addTarget;

// A skinned single-vertex "triangle" (three copies of one vertex) with two joints.
struct TwoJointRig {
    Scene scene;
    int mesh = 0;
};

TwoJointRig twoJointRig(const glm::vec3& p, const glm::vec3& n, const glm::vec4& t, const glm::vec4& weights) {
    TwoJointRig rig;
    Primitive prim;
    prim.positions.assign(3, p);
    prim.normals.assign(3, n);
    prim.tangents.assign(3, t);
    prim.uv0.assign(3, glm::vec2(0.0f));
    prim.joints.assign(3, glm::uvec4(0, 1, 0, 0));
    prim.weights.assign(3, weights);
    prim.indices = {0, 1, 2};
    const int j0 = addNode(rig.scene, "j0");
    const int j1 = addNode(rig.scene, "j1");
    const int node = addMeshNode(rig.scene, "skinned", prim);
    rig.scene.nodes[node].skin = 0;
    rig.scene.skins.push_back(Skin{"skin", {j0, j1}, {glm::mat4(1.0f), glm::mat4(1.0f)}, -1});
    rig.mesh = rig.scene.nodes[node].mesh;
    return rig;
}

PoseFrame paletteOf(const Scene& scene, const glm::mat4& m0, const glm::mat4& m1) {
    PoseFrame pose;
    pose.joints = {m0, m1};
    pose.nodeWorld.assign(scene.nodes.size(), glm::mat4(1.0f));
    return pose;
}

const glm::mat4 kRotZ90ThenX1 =
    glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0)) * glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(0, 0, 1));

// docs/algorithms.md §8.1 test: p = (1,0,0), Δ = (0,0.1,0) at 0.5, M0 = I, M1 = RotZ(90°) then
// translate (1,0,0), weights (0.25, 0.75): glTF's order gives p' = (0.9625, 0.7625, 0) and the
// normal (1,0,0) becomes (0.3162278, 0.9486833, 0). Tolerance: float32 rounding of cos(90°).
TEST(Skinning, TwoJointBlendMatchesHandComputedValue) {
    TwoJointRig rig = twoJointRig({1, 0, 0}, {1, 0, 0}, {0, 1, 0, 1}, {0.25f, 0.75f, 0, 0});
    addTarget(rig.scene, rig.mesh, "jawOpen", std::vector<glm::vec3>(3, glm::vec3(0, 0.1f, 0)));
    PoseFrame pose = paletteOf(rig.scene, glm::mat4(1.0f), kRotZ90ThenX1);
    pose.morphWeights[facsIndex("jawOpen")] = 0.5f;

    const PosedScene posed = skinScene(rig.scene, pose, MorphOrder::BeforeSkinning);
    const PosedPrimitive& out = posed.meshes[0].primitives[0];
    EXPECT_NEAR(out.positions[0].x, 0.9625f, 1e-6f);
    EXPECT_NEAR(out.positions[0].y, 0.7625f, 1e-6f);
    EXPECT_NEAR(out.positions[0].z, 0.0f, 1e-6f);
    EXPECT_NEAR(out.normals[0].x, 0.3162278f, 1e-6f);
    EXPECT_NEAR(out.normals[0].y, 0.9486833f, 1e-6f);
    // Tangent (0,1,0): 0.25·(0,1,0) + 0.75·(-1,0,0) = (-0.75, 0.25, 0), normalised; w kept.
    EXPECT_NEAR(out.tangents[0].x, -0.9486833f, 1e-6f);
    EXPECT_NEAR(out.tangents[0].y, 0.3162278f, 1e-6f);
    EXPECT_EQ(out.tangents[0].w, 1.0f);
}

// glTF §3.7.2.1: a primitive without NORMAL has flat normals, those of the posed triangle. The
// triangle (0,0,0), (1,0,0), (0,1,0) (bind normal +Z) with its third vertex on joint 1, which
// moves up by 1: posed (0,1,1), face normal (1,0,0) × (0,1,1) = (0,-1,1), /√2 on all three
// vertices. Skinning the bind normal would have left +Z (a translation turns no normal).
TEST(Skinning, FlatNormalsAreThePosedTrianglesNormal) {
    TwoJointRig rig = twoJointRig({0, 0, 0}, {0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 0});
    Primitive& prim = rig.scene.meshes[rig.mesh].primitives[0];
    prim.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    prim.weights = {{1, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}};
    prim.flatNormals = true;
    const PoseFrame pose = paletteOf(rig.scene, glm::mat4(1.0f), glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 1)));
    const PosedScene posed = skinScene(rig.scene, pose, MorphOrder::AfterSkinning);
    const PosedPrimitive& out = posed.meshes[0].primitives[0];
    EXPECT_EQ(out.positions[2], glm::vec3(0, 1, 1));
    for (int v = 0; v < 3; ++v) {
        EXPECT_NEAR(out.normals[v].x, 0.0f, 1e-7f) << v;
        EXPECT_NEAR(out.normals[v].y, -0.70710678f, 1e-6f) << v;
        EXPECT_NEAR(out.normals[v].z, 0.70710678f, 1e-6f) << v;
    }
    prim.flatNormals = false;  // a file's own normals are skinned per vertex
    const PosedScene smooth = skinScene(rig.scene, pose, MorphOrder::AfterSkinning);
    EXPECT_EQ(smooth.meshes[0].primitives[0].normals[2], glm::vec3(0, 0, 1));
}

// docs/pipeline.md §5.2: normals go through the inverse-transpose, tangents through the matrix.
// Scaling x by 2 turns the plane x + y = 0 (normal (1,1,0)/√2) into x/2 + y = 0, whose normal is
// (1, 2, 0)/√5; its tangent (1,-1,0)/√2 becomes (2,-1,0)/√5. Both stay perpendicular.
TEST(Skinning, NormalUnderNonUniformScaleUsesInverseTranspose) {
    const float r = 1.0f / std::sqrt(2.0f);
    TwoJointRig rig = twoJointRig({0.5f, -0.5f, 0}, {r, r, 0}, {r, -r, 0, -1}, {1, 0, 0, 0});
    const PoseFrame pose = paletteOf(rig.scene, glm::scale(glm::mat4(1.0f), glm::vec3(2, 1, 1)), glm::mat4(1.0f));
    const PosedPrimitive out = skinScene(rig.scene, pose, MorphOrder::AfterSkinning).meshes[0].primitives[0];
    EXPECT_FLOAT_EQ(out.positions[0].x, 1.0f);
    EXPECT_NEAR(out.normals[0].x, 0.4472136f, 1e-6f);
    EXPECT_NEAR(out.normals[0].y, 0.8944272f, 1e-6f);
    EXPECT_NEAR(out.tangents[0].x, 0.8944272f, 1e-6f);
    EXPECT_NEAR(out.tangents[0].y, -0.4472136f, 1e-6f);
    EXPECT_EQ(out.tangents[0].w, -1.0f);
    EXPECT_NEAR(glm::dot(glm::vec3(out.tangents[0]), out.normals[0]), 0.0f, 1e-6f);
}

// docs/pipeline.md §5.2: under a head joint rotated 90° about Y, the engine's order adds the delta
// (0,0,0.1) unrotated, glTF's order rotates it with the head: (0.1,0,0) instead of (0,0,0.1).
TEST(Skinning, MorphOrdersDifferUnderARotatedJoint) {
    TwoJointRig rig = twoJointRig({0, 1, 0}, {0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 0});
    addTarget(rig.scene, rig.mesh, "jawForward", std::vector<glm::vec3>(3, glm::vec3(0, 0, 0.1f)));
    PoseFrame pose = paletteOf(rig.scene, glm::mat4(1.0f), glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(0, 1, 0)));
    pose.morphWeights[facsIndex("jawForward")] = 1.0f;

    const glm::vec3 after = skinScene(rig.scene, pose, MorphOrder::AfterSkinning).meshes[0].primitives[0].positions[0];
    const glm::vec3 before = skinScene(rig.scene, pose, MorphOrder::BeforeSkinning).meshes[0].primitives[0].positions[0];
    EXPECT_NEAR(after.x, 0.0f, 1e-6f);
    EXPECT_NEAR(after.y, 1.0f, 1e-6f);
    EXPECT_NEAR(after.z, 0.1f, 1e-6f);
    EXPECT_NEAR(before.x, 0.1f, 1e-6f);
    EXPECT_NEAR(before.y, 1.0f, 1e-6f);
    EXPECT_NEAR(before.z, 0.0f, 1e-6f);
}

// An unskinned mesh is placed by its node's world matrix; its bounds follow.
TEST(Skinning, UnskinnedMeshUsesNodeWorldAndBounds) {
    Scene scene;
    addMeshNode(scene, "tri", testing::triangle());
    PoseFrame pose;
    pose.nodeWorld = {glm::translate(glm::mat4(1.0f), glm::vec3(0, 2, 0))};
    const PosedScene posed = skinScene(scene, pose, MorphOrder::AfterSkinning);
    ASSERT_EQ(posed.meshes.size(), 1u);
    EXPECT_EQ(posed.meshes[0].primitives[0].positions[2], glm::vec3(0.0f, 2.1f, 0.0f));
    EXPECT_FLOAT_EQ(posed.meshes[0].worldBounds.min.y, 1.9f);
    EXPECT_FLOAT_EQ(posed.meshes[0].worldBounds.max.x, 0.1f);
    EXPECT_FALSE(posed.meshes[0].background);
}

// Morph deltas are applied for k = 0…51 in order with the PoseFrame's weights; weight 0 moves nothing.
TEST(Skinning, MorphWeightsScaleTheirDeltas) {
    Scene scene;
    const int node = addMeshNode(scene, "face", testing::triangle());
    const int mesh = scene.nodes[node].mesh;
    addTarget(scene, mesh, "eyeBlinkLeft", {{0, -0.01f, 0}, {0, 0, 0}, {0, 0, 0}});
    addTarget(scene, mesh, "eyeBlinkRight", {{0, 0, 0}, {0, -0.02f, 0}, {0, 0, 0}});
    PoseFrame pose;
    pose.nodeWorld = {glm::mat4(1.0f)};
    pose.morphWeights[facsIndex("eyeBlinkLeft")] = 0.5f;
    const PosedPrimitive out = skinScene(scene, pose, MorphOrder::AfterSkinning).meshes[0].primitives[0];
    EXPECT_FLOAT_EQ(out.positions[0].y, -0.1f + 0.5f * -0.01f);
    EXPECT_FLOAT_EQ(out.positions[1].y, -0.1f);
}

}  // namespace
}  // namespace ohref::ref
