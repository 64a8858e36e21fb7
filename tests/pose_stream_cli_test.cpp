// tests/pose_stream_cli_test.cpp: `ohref render --frames --poses` and `ohref pose --poses`
// (docs/job.md "Pose streams"): each frame renders the line the selection rule picks, bit for bit
// the single render of that PoseFrame; `pose --poses` writes that very PoseFrame; missing poses,
// lines out of order and malformed lines are exit 2 naming the file and line with no output left
// behind, or warnings with --poses-hold-last; shards pick the same poses.
#include "ref/frame/pass_inputs.h"
#include "ref/scene/job.h"
#include "tests/support/buffer_file.h"
#include "tests/support/run_ohref.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

constexpr const char* kJob = R"({"output": {"width": 32, "height": 18}, "quality": "low", "pose": {"clips": []}})";

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
std::string readText(const std::string& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), {}};
}

#define EXPECT_HAS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

// The files (EXR, PNG, temporaries) in `dir` besides the inputs.
std::vector<std::string> outputsIn(const TempDir& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir.path()))
        if (e.path().extension() != ".json" && e.path().extension() != ".jsonl") out.push_back(e.path().filename().string());
    return out;
}

// Three poses of builtin:human written by `ohref pose` (jaw 0.1, 0.5, 0.9), as pose_K.json, and
// the stream line of each at `times`.
struct Stream {
    TempDir& dir;
    std::vector<Json> poses;
    explicit Stream(TempDir& d) : dir(d) {
        writeText(dir.file("job.json"), kJob);
        const float jaws[] = {0.1f, 0.5f, 0.9f};
        for (int k = 0; k < 3; ++k) {
            const std::string job = dir.file("pj" + std::to_string(k) + ".json");
            writeText(job, R"({"pose": {"clips": [], "morphWeights": {"jawOpen": )" + std::to_string(jaws[k]) + "}}}");
            const auto r = runOhref("pose " + job + " -o " + dir.file("pose_" + std::to_string(k) + ".json"));
            EXPECT_EQ(r.exitCode, 0) << r.output;
            poses.push_back(Json::parse(readText(dir.file("pose_" + std::to_string(k) + ".json"))));
        }
    }
    std::string line(int k, double t) const {
        Json j = poses[k];
        j["timestamp"] = t;
        return j.dump() + "\n";
    }
    void write(const std::string& text) const { writeText(dir.file("poses.jsonl"), text); }
    std::string path() const { return dir.file("poses.jsonl"); }
    // A job rendering pose file K as its own.
    std::string singleJob(int k) const {
        const std::string job = dir.file("single" + std::to_string(k) + ".json");
        writeText(job, R"({"output": {"width": 32, "height": 18}, "quality": "low", "pose": {"file": "pose_)" + std::to_string(k) + R"(.json"}})");
        return job;
    }
};

