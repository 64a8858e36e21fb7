// tests/input_safety_test.cpp: bad input through the `ohref` binary (docs/robustness.md
// "Inputs"): every input that is not a regular file within its limit, and every value whose
// derived terms overflow, ends in exit 2 with a message naming the file and the field, and
// nothing is written. FIFOs are made in this process's own folder; no test waits on one (a
// FIFO that were opened for reading would block the run, which the test would then not end).
#include "tests/support/run_ohref.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace ohref {
namespace {

namespace fs = std::filesystem;

using testing::RunResult;
using testing::runOhref;

fs::path freshDir(const std::string& name) { return ref::testing::processTestDir("ohref_inputs_" + name); }

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

bool has(const RunResult& r, const std::string& part) { return r.output.find(part) != std::string::npos; }

// Renders `job` at 16x9 into `dir`; returns the result (the EXR is dir/out.exr).
RunResult renderJob(const fs::path& dir, const std::string& jobText, const std::string& extra = "") {
    writeText(dir / "job.json", jobText);
    return runOhref("render " + (dir / "job.json").string() + " --width 16 --height 9 --quality low --quiet -o " +
                    (dir / "out.exr").string() + " " + extra);
}

TEST(InputSafety, InputsThatAreNotRegularFilesAreExit2NamingTheJobAndTheField) {
    const fs::path dir = freshDir("special");
    ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
    const std::string job = (dir / "job.json").string(), fifo = (dir / "fifo").string();
    for (const auto& [text, says] : std::vector<std::pair<std::string, std::string>>{
             {R"({"environment": "fifo"})", job + ": /environment: " + fifo + ": cannot read: not a regular file (a FIFO)"},
             {R"({"scene": "/dev/zero"})", job + ": /scene: /dev/zero: cannot read: not a regular file (a character device)"},
             {R"({"pose": {"file": "/dev/zero"}})", job + ": /pose/file: /dev/zero: cannot read: not a regular file (a character device)"},
         }) {
        const RunResult r = renderJob(dir, text);
        EXPECT_EQ(r.exitCode, 2) << text << "\n" << r.output;
        EXPECT_TRUE(has(r, says)) << text << "\n" << r.output;
        EXPECT_FALSE(fs::exists(dir / "out.exr")) << text;
    }
    // The job file itself.
    const RunResult r = runOhref("render " + fifo + " --quiet -o " + (dir / "out.exr").string());
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_TRUE(has(r, fifo + ": cannot read: not a regular file (a FIFO)")) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out.exr"));
}

// 80 000 levels of nesting overflowed the stack (exit 139) while the message quoted the value: a
// job, a value inside a job and a pose file are refused at 64 levels, naming the place.
TEST(InputSafety, DeeplyNestedJsonIsExit2NamingThePlace) {
    const fs::path dir = freshDir("deep");
    const std::string deep = std::string(80000, '[') + std::string(80000, ']');
    writeText(dir / "j.json", deep);
    RunResult r = runOhref("passes " + (dir / "j.json").string());
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_TRUE(has(r, (dir / "j.json").string() + ": JSON nested deeper than 64 levels at line 1, column 65 (byte 65)")) << r.output;
    r = renderJob(dir, "{\"camera\": {\"fovY\": " + deep + "}}");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_TRUE(has(r, "JSON nested deeper than 64 levels")) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out.exr"));
    writeText(dir / "pose.json", "{\"weights\": " + deep + "}");
    r = renderJob(dir, R"({"pose": {"file": "pose.json"}})");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_TRUE(has(r, (dir / "pose.json").string() + ": JSON nested deeper than 64 levels")) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out.exr"));
}

TEST(InputSafety, AGltfWhoseBufferUriIsAFifoOrAFolderIsExit2NamingTheUri) {
    const fs::path dir = freshDir("gltf");
    ASSERT_EQ(::mkfifo((dir / "fifo.bin").c_str(), 0600), 0);
    fs::create_directories(dir / "subdir");
    for (const auto& [uri, says] : std::vector<std::pair<std::string, std::string>>{
             {"fifo.bin", "not a regular file (a FIFO)"},
             {".", "not a regular file (a directory)"},
             {"subdir", "not a regular file (a directory)"},
             {"%ZZ", "has a bad percent escape"},
         }) {
        writeText(dir / "a.gltf", R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 12, "uri": ")" + uri + R"("}]})");
        const RunResult r = renderJob(dir, R"({"scene": "a.gltf"})");
        EXPECT_EQ(r.exitCode, 2) << uri << "\n" << r.output;
        EXPECT_TRUE(has(r, (dir / "a.gltf").string() + ": /buffers/0/uri: ")) << uri << "\n" << r.output;
        EXPECT_TRUE(has(r, says)) << uri << "\n" << r.output;
    }
}

