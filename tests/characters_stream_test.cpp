// tests/characters_stream_test.cpp: sequences of jobs of several characters (docs/job.md
// `characters`, "Pose streams"): `render --frames` poses each character from its own clips at
// the frame's time, or from its key of the stream line the frame selects, bit for bit the single
// render of the same job; `ohref pose --character` writes one character's pose (from the stream,
// or evaluated) and the job rendered with those pose files is that frame again; keyed stream
// errors name the character and the line; `check-visibility` and `check-shadows` take such jobs.
#include "ref/frame/pass_inputs.h"
#include "ref/scene/job.h"
#include "tests/support/buffer_file.h"
#include "tests/support/run_ohref.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace ohref::ref {
namespace {

using ohref::testing::bufferBytes;
using ohref::testing::runOhref;
using ref::testing::TempDir;
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
std::string readText(const std::string& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), {}};
}

#define EXPECT_HAS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

// Two humans side by side, as golden/jobs/two_humans.json stands them; POSE0 and POSE1 stand for
// each character's "pose" object.
std::string twoHumans(const std::string& pose0, const std::string& pose1, const std::string& output = R"("output": {"width": 48, "height": 27}, "quality": "low")") {
    return "{" + output + R"(,
  "camera": {"position": [0, 1.6, 1.3], "target": [0.05, 1.52, 0]},
  "characters": [
    {"name": "left", "transform": {"translation": [-0.2, 0, 0], "rotation": [0, 0.1305262, 0, 0.9914449]}, "pose": )" + pose0 + R"(},
    {"transform": {"translation": [0.78, 0.05, -0.25], "rotation": [0, -0.258819, 0, 0.9659258], "scale": 0.9}, "pose": )" + pose1 + R"(}]})";
}

// Every buffer of the frame but posed_vertices is the same in `a` and `b`.
void expectSameFrame(const std::string& a, const std::string& b, const Job& job, const std::string& what) {
    for (const PassDesc& p : framePasses(job))
        for (const std::string& buffer : p.outputs)
            if (buffer != "posed_vertices") {
                EXPECT_EQ(bufferBytes(a, buffer, job), bufferBytes(b, buffer, job)) << what << ": " << buffer;
            }
}

// The PoseFrame `ohref pose` writes for builtin:human with the jaw open `jaw` (a stream's pose).
Json humanPose(TempDir& dir, const std::string& name, float jaw) {
    const std::string job = dir.file(name + ".job.json");
    writeText(job, R"({"pose": {"clips": [], "morphWeights": {"jawOpen": )" + std::to_string(jaw) + "}}}");
    const auto r = runOhref("pose " + job + " -o " + dir.file(name + ".json"));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    Json j = Json::parse(readText(dir.file(name + ".json")));
    j.erase("timestamp");
    return j;
}

std::string keyedLine(double t, const Json& left, const Json& right, const std::string& leftKey = "left",
                      const std::string& rightKey = "1") {
    Json line;
    line["timestamp"] = t;
    line["characters"][leftKey] = left;
    line["characters"][rightKey] = right;
    return line.dump() + "\n";
}

