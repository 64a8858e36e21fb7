#include "ref/pose/pose_file.h"

#include "ref/io/error.h"
#include "tests/support/test_scene_util.h"

#include <glm/gtc/matrix_transform.hpp>
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>

#include <cstring>

namespace ohref::ref {
namespace {

Scene oneJointScene() {
    Scene scene;
    const int j = testing::addNode(scene, "j");
    scene.nodes[j].rotation = glm::angleAxis(0.3f, glm::normalize(glm::vec3(1, 2, 3)));
    scene.nodes[j].translation = {0.1f, 1.7f, -0.3f};
    scene.skins.push_back(Skin{"s", {j}, {glm::mat4(1.0f)}, -1});
    return scene;
}

std::string expectError(const std::string& text, const Scene& scene) {
    try {
        parsePoseFile(text, "pose.json", scene);
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an InputError for " << text;
    return {};
}

// docs/pose.md: a PoseFrame written and read back is bit-identical (shortest round-trip numbers).
TEST(PoseFile, RoundTripIsBitExact) {
    const Scene scene = oneJointScene();
    PoseFrame pose = evaluatePose(scene, PoseDesc{}, "job.json");
    pose.morphWeights[3] = 0.1f;
    pose.morphWeights[51] = 1.0f / 3.0f;
    pose.timestamp = 1.25;
    const PoseFrame back = parsePoseFile(poseToJson(pose, scene), "pose.json", scene);
    ASSERT_EQ(back.joints.size(), 1u);
    EXPECT_EQ(std::memcmp(&back.joints[0], &pose.joints[0], sizeof(glm::mat4)), 0);
    EXPECT_EQ(std::memcmp(back.morphWeights.data(), pose.morphWeights.data(), sizeof(float) * kFacsCount), 0);
    EXPECT_EQ(std::memcmp(&back.nodeWorld[0], &pose.nodeWorld[0], sizeof(glm::mat4)), 0);
    EXPECT_EQ(back.timestamp, 1.25);
}

// Sizes are checked against the scene, keys against the format; weights may be any finite number.
TEST(PoseFile, BadFilesNameThePathAndProblem) {
    const Scene scene = oneJointScene();
    std::string weights = "[0";
    for (int i = 1; i < kFacsCount; ++i) weights += ",0";
    weights += "]";
    const std::string joint = "[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]";
    EXPECT_NE(expectError("{", scene).find("pose.json: malformed JSON at line 1"), std::string::npos);
    EXPECT_NE(expectError("{\"morphWeights\":" + weights + ",\"joints\":" + joint + ",\"tiemstamp\":1}", scene)
                  .find("/tiemstamp: unknown key"),
              std::string::npos);
    EXPECT_NE(expectError("{\"morphWeights\":[0,1],\"joints\":" + joint + "}", scene).find("/morphWeights: expected 52"),
              std::string::npos);
    EXPECT_NE(expectError("{\"morphWeights\":" + weights + ",\"joints\":[1,2,3]}", scene).find("/joints: expected 16 numbers"),
              std::string::npos);
    // A clip's overshoot (docs/pose.md: sampled weights are not clamped) reads back as written.
    std::string high = weights;
    high.replace(1, 1, "1.5");
    high.replace(high.size() - 2, 1, "-0.25");
    const PoseFrame overshoot = parsePoseFile("{\"morphWeights\":" + high + ",\"joints\":" + joint + "}", "pose.json", scene);
    EXPECT_EQ(overshoot.morphWeights[0], 1.5f);
    EXPECT_EQ(overshoot.morphWeights[51], -0.25f);
    // Without nodeWorld the rest pose places the nodes.
    const PoseFrame ok = parsePoseFile("{\"morphWeights\":" + weights + ",\"joints\":" + joint + "}", "pose.json", scene);
    EXPECT_FLOAT_EQ(ok.nodeWorld[0][3].y, 1.7f);
}

// A job's explicit FACS weights apply on top of a pose file too.
TEST(PoseFile, JobMorphWeightsOverrideTheFile) {
    const Scene scene = oneJointScene();
    const testing::TempDir dir("ohref_pose_file");
    const std::string path = dir.file("pose.json");
    PoseFrame pose = evaluatePose(scene, PoseDesc{}, "job.json");
    pose.morphWeights[facsIndex("jawOpen")] = 0.5f;
    {
        std::FILE* f = std::fopen(path.c_str(), "wb");
        const std::string text = poseToJson(pose, scene);
        std::fwrite(text.data(), 1, text.size(), f);
        std::fclose(f);
    }
    Job job;
    job.pose.file = path;
    job.pose.morphWeights = {{facsIndex("eyeBlinkRight"), 0.25f}};
    const PoseFrame got = poseForJob(scene, job);
    EXPECT_EQ(got.morphWeights[facsIndex("jawOpen")], 0.5f);
    EXPECT_EQ(got.morphWeights[facsIndex("eyeBlinkRight")], 0.25f);
    std::remove(path.c_str());
}

}  // namespace
}  // namespace ohref::ref