// Frame f at 10 fps uses the latest line not after f/10: frames 0, 1, 2 get lines 1, 2 (exactly at
// 0.1) and 3 (0.15 < 0.2); each frame is the single render of its pose file bit for bit.
TEST(PoseStreamCli, EachFrameRendersTheSelectedLine) {
    TempDir dir("ohref_stream");
    Stream s(dir);
    s.write(s.line(0, 0.0) + s.line(1, 0.1) + s.line(2, 0.15));
    const auto r = runOhref("render " + dir.file("job.json") + " --frames 0:2 --fps 10 --poses " + s.path() + " -o " +
                            dir.file("f.%d.exr") + " --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const Job job = loadJob(dir.file("job.json"));
    for (int f = 0; f < 3; ++f) {
        const std::string single = dir.file("s" + std::to_string(f) + ".exr");
        ASSERT_EQ(runOhref("render " + s.singleJob(f) + " -o " + single + " --quiet").exitCode, 0);
        for (const PassDesc& p : framePasses(job))
            for (const std::string& b : p.outputs)
                if (b != "posed_vertices") {
                    EXPECT_EQ(bufferBytes(dir.file("f." + std::to_string(f) + ".exr"), b, job), bufferBytes(single, b, job))
                        << "frame " << f << " " << b;
                }
    }
    EXPECT_NE(bufferBytes(dir.file("f.0.exr"), "final", job), bufferBytes(dir.file("f.2.exr"), "final", job));

    // `pose --poses --frame N` writes the PoseFrame frame N renders: line 3's for frame 2, its
    // timestamp the line's; rendered as a pose file (what a backend gets), the same bits again.
    const auto p = runOhref("pose " + dir.file("job.json") + " --poses " + s.path() + " --frame 2 --fps 10 -o " + dir.file("out_pose.json"));
    ASSERT_EQ(p.exitCode, 0) << p.output;
    Json written = Json::parse(readText(dir.file("out_pose.json")));
    EXPECT_EQ(written["timestamp"].get<double>(), 0.15);
    Json expected = s.poses[2];
    expected["timestamp"] = 0.15;
    EXPECT_EQ(written, expected);
    writeText(dir.file("replay.json"), R"({"output": {"width": 32, "height": 18}, "quality": "low", "pose": {"file": "out_pose.json"}})");
    ASSERT_EQ(runOhref("render " + dir.file("replay.json") + " -o " + dir.file("replay.exr") + " --quiet").exitCode, 0);
    EXPECT_EQ(bufferBytes(dir.file("replay.exr"), "final", job), bufferBytes(dir.file("f.2.exr"), "final", job));
    EXPECT_EQ(bufferBytes(dir.file("replay.exr"), "hdr_color", job), bufferBytes(dir.file("f.2.exr"), "hdr_color", job));
}

// A frame before the first line, a gap and a line out of order are exit 2 naming the file and
// line, with no file written (every pose is chosen before the first frame renders);
// --poses-hold-last renders, warning with the line.
TEST(PoseStreamCli, MissingPosesAndDisorderFailOrHold) {
    TempDir dir("ohref_stream_err");
    Stream s(dir);
    const std::string render = "render " + dir.file("job.json") + " --fps 10 --poses " + s.path() + " -o " + dir.file("f.%d.exr");

    s.write(s.line(0, 0.05) + s.line(1, 0.1));
    auto r = runOhref(render + " --frames 0:1");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, s.path() + ": frame 0 (t = 0 s): no PoseFrame at or before it (the first, line 1, is at t = 0.05 s");
    r = runOhref(render + " --frames 0:1 --poses-hold-last");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_TRUE(outputsIn(dir).empty()) << outputsIn(dir).front();

    // Frames 1..3: lines at 0.1 and 0.3; frame 2 (t = 0.2) gets nothing new since frame 1.
    s.write(s.line(0, 0.1) + s.line(1, 0.3));
    r = runOhref(render + " --frames 1:3");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, s.path() + ": frame 2 (t = 0.2 s): no PoseFrame arrived since the previous frame (t = 0.1 s); the last, line 1");
    EXPECT_TRUE(outputsIn(dir).empty()) << outputsIn(dir).front();  // not even frame 1
    r = runOhref(render + " --frames 1:3 --poses-hold-last");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_HAS(r.output, "ohref: warning: " + s.path() + ":1: frame 2 (t = 0.2 s): no PoseFrame arrived since the previous frame");
    const Job job = loadJob(dir.file("job.json"));
    EXPECT_EQ(bufferBytes(dir.file("f.1.exr"), "final", job), bufferBytes(dir.file("f.2.exr"), "final", job));  // held
    EXPECT_NE(bufferBytes(dir.file("f.2.exr"), "final", job), bufferBytes(dir.file("f.3.exr"), "final", job));
    // With STEP 2 frame 3's previous frame is 1: line 2 arrived since, no gap.
    for (const std::string& f : outputsIn(dir)) fs::remove(dir.file(f));
    EXPECT_EQ(runOhref(render + " --frames 1:3:2 --quiet").exitCode, 0);

    // Line 3 (0.05) is not after line 2 (0.3).
    for (const std::string& f : outputsIn(dir)) fs::remove(dir.file(f));
    s.write(s.line(0, 0.0) + s.line(1, 0.3) + s.line(2, 0.05));
    r = runOhref(render + " --frames 0:0");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, s.path() + ":3: timestamp 0.05 is not after line 2's 0.3");
    EXPECT_TRUE(outputsIn(dir).empty()) << outputsIn(dir).front();
    r = runOhref(render + " --frames 0:0 --poses-hold-last");
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_HAS(r.output, "ohref: warning: " + s.path() + ":3: timestamp 0.05 is not after line 2's 0.3: line skipped");

    // `pose --poses` applies the same rule and writes nothing on error.
    s.write(s.line(0, 0.1) + s.line(1, 0.3));
    r = runOhref("pose " + dir.file("job.json") + " --poses " + s.path() + " --frame 2 --fps 10 -o " + dir.file("p.json"));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, "frame 2 (t = 0.2 s): no PoseFrame arrived since the previous frame");
    EXPECT_FALSE(fs::exists(dir.file("p.json")));
    r = runOhref("pose " + dir.file("job.json") + " --poses " + s.path() + " --frame 2 --fps 10 --poses-hold-last -o " + dir.file("p.json"));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_EQ(Json::parse(readText(dir.file("p.json")))["timestamp"].get<double>(), 0.1);
}

