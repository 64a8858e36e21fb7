// Every morph target is applied, as glTF applies them: the 52 FACS weights on the targets that
// carry them, and every other target with a weight of its own (mesh.weights or node.weights by
// default, animation weights channels, a job's morphWeights by the target's name). docs/pose.md
// "Morph targets".
#include "ref/io/error.h"
#include "ref/pose/pose.h"
#include "ref/pose/pose_file.h"
#include "ref/pose/skinning.h"
#include "tests/support/test_scene_util.h"

#include <gtest/gtest.h>

#include <string>

namespace ohref::ref {
namespace {

using testing::addMeshNode;
using testing::addTarget;

// One triangle with three targets: "jawOpen" (a FACS weight), "Angry" and "thin" (weights of their
// own). Each moves vertex 0 along its own axis by 1, 2 and 4, so a posed x, y, z reads back the
// three weights applied: x = w(jawOpen), y = 2·w(Angry), z = 4·w(thin), plus vertex 0's bind
// position (-0.1, -0.1, 0).
struct MorphScene {
    Scene scene;
    int node = -1;
};

MorphScene morphScene() {
    MorphScene ms;
    ms.node = addMeshNode(ms.scene, "face", testing::triangle());
    const int mesh = ms.scene.nodes[ms.node].mesh;
    const auto delta = [](glm::vec3 d) { return std::vector<glm::vec3>{d, glm::vec3(0), glm::vec3(0)}; };
    addTarget(ms.scene, mesh, "jawOpen", delta({1, 0, 0}));
    addTarget(ms.scene, mesh, "Angry", delta({0, 2, 0}));
    addTarget(ms.scene, mesh, "thin", delta({0, 0, 4}));
    ms.scene.source = "face.gltf";
    return ms;
}

// Vertex 0 after posing, minus its bind position.
glm::vec3 moved(const Scene& scene, const PoseFrame& pose) {
    const PosedScene posed = skinScene(scene, pose, MorphOrder::AfterSkinning);
    return posed.meshes[0].primitives[0].positions[0] - glm::vec3(-0.1f, -0.1f, 0.0f);
}

AnimationSampler linear(std::vector<float> in, std::vector<float> out, int components) {
    AnimationSampler s;
    s.interpolation = Interpolation::Linear;
    s.input = std::move(in);
    s.output = std::move(out);
    s.components = components;
    return s;
}

PoseDesc restPose() {
    PoseDesc desc;
    desc.clipsGiven = true;  // no clips: the rest pose
    return desc;
}

// glTF: mesh.weights are the default weights of every target, not only of FACS carriers; a
// node's own weights replace them on that node.
TEST(MorphTargets, MeshAndNodeWeightsAreTheDefaults) {
    MorphScene ms = morphScene();
    ms.scene.meshes[0].weights = {0.5f, 0.25f, 0.125f};
    const glm::vec3 d = moved(ms.scene, evaluatePose(ms.scene, restPose(), "job.json"));
    EXPECT_FLOAT_EQ(d.x, 0.5f);
    EXPECT_FLOAT_EQ(d.y, 0.5f);  // 2 × 0.25
    EXPECT_FLOAT_EQ(d.z, 0.5f);  // 4 × 0.125
    ms.scene.nodes[ms.node].weights = {0.0f, 1.0f, 0.0f};
    const PoseFrame pose = evaluatePose(ms.scene, restPose(), "job.json");
    EXPECT_EQ(pose.morphWeights[facsIndex("jawOpen")], 0.0f);
    EXPECT_EQ(pose.targetWeights[ms.node], (std::vector<float>{0.0f, 1.0f, 0.0f}));
    EXPECT_EQ(moved(ms.scene, pose), glm::vec3(0.0f, 2.0f, 0.0f));
}

// An animation's weights channel drives every target of the node's mesh; two clips blend those
// weights as they blend FACS weights (weighted means, a clip without the channel giving the rest
// value). Sampled weights are not clamped.
TEST(MorphTargets, WeightsChannelsDriveEveryTarget) {
    MorphScene ms = morphScene();
    Animation talk;
    talk.name = "talk";
    talk.samplers.push_back(linear({0, 1}, {0, 0, 0, 1, 1, 1.5f}, 3));
    talk.channels.push_back({0, ms.node, AnimPath::Weights});
    Animation idle;
    idle.name = "idle";
    idle.samplers.push_back(linear({0, 1}, {0, 0, 0, 0, 0, 0}, 3));
    idle.channels.push_back({0, ms.node, AnimPath::Translation});
    ms.scene.animations = {talk, idle};
    PoseDesc desc;
    desc.time = 0.5f;
    const glm::vec3 one = moved(ms.scene, evaluatePose(ms.scene, desc, "job.json"));
    EXPECT_FLOAT_EQ(one.x, 0.5f);
    EXPECT_FLOAT_EQ(one.y, 1.0f);   // 2 × 0.5
    EXPECT_FLOAT_EQ(one.z, 3.0f);   // 4 × 0.75
    desc.clipsGiven = true;
    desc.clips = {ClipDesc{"talk"}};
    desc.clips[0].loop = false;  // the last key holds at 1 s
    desc.time = 1.0f;
    EXPECT_FLOAT_EQ(moved(ms.scene, evaluatePose(ms.scene, desc, "job.json")).z, 6.0f);  // 4 × 1.5, not clamped
    // At 0.5 s, talk at weight 1 and idle (no weights channel: the rest weights 0) at weight 3:
    // a quarter of talk's (0.5, 0.5, 0.75).
    desc.time = 0.5f;
    desc.clips = {ClipDesc{"talk", 1.0f}, ClipDesc{"idle", 3.0f}};
    const PoseFrame blended = evaluatePose(ms.scene, desc, "job.json");
    EXPECT_FLOAT_EQ(blended.morphWeights[facsIndex("jawOpen")], 0.125f);
    EXPECT_FLOAT_EQ(blended.targetWeights[ms.node][1], 0.125f);
    EXPECT_FLOAT_EQ(blended.targetWeights[ms.node][2], 0.1875f);
}

// A job names a target by its own name ("Angry") or a FACS weight ("jawOpen", any spelling the
// FACS matching accepts); job weights are clamped to [0, 1] and win over the clips.
TEST(MorphTargets, JobWeightsByTargetName) {
    MorphScene ms = morphScene();
    ms.scene.meshes[0].weights = {0.0f, 0.0f, 0.5f};
    PoseDesc desc = restPose();
    desc.morphWeights = {{"Angry", 0.75f}, {"jaw_open", 0.25f}, {"thin", 3.0f}};
    const PoseFrame pose = evaluatePose(ms.scene, desc, "job.json");
    EXPECT_EQ(pose.morphWeights[facsIndex("jawOpen")], 0.25f);
    EXPECT_EQ(pose.targetWeights[ms.node], (std::vector<float>{0.25f, 0.75f, 1.0f}));
    EXPECT_EQ(moved(ms.scene, pose), glm::vec3(0.25f, 1.5f, 4.0f));
}

// An unknown name is an error naming the job's key and the names the scene has.
TEST(MorphTargets, UnknownTargetNameNamesTheScenesNames) {
    const MorphScene ms = morphScene();
    PoseDesc desc = restPose();
    desc.morphWeights = {{"Angyr", 1.0f}};
    try {
        evaluatePose(ms.scene, desc, "job.json");
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("job.json: /pose/morphWeights/Angyr: no morph target \"Angyr\" in face.gltf"), std::string::npos)
            << msg;
        EXPECT_NE(msg.find("\"Angry\", \"thin\""), std::string::npos) << msg;
    }
}

// A second target for one FACS weight keeps a weight of its own: the FACS weight moves only the
// first, the mesh's default weight moves the second. Deltas are added FACS weights first, then
// the others in file order.
TEST(MorphTargets, SecondCarrierOfAFacsWeightHasItsOwn) {
    MorphScene ms = morphScene();
    Mesh& mesh = ms.scene.meshes[0];
    mesh.targetNames[2] = "jawOpen";
    mesh.targetFacs[2] = -1;  // what the loader gives a second target named for jawOpen
    mesh.weights = {0.0f, 0.5f, 0.25f};
    PoseDesc desc = restPose();
    desc.morphWeights = {{"jawOpen", 1.0f}};
    const PoseFrame pose = evaluatePose(ms.scene, desc, "job.json");
    EXPECT_EQ(moved(ms.scene, pose), glm::vec3(1.0f, 1.0f, 1.0f));
    const std::vector<ActiveMorph> active = activeMorphs(ms.scene, pose, ms.node, mesh.primitives[0]);
    ASSERT_EQ(active.size(), 3u);
    EXPECT_EQ(active[0].target, 0);
    EXPECT_EQ(active[1].target, 1);
    EXPECT_EQ(active[2].target, 2);
    EXPECT_EQ(active[2].weight, 0.25f);
}

// The pose file carries the weights of targets without a FACS weight (a node's mesh with such
// targets only) and reads them back bit for bit; a node left out gets its rest weights.
TEST(MorphTargets, PoseFileCarriesTargetWeights) {
    MorphScene ms = morphScene();
    ms.scene.meshes[0].weights = {0.0f, 0.125f, 0.0f};
    PoseDesc desc = restPose();
    desc.morphWeights = {{"thin", 1.0f / 3.0f}};
    const PoseFrame pose = evaluatePose(ms.scene, desc, "job.json");
    const std::string text = poseToJson(pose, ms.scene);
    EXPECT_NE(text.find("\"targetWeights\""), std::string::npos) << text;
    const PoseFrame back = parsePoseFile(text, "pose.json", ms.scene);
    EXPECT_EQ(back.targetWeights, pose.targetWeights);
    EXPECT_EQ(moved(ms.scene, back), moved(ms.scene, pose));
    const std::string joints = "\"joints\": []";
    const std::string facs = "\"morphWeights\": [" + std::string(51 * 2, ' ') + "]";
    std::string zeros;
    for (int i = 0; i < kFacsCount; ++i) zeros += i ? ",0" : "0";
    const std::string head = "{\"morphWeights\": [" + zeros + "], " + joints;
    EXPECT_EQ(parsePoseFile(head + "}", "pose.json", ms.scene).targetWeights[ms.node],
              (std::vector<float>{0.0f, 0.125f, 0.0f}));
    const auto errorOf = [&](const std::string& tail) {
        try {
            parsePoseFile(head + ", \"targetWeights\": " + tail + "}", "pose.json", ms.scene);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(errorOf("{\"0\": [1, 2]}").find("pose.json: /targetWeights/0: expected 3 numbers"), std::string::npos);
    EXPECT_NE(errorOf("{\"1\": [1, 2, 3]}").find("pose.json: /targetWeights/1: node 1 of face.gltf does not exist"),
              std::string::npos);
    EXPECT_NE(errorOf("{\"00\": [1, 2, 3]}").find("/targetWeights/00: expected a node index"), std::string::npos);
    EXPECT_NE(errorOf("[]").find("pose.json: /targetWeights: expected an object"), std::string::npos) << errorOf("[]");
}

}  // namespace
}  // namespace ohref::ref
