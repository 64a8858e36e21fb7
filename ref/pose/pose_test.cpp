#include "ref/pose/pose.h"

#include "ref/io/error.h"
#include "tests/support/test_scene_util.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace ohref::ref {
namespace {

using testing::addMeshNode;
using testing::addNode;
using testing::addTarget;

AnimationSampler sampler(Interpolation interp, std::vector<float> in, std::vector<float> out, int components) {
    AnimationSampler s;
    s.interpolation = interp;
    s.input = std::move(in);
    s.output = std::move(out);
    s.components = components;
    return s;
}

// glTF 2.0 LINEAR: keys (0 s, 1) and (2 s, 5) give 1 + (5 - 1)·0.25 = 2 at 0.5 s; outside the
// range the end values hold.
TEST(PoseSampling, LinearInterpolatesAndClamps) {
    const AnimationSampler s = sampler(Interpolation::Linear, {0, 2}, {1, 0, 0, 5, 0, 0}, 3);
    float v[3];
    sampleAnimation(s, 0.5f, false, v);
    EXPECT_FLOAT_EQ(v[0], 2.0f);
    sampleAnimation(s, -1.0f, false, v);
    EXPECT_FLOAT_EQ(v[0], 1.0f);
    sampleAnimation(s, 9.0f, false, v);
    EXPECT_FLOAT_EQ(v[0], 5.0f);
}

// glTF 2.0 STEP: the value of the key at or before t, up to the next key.
TEST(PoseSampling, StepHoldsThePreviousKey) {
    const AnimationSampler s = sampler(Interpolation::Step, {0, 1, 2}, {10, 20, 30}, 1);
    float v;
    sampleAnimation(s, 0.999f, false, &v);
    EXPECT_EQ(v, 10.0f);
    sampleAnimation(s, 1.0f, false, &v);
    EXPECT_EQ(v, 20.0f);
    sampleAnimation(s, 1.5f, false, &v);
    EXPECT_EQ(v, 20.0f);
}

// glTF 2.0 Appendix C: keys (0 s: v 0, out-tangent 1) and (2 s: in-tangent 0, v 1) at t = 1:
// s = 0.5, td = 2, h00 = 0.5, h10 = 0.125·2, h01 = 0.5, h11 = -0.125·2, so
// p = 0.5·0 + 0.25·1 + 0.5·1 - 0.25·0 = 0.75 (a linear blend would give 0.5).
TEST(PoseSampling, CubicSplineMatchesHermiteByHand) {
    // Per key: in-tangent, value, out-tangent.
    const AnimationSampler s = sampler(Interpolation::CubicSpline, {0, 2}, {9, 0, 1, 0, 1, 9}, 1);
    float v;
    sampleAnimation(s, 1.0f, false, &v);
    EXPECT_FLOAT_EQ(v, 0.75f);
    sampleAnimation(s, 0.0f, false, &v);
    EXPECT_EQ(v, 0.0f);
    sampleAnimation(s, 2.0f, false, &v);
    EXPECT_EQ(v, 1.0f);
}

// LINEAR rotations are slerped: halfway from identity to 90° about Z is 45° about Z,
// (0, 0, sin 22.5°, cos 22.5°) = (0, 0, 0.3826834, 0.9238795), along the short arc even when the
// second key is stored as -q.
TEST(PoseSampling, LinearRotationSlerpsShortestArc) {
    const float h = std::sqrt(0.5f);
    for (float sign : {1.0f, -1.0f}) {
        const AnimationSampler s = sampler(Interpolation::Linear, {0, 1}, {0, 0, 0, 1, 0, 0, sign * h, sign * h}, 4);
        float q[4];
        sampleAnimation(s, 0.5f, true, q);
        EXPECT_NEAR(q[0], 0.0f, 1e-7f);
        EXPECT_NEAR(q[2], 0.3826834f, 1e-6f);
        EXPECT_NEAR(q[3], 0.9238795f, 1e-6f);
    }
}

// CUBICSPLINE rotations are normalised after the Hermite blend (glTF 2.0 Appendix C).
TEST(PoseSampling, CubicRotationIsNormalised) {
    const float h = std::sqrt(0.5f);
    const AnimationSampler s = sampler(Interpolation::CubicSpline, {0, 1},
                                       {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, h, h, 0, 0, 0, 0}, 4);
    float q[4];
    sampleAnimation(s, 0.5f, true, q);
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0f, 1e-6f);
    EXPECT_NEAR(q[2] / q[3], std::tan(glm::radians(22.5f)), 1e-6f);
}

