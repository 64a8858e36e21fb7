#include "ref/pose/pose_stream.h"

#include "ref/io/error.h"
#include "ref/pose/pose_file.h"
#include "tests/support/test_scene_util.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>

namespace ohref::ref {
namespace {

constexpr int kJaw = 24;  // any FACS weight: its value marks the line

Scene oneJointScene() {
    Scene scene;
    const int j = testing::addNode(scene, "j");
    scene.nodes[j].translation = {0.1f, 1.7f, -0.3f};
    scene.skins.push_back(Skin{"s", {j}, {glm::mat4(1.0f)}, -1});
    return scene;
}

// A PoseFrame as one line, its jawOpen weight marking it, at `t`.
nlohmann::ordered_json poseJson(const Scene& scene, float jaw) {
    PoseFrame pose = evaluatePose(scene, PoseDesc{}, "job.json");
    pose.morphWeights[kJaw] = jaw;
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(poseToJson(pose, scene));
    j.erase("timestamp");
    return j;
}

std::string plainLine(const Scene& scene, double t, float jaw) {
    nlohmann::ordered_json j = poseJson(scene, jaw);
    j["timestamp"] = t;
    return j.dump();
}

std::string keyedLine(const Scene& scene, double t, float jaw, const std::string& key = "0") {
    nlohmann::ordered_json j;
    j["timestamp"] = t;
    j["characters"][key] = poseJson(scene, jaw);
    return j.dump();
}

std::string parseError(const std::string& text, const Scene& scene, const std::vector<StreamCharacter>* characters = nullptr) {
    try {
        if (characters) parsePoseStream(text, "poses.jsonl", *characters);
        else parsePoseStream(text, "poses.jsonl", {{0, "", &scene}});
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an InputError";
    return {};
}

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

// Plain and keyed lines, CRLF endings and a missing final newline read alike; each pose takes the
// line's timestamp and keeps its numbers.
TEST(PoseStream, ParsesPlainAndKeyedLines) {
    const Scene scene = oneJointScene();
    const std::string text = plainLine(scene, 0.0, 0.25f) + "\r\n" + keyedLine(scene, 0.125, 0.5f) + "\n" + plainLine(scene, 0.5, 0.75f);
    const PoseStream s = parsePoseStream(text, "poses.jsonl", {{0, "", &scene}});
    ASSERT_EQ(s.entries.size(), 3u);
    EXPECT_TRUE(s.dropped.empty());
    EXPECT_EQ(s.entries[1].line, 2);
    EXPECT_EQ(s.entries[1].timestamp, 0.125);
    ASSERT_EQ(s.entries[1].poses.size(), 1u);
    EXPECT_EQ(s.entries[1].poses[0].timestamp, 0.125);
    EXPECT_EQ(s.entries[0].poses[0].morphWeights[kJaw], 0.25f);
    EXPECT_EQ(s.entries[2].poses[0].morphWeights[kJaw], 0.75f);
    const PoseFrame rest = evaluatePose(scene, PoseDesc{}, "job.json");
    EXPECT_EQ(std::memcmp(&s.entries[2].poses[0].joints[0], &rest.joints[0], sizeof(glm::mat4)), 0);
}

// A keyed line may name a character by index or by name; every character must be posed.
TEST(PoseStream, KeyedLinesNameCharactersByIndexOrName) {
    const Scene scene = oneJointScene();
    const std::vector<StreamCharacter> two{{0, "alice", &scene}, {1, "", &scene}};
    nlohmann::ordered_json j;
    j["timestamp"] = 1.0;
    j["characters"]["1"] = poseJson(scene, 0.5f);
    j["characters"]["alice"] = poseJson(scene, 0.25f);
    const PoseStream s = parsePoseStream(j.dump(), "poses.jsonl", two);
    ASSERT_EQ(s.entries[0].poses.size(), 2u);
    EXPECT_EQ(s.entries[0].poses[0].morphWeights[kJaw], 0.25f);  // in the characters' order
    EXPECT_EQ(s.entries[0].poses[1].morphWeights[kJaw], 0.5f);

    EXPECT_HAS(parseError(keyedLine(scene, 0, 0, "1"), scene), "poses.jsonl:1: /characters/1: names no character of the job (expected \"0\")");
    EXPECT_HAS(parseError(keyedLine(scene, 0, 0, "alice"), scene, &two), "poses.jsonl:1: /characters: missing the pose of character 1");
    j["characters"]["0"] = poseJson(scene, 0.25f);
    EXPECT_HAS(parseError(j.dump(), scene, &two), "/characters/0: character 0 (\"alice\") is also given as /characters/alice");
    // A plain line is the pose of a job's one character.
    EXPECT_HAS(parseError(plainLine(scene, 0, 0), scene, &two),
               "poses.jsonl:1: a line without \"characters\" poses the job's one character; this job has 2");
}

// Every malformed line names the file, its line and the field.
TEST(PoseStream, MalformedLinesNameFileLineAndField) {
    const Scene scene = oneJointScene();
    const std::string good = plainLine(scene, 0.0, 0.0f) + "\n";
    EXPECT_HAS(parseError(good + "{\n", scene), "poses.jsonl:2: malformed JSON");
    EXPECT_HAS(parseError(good + "\n" + plainLine(scene, 1, 0), scene), "poses.jsonl:2: empty line");
    EXPECT_HAS(parseError("", scene), "poses.jsonl: no PoseFrame lines");
    EXPECT_HAS(parseError(good + "[1]\n", scene), "poses.jsonl:2: expected a JSON object at the top level");
    nlohmann::ordered_json j = poseJson(scene, 0);
    EXPECT_HAS(parseError(good + j.dump(), scene), "poses.jsonl:2: missing required key \"timestamp\"");
    j["timestamp"] = "soon";
    EXPECT_HAS(parseError(good + good + j.dump(), scene), "poses.jsonl:3: /timestamp: expected a number, got \"soon\"");
    j["timestamp"] = 2;
    j["joints"][5] = "x";
    EXPECT_HAS(parseError(good + j.dump(), scene), "poses.jsonl:2: /joints/5: expected a number");
    j = poseJson(scene, 0);
    j["timestamp"] = 2;
    j["morphWeights"].erase(0);
    EXPECT_HAS(parseError(good + j.dump(), scene), "poses.jsonl:2: /morphWeights: expected 52 numbers");
    j = poseJson(scene, 0);
    j["timestamp"] = 2;
    j["extra"] = 1;
    EXPECT_HAS(parseError(good + j.dump(), scene), "poses.jsonl:2: /extra: unknown key");
    nlohmann::ordered_json k = nlohmann::ordered_json::parse(keyedLine(scene, 2, 0));
    k["characters"]["0"]["joints"] = nlohmann::ordered_json::array();
    EXPECT_HAS(parseError(good + k.dump(), scene), "poses.jsonl:2: /characters/0/joints: expected 16 numbers");
    k = nlohmann::ordered_json::parse(keyedLine(scene, 2, 0));
    k["characters"]["0"]["timestamp"] = 3;
    EXPECT_HAS(parseError(good + k.dump(), scene), "poses.jsonl:2: /characters/0/timestamp: is 3, not the line's 2");
    k["characters"]["0"]["timestamp"] = 2;  // the line's own: fine
    EXPECT_NO_THROW(parsePoseStream(good + k.dump(), "poses.jsonl", {{0, "", &scene}}));
    k = nlohmann::ordered_json::parse(keyedLine(scene, 2, 0));
    k["character"] = 1;
    EXPECT_HAS(parseError(good + k.dump(), scene), "poses.jsonl:2: /character: unknown key");
    k.erase("character");
    k["characters"] = 4;
    EXPECT_HAS(parseError(good + k.dump(), scene), "poses.jsonl:2: /characters: expected an object");
}

// Lines not after the previous kept line are dropped; checkOrder refuses them or warns.
TEST(PoseStream, OutOfOrderLinesAreDroppedAndReported) {
    const Scene scene = oneJointScene();
    const std::string text = plainLine(scene, 0.0, 0.1f) + "\n" + plainLine(scene, 0.5, 0.2f) + "\n" + plainLine(scene, 0.5, 0.3f) +
                             "\n" + plainLine(scene, 0.25, 0.4f) + "\n" + plainLine(scene, 1.0, 0.5f) + "\n";
    const PoseStream s = parsePoseStream(text, "poses.jsonl", {{0, "", &scene}});
    ASSERT_EQ(s.entries.size(), 3u);
    ASSERT_EQ(s.dropped.size(), 2u);
    EXPECT_EQ(s.dropped[0].line, 3);
    EXPECT_EQ(s.dropped[1].line, 4);
    EXPECT_EQ(s.dropped[1].previousLine, 2);  // compared with the last kept line
    try {
        s.checkOrder(false);
        ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_HAS(e.what(), "poses.jsonl:3: timestamp 0.5 is not after line 2's 0.5");
    }
    const std::vector<std::string> warnings = s.checkOrder(true);
    ASSERT_EQ(warnings.size(), 2u);
    EXPECT_HAS(warnings[1], "poses.jsonl:4: timestamp 0.25 is not after line 2's 0.5: line skipped");
    // The kept pose of time 0.5 is line 2's.
    EXPECT_EQ(s.entries[s.select(0.75, 0.6, true, "t").entry].poses[0].morphWeights[kJaw], 0.2f);
}

std::string selectError(const PoseStream& s, int frame, int step, double fps, bool holdLast) {
    try {
        s.selectFrame(frame, step, fps, holdLast);
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected an InputError for frame " << frame;
    return {};
}

// The latest entry not after the frame's time; an exact timestamp is the frame's own.
TEST(PoseStream, SelectsTheLatestNotAfterTheFrame) {
    const Scene scene = oneJointScene();
    // 1/24 as the double of 1.0 / 24, which frame 1 at 24 fps computes; 0.125 is frame 3's time.
    const std::string text = plainLine(scene, 0.0, 0.0f) + "\n" + plainLine(scene, 1.0 / 24, 1.0f) + "\n" +
                             plainLine(scene, 0.1, 2.0f) + "\n" + plainLine(scene, 0.125, 3.0f) + "\n" +
                             plainLine(scene, 0.2, 4.0f) + "\n";
    const PoseStream s = parsePoseStream(text, "poses.jsonl", {{0, "", &scene}});
    EXPECT_EQ(s.selectFrame(0, 1, 24.0, false).entry, 0u);
    EXPECT_EQ(s.selectFrame(1, 1, 24.0, false).entry, 1u);  // exactly at line 2's timestamp
    EXPECT_EQ(s.selectFrame(3, 1, 24.0, false).entry, 3u);  // 0.1 and 0.125 arrived: the latest, exact
    EXPECT_FALSE(s.selectFrame(3, 1, 24.0, false).held);
    EXPECT_EQ(s.selectFrame(5, 1, 24.0, false).entry, 4u);  // t = 0.208: 0.2, arrived after frame 4's 0.167
    EXPECT_EQ(s.selectFrame(4, 2, 24.0, false).entry, 3u);  // step 2: previous frame 2 (0.083); 0.1, 0.125 arrived
    // Past the last entry the last one is the latest not after, but nothing new arrived.
    EXPECT_HAS(selectError(s, 100, 1, 24.0, false), "no PoseFrame arrived since the previous frame");
    EXPECT_EQ(s.selectFrame(100, 1, 24.0, true).entry, 4u);
}

// Before the first timestamp there is no pose, held or not; a frame to which nothing new
// arrived since the previous frame (STEP before) is a gap: an error, or the last pose held.
TEST(PoseStream, BeforeFirstAndGaps) {
    const Scene scene = oneJointScene();
    const std::string text = plainLine(scene, 0.05, 0.0f) + "\n" + plainLine(scene, 0.1, 1.0f) + "\n" + plainLine(scene, 0.3, 2.0f) + "\n";
    const PoseStream s = parsePoseStream(text, "poses.jsonl", {{0, "", &scene}});
    EXPECT_HAS(selectError(s, 0, 1, 24.0, false),
               "poses.jsonl: frame 0 (t = 0 s): no PoseFrame at or before it (the first, line 1, is at t = 0.05 s");
    EXPECT_HAS(selectError(s, 0, 1, 24.0, true), "no PoseFrame at or before it");
    EXPECT_EQ(s.selectFrame(2, 1, 24.0, false).entry, 0u);  // t = 0.083: line 1 (0.05) arrived after frame 1 (0.042)
    EXPECT_EQ(s.selectFrame(3, 1, 24.0, false).entry, 1u);  // t = 0.125: line 2 (0.1)
    // Frame 4 (0.167): nothing arrived after frame 3 (0.125).
    EXPECT_HAS(selectError(s, 4, 1, 24.0, false),
               "poses.jsonl: frame 4 (t = 0.166667 s): no PoseFrame arrived since the previous frame (t = 0.125 s); the last, line 2, "
               "is at t = 0.1 s (--poses-hold-last holds it)");
    const PoseSelection held = s.selectFrame(4, 1, 24.0, true);
    EXPECT_EQ(held.entry, 1u);
    EXPECT_TRUE(held.held);
    EXPECT_HAS(held.warning, "poses.jsonl:2: frame 4 (t = 0.166667 s): no PoseFrame arrived since the previous frame");
    EXPECT_EQ(s.selectFrame(8, 1, 24.0, false).entry, 2u);  // t = 0.333: line 3 (0.3) arrived after frame 7 (0.292)
    // At 10 fps every frame gets a new pose where 24 fps frames would not; at step 3 too.
    EXPECT_EQ(s.selectFrame(1, 1, 10.0, false).entry, 1u);
    EXPECT_EQ(s.selectFrame(3, 3, 24.0, false).entry, 1u);  // previous is frame 0 (t = 0): both lines arrived since
}

}  // namespace
}  // namespace ohref::ref