// Frame f of a two-character sequence with clips is the single render of the job at t = f/fps:
// each character's clip sampled at its own pose time (the second one offset), as the
// one-character form does.
TEST(CharactersStream, FramesPoseEveryCharacterFromItsClipsAtTheFrameTime) {
    TempDir dir("ohref_chars_seq");
    const std::string clips0 = R"({"clips": [{"name": "idle", "speed": 3}]})";
    const std::string clips1 = R"({"clips": [{"name": "idle", "speed": 2, "offset": 0.5}], "morphWeights": {"jawOpen": 0.4}})";
    writeText(dir.file("job.json"), twoHumans(clips0, clips1));
    const auto r = runOhref("render " + dir.file("job.json") + " --frames 0:6:3 --fps 10 -o " + dir.file("f.%d.exr") + " --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const Job job = loadJob(dir.file("job.json"));
    for (int f : {0, 6}) {
        char time[64];
        std::snprintf(time, sizeof time, R"("time": %.9g, )", static_cast<double>(static_cast<float>(f / 10.0)));
        const std::string at0 = std::string("{") + time + clips0.substr(1), at1 = std::string("{") + time + clips1.substr(1);
        const std::string single = dir.file("t" + std::to_string(f) + ".json");
        writeText(single, twoHumans(at0, at1));
        ASSERT_EQ(runOhref("render " + single + " -o " + dir.file("s" + std::to_string(f) + ".exr") + " --quiet").exitCode, 0);
        expectSameFrame(dir.file("f." + std::to_string(f) + ".exr"), dir.file("s" + std::to_string(f) + ".exr"), job,
                        "frame " + std::to_string(f));
    }
    // The heads turn: frames 0 and 6 differ.
    EXPECT_NE(bufferBytes(dir.file("f.0.exr"), "final", job), bufferBytes(dir.file("f.6.exr"), "final", job));

    // `ohref pose --character` without --poses: that character's evaluated pose at the job's time
    // (0 here), the same as a one-character job with its pose gives.
    ASSERT_EQ(runOhref("pose " + dir.file("job.json") + " --character 1 -o " + dir.file("p1.json")).exitCode, 0);
    writeText(dir.file("one.json"), "{\"pose\": " + clips1 + "}");
    ASSERT_EQ(runOhref("pose " + dir.file("one.json") + " -o " + dir.file("one_pose.json")).exitCode, 0);
    EXPECT_EQ(Json::parse(readText(dir.file("p1.json"))), Json::parse(readText(dir.file("one_pose.json"))));
    ASSERT_EQ(runOhref("pose " + dir.file("job.json") + " --character left -o " + dir.file("p0.json")).exitCode, 0);
    EXPECT_NE(Json::parse(readText(dir.file("p0.json"))), Json::parse(readText(dir.file("p1.json"))));
}

// With --poses each character takes its key of the selected line: every frame is the single
// render of the job with each character's pose given as a file, and `ohref pose --poses
// --character K` writes exactly those files (the round trip a GPU backend replays).
TEST(CharactersStream, EachCharacterTakesItsKeyOfTheSelectedLine) {
    TempDir dir("ohref_chars_stream");
    const Json a = humanPose(dir, "a", 0.1f), b = humanPose(dir, "b", 0.9f), c = humanPose(dir, "c", 0.5f);
    writeText(dir.file("job.json"), twoHumans(R"({"clips": []})", R"({"clips": [], "morphWeights": {"browInnerUp": 0.7}})"));
    // Line 1 keys character 0 by name and 1 by index; line 2 keys both by index, swapped.
    writeText(dir.file("poses.jsonl"), keyedLine(0.0, a, b) + keyedLine(0.1, c, a, "0", "1"));
    const auto r = runOhref("render " + dir.file("job.json") + " --frames 0:1 --fps 10 --poses " + dir.file("poses.jsonl") + " -o " +
                            dir.file("f.%d.exr") + " --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const Job job = loadJob(dir.file("job.json"));
    for (int f = 0; f < 2; ++f) {
        const std::string fs = std::to_string(f);
        for (const char* k : {"0", "left", "1"}) {  // by index and by name
            const auto p = runOhref("pose " + dir.file("job.json") + " --poses " + dir.file("poses.jsonl") + " --frame " + fs +
                                    " --fps 10 --character " + k + " -o " + dir.file("f" + fs + "_" + k + ".json"));
            ASSERT_EQ(p.exitCode, 0) << p.output;
        }
        EXPECT_EQ(readText(dir.file("f" + fs + "_0.json")), readText(dir.file("f" + fs + "_left.json")));
        Json one = Json::parse(readText(dir.file("f" + fs + "_1.json")));
        EXPECT_EQ(one["timestamp"].get<double>(), f * 0.1);
        one.erase("timestamp");
        // Character 1's key of line f + 1, with its job's browInnerUp on top (FACS weight 2).
        Json expected = f == 0 ? b : a;
        expected["morphWeights"][2] = static_cast<double>(0.7f);
        EXPECT_EQ(one, expected) << "frame " << f << ": character 1's key of line " << f + 1;
        // The job with those pose files: the very frame.
        const std::string single = dir.file("single" + fs + ".json");
        writeText(single, twoHumans(R"({"file": "f)" + fs + R"(_0.json"})",
                                    R"({"file": "f)" + fs + R"(_1.json", "morphWeights": {"browInnerUp": 0.7}})"));
        ASSERT_EQ(runOhref("render " + single + " -o " + dir.file("s" + fs + ".exr") + " --quiet").exitCode, 0);
        expectSameFrame(dir.file("f." + fs + ".exr"), dir.file("s" + fs + ".exr"), job, "frame " + fs);
    }
    EXPECT_NE(bufferBytes(dir.file("f.0.exr"), "final", job), bufferBytes(dir.file("f.1.exr"), "final", job));
}

// A job of several characters: `ohref pose` needs --character; a key naming no character, a line
// missing a character and a plain line are exit 2 naming the character and the line, nothing
// written.
TEST(CharactersStream, KeyedStreamErrorsNameTheCharacterAndLine) {
    TempDir dir("ohref_chars_stream_err");
    const Json a = humanPose(dir, "a", 0.1f);
    writeText(dir.file("job.json"), twoHumans(R"({"clips": []})", R"({"clips": []})"));
    const std::string job = dir.file("job.json"), stream = dir.file("poses.jsonl");
    auto p = runOhref("pose " + job + " -o " + dir.file("p.json"));
    EXPECT_EQ(p.exitCode, 2) << p.output;
    EXPECT_HAS(p.output, "has 2 characters: --character NAME|INDEX picks whose pose to write (0 or left, 1)");
    p = runOhref("pose " + job + " --character right -o " + dir.file("p.json"));
    EXPECT_EQ(p.exitCode, 2) << p.output;
    EXPECT_HAS(p.output, "--character right: names no character of " + job + " (expected 0 or left, 1)");
    EXPECT_FALSE(fs::exists(dir.file("p.json")));

    const std::string render = "render " + job + " --frames 0:1 --fps 10 --poses " + stream + " -o " + dir.file("f.%d.exr");
    Json missing;
    missing["timestamp"] = 0.1;
    missing["characters"]["left"] = a;
    writeText(stream, keyedLine(0.0, a, a) + missing.dump() + "\n");
    auto r = runOhref(render);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, stream + ":2: /characters: missing the pose of character 1 (key \"1\"): every line poses every character");
    writeText(stream, keyedLine(0.0, a, a, "left", "right"));
    r = runOhref(render);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, stream + ":1: /characters/right: names no character of the job (expected \"0\" or \"left\"; \"1\")");
    Json plain = a;
    plain["timestamp"] = 0.0;
    writeText(stream, plain.dump() + "\n");
    r = runOhref(render);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, stream + ":1: a line without \"characters\" poses the job's one character; this job has 2");
    Json bad = Json::parse(keyedLine(0.1, a, a));
    bad["characters"]["1"]["joints"][3] = "x";
    writeText(stream, keyedLine(0.0, a, a) + bad.dump() + "\n");
    p = runOhref("pose " + job + " --poses " + stream + " --frame 0 --fps 10 --character 0 -o " + dir.file("p.json"));
    EXPECT_EQ(p.exitCode, 2) << p.output;
    EXPECT_HAS(p.output, stream + ":2: /characters/1/joints/3: expected a number");
    EXPECT_FALSE(fs::exists(dir.file("p.json")));
    // Without --poses, a character posed by a file has no time to animate: named by its pointer.
    writeText(dir.file("filed.json"), twoHumans(R"({"clips": []})", R"({"file": "a.json"})"));
    r = runOhref("render " + dir.file("filed.json") + " --frames 0:1 -o " + dir.file("g.%d.exr"));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, "--frames: " + dir.file("filed.json") + ": /characters/1/pose/file takes its pose from " + dir.file("a.json"));
    for (const auto& e : fs::directory_iterator(dir.path()))
        EXPECT_NE(e.path().extension(), ".exr") << e.path();
}

// The Embree checks take a job of several characters: each draw's triangles from its own
// character's scene.
TEST(CharactersStream, EmbreeChecksTakeSeveralCharacters) {
    TempDir dir("ohref_chars_checks");
    writeText(dir.file("job.json"), twoHumans(R"({"clips": []})", R"({"time": 0.5})", R"("output": {"width": 320, "height": 180}, "quality": "medium")"));
    const auto v = runOhref("check-visibility " + dir.file("job.json"));
    EXPECT_EQ(v.exitCode, 0) << v.output;
    EXPECT_HAS(v.output, "ohref check-visibility: 2 characters: builtin:human, builtin:human, 320x180");
    EXPECT_HAS(v.output, "ohref check-visibility: pass");
    const auto s = runOhref("check-shadows " + dir.file("job.json"));
    EXPECT_EQ(s.exitCode, 0) << s.output;
    EXPECT_HAS(s.output, "ohref check-shadows: pass");
}

}  // namespace
}  // namespace ohref::ref
