// tests/sequence_test.cpp: `ohref render --frames` (docs/batches.md): every frame is the
// single render of the same job at t = frame/fps bit for bit, --resume renders only what is
// missing, --shard splits the frames disjointly; and the progress line appears on a terminal
// only, never with --quiet or when stderr is a file.
#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "ref/frame/pass_inputs.h"
#include "tests/support/test_temp_dir.h"
#include "tests/support/buffer_file.h"
#include "tests/support/run_ohref.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

namespace ohref::ref {
namespace {

using ohref::testing::runOhref;
using ref::testing::TempDir;
namespace fs = std::filesystem;

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

using ohref::testing::bufferBytes;

constexpr const char* kJob = R"({"output": {"width": 64, "height": 36}, "quality": "medium"})";

TEST(Sequence, EveryFrameIsTheSingleRenderAtItsTime) {
    TempDir dir("ohref_seq");
    writeText(dir.file("job.json"), kJob);
    const auto r = runOhref("render " + dir.file("job.json") + " --frames 0:8:4 --fps 10 -o " + dir.file("f.%03d.exr") + " --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    for (int f : {0, 4, 8}) {
        char name[32];
        std::snprintf(name, sizeof name, "f.%03d.exr", f);
        ASSERT_TRUE(fs::exists(dir.file(name))) << name;
        std::snprintf(name, sizeof name, "f.%03d.png", f);
        ASSERT_TRUE(fs::exists(dir.file(name))) << name;
    }
    EXPECT_FALSE(fs::exists(dir.file("f.002.exr")));
    // Frame 8 at 10 fps: t = 0.8 s (the float of 8/10), as a job of its own.
    char single[160];
    std::snprintf(single, sizeof single, R"({"output": {"width": 64, "height": 36}, "quality": "medium", "pose": {"time": %.9g}})",
                  static_cast<double>(static_cast<float>(8.0 / 10.0)));
    writeText(dir.file("t8.json"), single);
    ASSERT_EQ(runOhref("render " + dir.file("t8.json") + " -o " + dir.file("single.exr") + " --quiet").exitCode, 0);
    const Job job = loadJob(dir.file("job.json"));
    for (const PassDesc& p : framePasses(job))
        for (const std::string& b : p.outputs)
            if (b != "posed_vertices") {
                EXPECT_EQ(bufferBytes(dir.file("f.008.exr"), b, job), bufferBytes(dir.file("single.exr"), b, job)) << b;
            }
    // The head turns: frame 0 and frame 8 differ.
    EXPECT_NE(bufferBytes(dir.file("f.000.exr"), "final", job), bufferBytes(dir.file("f.008.exr"), "final", job));
}

TEST(Sequence, ResumeRendersOnlyWhatIsMissing) {
    TempDir dir("ohref_resume");
    writeText(dir.file("job.json"), kJob);
    const std::string args = "render " + dir.file("job.json") + " --frames 0:2 -o " + dir.file("f.%d.exr");
    ASSERT_EQ(runOhref(args + " --quiet").exitCode, 0);
    const auto before = fs::last_write_time(dir.file("f.0.exr"));
    fs::remove(dir.file("f.1.exr"));  // frame 1 lost its EXR: it must be rendered again
    const auto r = runOhref(args + " --resume");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("rendered 1 frames of 0:2 at 24 fps (2 skipped"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(dir.file("f.1.exr")));
    EXPECT_EQ(fs::last_write_time(dir.file("f.0.exr")), before);
    // No temporaries left behind.
    for (const auto& e : fs::directory_iterator(dir.path())) EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(Sequence, ShardsAreDisjointAndCoverTheFrames) {
    TempDir dir("ohref_shards");
    writeText(dir.file("job.json"), R"({"output": {"width": 32, "height": 18}, "quality": "low"})");
    std::set<std::string> seen;
    for (int i = 0; i < 3; ++i) {
        const fs::path sub = dir.path() / std::to_string(i);
        fs::create_directories(sub);
        const auto r = runOhref("render " + dir.file("job.json") + " --frames 0:6 -o " + (sub / "f.%d.exr").string() + " --shard " +
                                std::to_string(i) + "/3 --quiet");
        ASSERT_EQ(r.exitCode, 0) << r.output;
        for (const auto& e : fs::directory_iterator(sub))
            if (e.path().extension() == ".exr") {
                EXPECT_TRUE(seen.insert(e.path().filename().string()).second) << e.path();
            }
    }
    EXPECT_EQ(seen, (std::set<std::string>{"f.0.exr", "f.1.exr", "f.2.exr", "f.3.exr", "f.4.exr", "f.5.exr", "f.6.exr"}));
    // auto, from a Kubernetes indexed Job's variable.
    const auto r = runOhref("render " + dir.file("job.json") + " --frames 0:6 -o " + dir.file("k.%d.exr") +
                            " --shard auto --shard-count 3 --quiet");
    EXPECT_EQ(r.exitCode, 2) << "no engine variable is set here: " << r.output;
    ASSERT_EQ(::setenv("JOB_COMPLETION_INDEX", "2", 1), 0);
    const auto k = runOhref("render " + dir.file("job.json") + " --frames 0:6 -o " + dir.file("k.%d.exr") + " --shard auto --shard-count 3");
    ::unsetenv("JOB_COMPLETION_INDEX");
    ASSERT_EQ(k.exitCode, 0) << k.output;
    EXPECT_TRUE(fs::exists(dir.file("k.2.exr")) && fs::exists(dir.file("k.5.exr")));
    EXPECT_FALSE(fs::exists(dir.file("k.0.exr")) || fs::exists(dir.file("k.1.exr")));
}

TEST(Sequence, BadSequencesAreExitTwo) {
    TempDir dir("ohref_badseq");
    writeText(dir.file("job.json"), kJob);
    writeText(dir.file("pose.json"), R"({"output": {"width": 32, "height": 18}, "pose": {"file": "p.json"}})");
    const std::string job = dir.file("job.json");
    for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
             {"render " + job + " --frames 5:2 -o " + dir.file("f.%d.exr"), "--frames 5:2: expected A:B"},
             {"render " + job + " --frames 0:2 -o " + dir.file("f.exr"), "needs exactly one %d"},
             {"render " + job + " --frames 0:2 -o " + dir.file("f.%s.exr"), "only %d or %0Nd may follow a %"},
             {"render " + job + " --frames 0:2 --fps 0 -o " + dir.file("f.%d.exr"), "--fps: must be a positive"},
             {"render " + job + " --resume", "--resume: needs --frames"},
         }) {
        const auto r = runOhref(args);
        EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.output;
        EXPECT_NE(r.output.find(says), std::string::npos) << args << "\n" << r.output;
    }
}

TEST(Progress, OnlyOnATerminalAndNeverWithQuiet) {
    TempDir dir("ohref_progress");
    writeText(dir.file("job.json"), R"({"output": {"width": 320, "height": 180}})");
    const std::string render = "render " + dir.file("job.json") + " -o " + dir.file("out.exr");
    EXPECT_EQ(runOhref(render).output.find("ohref: ["), std::string::npos) << "stderr is a file here";
    if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "no `script` to give ohref a terminal";
    // `script` runs ohref on a pseudo-terminal and copies what it shows to its own stdout.
    const auto onTerminal = [&](const std::string& args) {
        const std::string log = dir.file("tty.log");
        const std::string cmd = "script -qec '" + std::string(OHREF_BINARY) + " " + args + "' /dev/null > " + log + " 2>&1";
        EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
        std::ifstream in(log);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const std::string shown = onTerminal(render);
    EXPECT_NE(shown.find("ohref: ["), std::string::npos) << shown;
    EXPECT_NE(shown.find(" %  "), std::string::npos) << shown;
    const std::string quiet = onTerminal(render + " --quiet");
    EXPECT_EQ(quiet.find("ohref: ["), std::string::npos) << quiet;
}

}  // namespace
}  // namespace ohref::ref