// Every rotation sample is unit, whichever path produced it: keys of lengths 0.9 and 1.2 (files
// round their keys) held by STEP and at the ends, slerped (90° apart), blended by the nlerp of
// close keys (0.2° apart, dot > 0.9995) and splined. The directions are those of the unit keys:
// halfway between identity and 90° about Z is (0, 0, sin 22.5°, cos 22.5°); halfway between
// identity and 0.2° about Z is 0.1° about Z.
TEST(PoseSampling, EveryRotationSampleIsUnit) {
    const float h = std::sqrt(0.5f);
    const float c = std::cos(glm::radians(0.1f)), sn = std::sin(glm::radians(0.1f));
    const auto length = [](const float* q) { return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]); };
    float q[4];
    const AnimationSampler far = sampler(Interpolation::Linear, {0, 1}, {0, 0, 0, 0.9f, 0, 0, 1.2f * h, 1.2f * h}, 4);
    for (float t : {-1.0f, 0.0f, 0.5f, 1.0f, 2.0f}) {
        sampleAnimation(far, t, true, q);
        EXPECT_NEAR(length(q), 1.0f, 1e-6f) << "slerp at " << t;
    }
    sampleAnimation(far, 0.5f, true, q);
    EXPECT_NEAR(q[2], 0.3826834f, 1e-6f);
    EXPECT_NEAR(q[3], 0.9238795f, 1e-6f);
    const AnimationSampler near = sampler(Interpolation::Linear, {0, 1}, {0, 0, 0, 0.9f, 0, 0, 1.2f * sn * 2.0f * c, 1.2f * (c * c - sn * sn)}, 4);
    sampleAnimation(near, 0.5f, true, q);
    EXPECT_NEAR(length(q), 1.0f, 1e-6f) << "nlerp";
    EXPECT_NEAR(q[2] / q[3], std::tan(glm::radians(0.1f)), 1e-5f);
    const AnimationSampler step = sampler(Interpolation::Step, {0, 1}, {0, 0, 0, 0.9f, 0, 0, 1.2f * h, 1.2f * h}, 4);
    sampleAnimation(step, 0.5f, true, q);
    EXPECT_EQ(q[3], 1.0f);
    sampleAnimation(step, 1.5f, true, q);
    EXPECT_NEAR(length(q), 1.0f, 1e-6f) << "step";
    const AnimationSampler cubic = sampler(Interpolation::CubicSpline, {0, 1},
                                           {0, 0, 0, 0, 0, 0, 0, 0.9f, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1.2f * h, 1.2f * h, 0, 0, 0, 0}, 4);
    sampleAnimation(cubic, 0.25f, true, q);
    EXPECT_NEAR(length(q), 1.0f, 1e-6f) << "cubic";
}

// A scene with a root and a child joint, one clip translating the child, one raising a FACS weight.
struct ClipScene {
    Scene scene;
    int child = -1;
};

ClipScene clipScene() {
    ClipScene cs;
    const int root = addNode(cs.scene, "root");
    cs.scene.nodes[root].translation = {0, 1, 0};
    cs.child = addNode(cs.scene, "child", root);
    const int face = addMeshNode(cs.scene, "face", testing::triangle());
    addTarget(cs.scene, cs.scene.nodes[face].mesh, "jawOpen", std::vector<glm::vec3>(3, glm::vec3(0)));
    Animation walk;
    walk.name = "walk";
    walk.samplers.push_back(sampler(Interpolation::Linear, {0, 1}, {0, 0, 0, 2, 0, 0}, 3));
    walk.channels.push_back({0, cs.child, AnimPath::Translation});
    Animation talk;
    talk.name = "talk";
    talk.samplers.push_back(sampler(Interpolation::Linear, {0, 1}, {0, 1}, 1));
    talk.channels.push_back({0, face, AnimPath::Weights});
    cs.scene.animations = {walk, talk};
    return cs;
}

// docs/pipeline.md §5.1: with no clips given, the first animation plays at weight 1; node worlds
// compose parent × child.
TEST(Pose, DefaultClipIsTheFirstAnimation) {
    const ClipScene cs = clipScene();
    PoseDesc desc;
    desc.time = 0.25f;
    const PoseFrame pose = evaluatePose(cs.scene, desc, "job.json");
    EXPECT_FLOAT_EQ(pose.nodeWorld[cs.child][3].x, 0.5f);
    EXPECT_FLOAT_EQ(pose.nodeWorld[cs.child][3].y, 1.0f);
    EXPECT_EQ(pose.timestamp, 0.25);
}