TEST(InputSafety, DiffAndPassInputsThatAreNotRegularFilesAreExit2) {
    const fs::path dir = freshDir("diff");
    ASSERT_EQ(::mkfifo((dir / "fifo.exr").c_str(), 0600), 0);
    const std::string a = (dir / "a.exr").string();
    ASSERT_EQ(runOhref("render --width 16 --height 9 --quality low --quiet -o " + a).exitCode, 0);
    const RunResult null = runOhref("diff " + a + " /dev/null");
    EXPECT_EQ(null.exitCode, 2) << null.output;
    EXPECT_TRUE(has(null, "/dev/null: cannot read: not a regular file (a character device)")) << null.output;
    const RunResult fifo = runOhref("diff " + (dir / "fifo.exr").string() + " " + a);
    EXPECT_EQ(fifo.exitCode, 2) << fifo.output;
    EXPECT_TRUE(has(fifo, "fifo.exr: cannot read: not a regular file (a FIFO)")) << fifo.output;
    const RunResult from = runOhref("render --width 16 --height 9 --quality low --quiet --from tonemap --inputs " +
                                    (dir / "fifo.exr").string() + " -o " + (dir / "b.exr").string());
    EXPECT_EQ(from.exitCode, 2) << from.output;
    EXPECT_TRUE(has(from, "fifo.exr: cannot read: not a regular file (a FIFO)")) << from.output;
    EXPECT_FALSE(fs::exists(dir / "b.exr"));
}

TEST(InputSafety, NonFiniteDerivedValuesAreExit2NamingTheField) {
    const fs::path dir = freshDir("derived");
    const std::string job = (dir / "job.json").string();
    for (const auto& [text, says] : std::vector<std::pair<std::string, std::string>>{
             {R"({"pose": {"clips": [{"name": "#0", "weight": 3e38}, {"name": "#0", "weight": 3e38}]}})",
              job + ": /pose/clips/1/weight: the clip weights sum to inf"},
             {R"({"pose": {"time": 1e30, "clips": [{"name": "#0", "speed": 3e38}]}})", job + ": /pose/clips/0/speed: "},
             {R"({"camera": {"near": 1e-30}})", job + ": /camera/near: 1e-30 is below the smallest near plane"},
             {std::string("{}\0garbage", 10), job + ": "},
         }) {
        const RunResult r = renderJob(dir, text);
        EXPECT_EQ(r.exitCode, 2) << text << "\n" << r.output;
        EXPECT_TRUE(has(r, says)) << text << "\n" << r.output;
        EXPECT_FALSE(fs::exists(dir / "out.exr")) << text;
    }
    const RunResult fps = runOhref("render --frames 0:1 --fps 1e-45 --width 16 --height 9 --quality low --quiet -o " +
                                   (dir / "f%d.exr").string());
    EXPECT_EQ(fps.exitCode, 2) << fps.output;
    EXPECT_TRUE(has(fps, "--fps 1e-45: frame 1 is at t = frame / fps = inf s")) << fps.output;
    EXPECT_FALSE(fs::exists(dir / "f0.exr"));
}

// An environment whose header claims an absurd size is refused from the header, naming the field.
TEST(InputSafety, AnEnvironmentOfAbsurdSizeIsExit2NamingTheField) {
    const fs::path dir = freshDir("environment");
    writeText(dir / "huge.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n" + std::string(64, '\x80'));
    const RunResult r = renderJob(dir, R"({"environment": "huge.hdr"})");
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_TRUE(has(r, (dir / "job.json").string() + ": /environment: " + (dir / "huge.hdr").string() +
                           ": 100000x100000 texels, above the limit of 16384 a side")) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out.exr"));
}

TEST(InputSafety, MaxMemoryOutOfRangeIsAUsageError) {
    const fs::path dir = freshDir("memory");
    for (const std::string size : {"18446744073709551615", "17179869184G", "99999999999999999999G"}) {
        const RunResult r = runOhref("render --width 16 --height 9 --quiet --max-memory " + size + " -o " + (dir / "out.exr").string());
        EXPECT_EQ(r.exitCode, 2) << size << "\n" << r.output;
        EXPECT_TRUE(has(r, "--max-memory " + size + ": out of range")) << r.output;
        EXPECT_FALSE(fs::exists(dir / "out.exr"));
    }
}

// A shard of a huge frame range holds only its own frames (the whole list is never built).
TEST(InputSafety, AShardOfAHugeFrameRangeRendersOnlyItsFrames) {
    const fs::path dir = freshDir("shard");
    const RunResult r = runOhref("render --frames 0:2000000000 --shard 1/2000000000 --width 16 --height 9 --quality low -o " +
                                 (dir / "f%d.exr").string());
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(has(r, "rendered 1 frames of 0:2000000000 shard 1/2000000000")) << r.output;
    EXPECT_TRUE(fs::exists(dir / "f1.exr"));
}

// A frame that draws nothing is not an error, but it is said.
TEST(InputSafety, AFrameThatDrawsNoTriangleWarns) {
    const fs::path dir = freshDir("empty");
    writeText(dir / "job.json", R"({"camera": {"position": [0, 1.6, 0.75], "target": [0, 1.6, 10]}})");
    const RunResult r = runOhref("render " + (dir / "job.json").string() + " --width 16 --height 9 --quality low -o " +
                                 (dir / "out.exr").string());
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(has(r, "ohref: warning: " + (dir / "job.json").string() + ": the frame drew no triangle")) << r.output;
    const RunResult drawn = runOhref("render --width 16 --height 9 --quality low -o " + (dir / "out.exr").string());
    EXPECT_EQ(drawn.exitCode, 0) << drawn.output;
    EXPECT_FALSE(has(drawn, "drew no triangle")) << drawn.output;
}

}  // namespace
}  // namespace ohref