// Malformed lines and misused options: exit 2 naming the file, the line and the field.
TEST(PoseStreamCli, MalformedLinesAndOptions) {
    TempDir dir("ohref_stream_bad");
    Stream s(dir);
    const std::string render = "render " + dir.file("job.json") + " --poses " + s.path() + " -o " + dir.file("f.%d.exr");
    Json bad = s.poses[0];
    bad["timestamp"] = 0.5;
    bad["morphWeights"][3] = "wide";
    s.write(s.line(0, 0.0) + bad.dump() + "\n");
    auto r = runOhref(render + " --frames 0:0");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, s.path() + ":2: /morphWeights/3: expected a number, got \"wide\"");
    s.write(s.line(0, 0.0) + "{\"timestamp\": 1, \"characters\": {\"1\": {}}}\n");
    r = runOhref(render + " --frames 0:0");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, s.path() + ":2: /characters/1: names no character of the job (expected \"0\")");
    EXPECT_TRUE(outputsIn(dir).empty()) << outputsIn(dir).front();

    r = runOhref("render " + dir.file("job.json") + " --poses " + s.path() + " -o " + dir.file("x.exr"));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, "--poses " + s.path() + ": needs --frames");
    r = runOhref("render " + dir.file("job.json") + " --frames 0:0 --poses " + dir.file("absent.jsonl") + " -o " + dir.file("f.%d.exr"));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, dir.file("absent.jsonl") + ": cannot read");
    r = runOhref("render " + dir.file("job.json") + " --frames 0:0 --poses-hold-last -o " + dir.file("f.%d.exr"));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, "--poses-hold-last: needs --poses");
    r = runOhref("pose " + dir.file("job.json") + " --poses " + s.path() + " -o " + dir.file("p.json"));
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_HAS(r.output, "needs --frame N");
    EXPECT_TRUE(outputsIn(dir).empty()) << outputsIn(dir).front();
}

// Shards and --resume pick each frame's pose as one run does: frame 1 of shard 1/2 is frame 1 of
// the whole run, and --resume of a held stream renders what is missing.
TEST(PoseStreamCli, ShardsAndResumePickTheSamePoses) {
    TempDir dir("ohref_stream_shard");
    Stream s(dir);
    s.write(s.line(0, 0.0) + s.line(1, 0.1) + s.line(2, 0.2));
    const std::string render = "render " + dir.file("job.json") + " --fps 10 --frames 0:2 --poses " + s.path() + " --quiet";
    ASSERT_EQ(runOhref(render + " -o " + dir.file("all.%d.exr")).exitCode, 0);
    ASSERT_EQ(runOhref(render + " -o " + dir.file("sh.%d.exr") + " --shard 1/2").exitCode, 0);
    EXPECT_FALSE(fs::exists(dir.file("sh.0.exr")));
    const Job job = loadJob(dir.file("job.json"));
    EXPECT_EQ(bufferBytes(dir.file("sh.1.exr"), "final", job), bufferBytes(dir.file("all.1.exr"), "final", job));
    const auto r = runOhref("render " + dir.file("job.json") + " --fps 10 --frames 0:2 --poses " + s.path() + " -o " + dir.file("sh.%d.exr") + " --resume");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_HAS(r.output, "rendered 2 frames of 0:2 at 10 fps (1 skipped");
    EXPECT_EQ(bufferBytes(dir.file("sh.2.exr"), "final", job), bufferBytes(dir.file("all.2.exr"), "final", job));
}

}  // namespace
}  // namespace ohref::ref