// Clips blend by weight: walk (x = 1 at 0.5 s) at weight 1 and talk (rest, x = 0) at weight 3
// give x = 0.25; talk's jawOpen 0.5 at weight 3 and walk's rest 0 give 0.375.
TEST(Pose, ClipsBlendByWeight) {
    const ClipScene cs = clipScene();
    PoseDesc desc;
    desc.time = 0.5f;
    desc.clipsGiven = true;
    desc.clips = {ClipDesc{"walk", 1.0f}, ClipDesc{"#1", 3.0f}};
    const PoseFrame pose = evaluatePose(cs.scene, desc, "job.json");
    EXPECT_FLOAT_EQ(pose.nodeWorld[cs.child][3].x, 0.25f);
    EXPECT_FLOAT_EQ(pose.morphWeights[facsIndex("jawOpen")], 0.375f);
}

// Explicit FACS weights override the clips; looping wraps the clip time (1.25 s → 0.25 s).
TEST(Pose, MorphOverridesAndLooping) {
    const ClipScene cs = clipScene();
    PoseDesc desc;
    desc.time = 1.25f;
    desc.clipsGiven = true;
    desc.clips = {ClipDesc{"talk"}};
    desc.morphWeights = {{facsIndex("eyeBlinkLeft"), 0.7f}};
    const PoseFrame pose = evaluatePose(cs.scene, desc, "job.json");
    EXPECT_FLOAT_EQ(pose.morphWeights[facsIndex("jawOpen")], 0.25f);
    EXPECT_FLOAT_EQ(pose.morphWeights[facsIndex("eyeBlinkLeft")], 0.7f);
    desc.clips[0].loop = false;
    EXPECT_FLOAT_EQ(evaluatePose(cs.scene, desc, "job.json").morphWeights[facsIndex("jawOpen")], 1.0f);
}

// Weights sampled from a clip are not clamped (glTF allows any weight; a CUBICSPLINE clip may
// overshoot): keys 0 and 1 with out-tangent 8 at key 0 give, at s = 0.5 (td = 1),
// h10·8 + h01·1 = 0.125·8 + 0.5 = 1.5; keys 0 and 0 with out-tangent -8 give -1. A job's
// weight is clamped to [0, 1].
TEST(Pose, SampledWeightsAreNotClampedJobWeightsAre) {
    ClipScene cs = clipScene();
    cs.scene.animations[1].samplers[0] = sampler(Interpolation::CubicSpline, {0, 1}, {0, 0, 8, 0, 1, 0}, 1);
    PoseDesc desc;
    desc.time = 0.5f;
    desc.clipsGiven = true;
    desc.clips = {ClipDesc{"talk"}};
    EXPECT_FLOAT_EQ(evaluatePose(cs.scene, desc, "job.json").morphWeights[facsIndex("jawOpen")], 1.5f);
    cs.scene.animations[1].samplers[0] = sampler(Interpolation::CubicSpline, {0, 1}, {0, 0, -8, 0, 0, 0}, 1);
    EXPECT_FLOAT_EQ(evaluatePose(cs.scene, desc, "job.json").morphWeights[facsIndex("jawOpen")], -1.0f);
    desc.morphWeights = {{facsIndex("jawOpen"), 1.25f}, {facsIndex("eyeBlinkLeft"), -0.5f}};
    const PoseFrame pose = evaluatePose(cs.scene, desc, "job.json");
    EXPECT_EQ(pose.morphWeights[facsIndex("jawOpen")], 1.0f);
    EXPECT_EQ(pose.morphWeights[facsIndex("eyeBlinkLeft")], 0.0f);
}

TEST(Pose, UnknownClipIsAnErrorNamingIt) {
    const ClipScene cs = clipScene();
    PoseDesc desc;
    desc.clipsGiven = true;
    desc.clips = {ClipDesc{"run"}};
    try {
        evaluatePose(cs.scene, desc, "job.json");
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("job.json: /pose/clips/0/name"), std::string::npos) << msg;
        EXPECT_NE(msg.find("\"run\""), std::string::npos) << msg;
        EXPECT_NE(msg.find("\"walk\""), std::string::npos) << msg;
    }
}

// docs/pipeline.md §2: the palette entry of joint j is world(j) × inverseBind(j).
TEST(Pose, PaletteIsWorldTimesInverseBind) {
    Scene scene;
    const int j = addNode(scene, "j");
    scene.nodes[j].translation = {0, 2, 0};
    scene.skins.push_back(Skin{"s", {j}, {glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0))}, -1});
    const PoseFrame pose = evaluatePose(scene, PoseDesc{}, "job.json");
    ASSERT_EQ(pose.joints.size(), 1u);
    EXPECT_FLOAT_EQ(pose.joints[0][3].y, 1.0f);
    EXPECT_EQ(paletteSize(scene), 1);
}

}  // namespace
}  // namespace ohref::ref
