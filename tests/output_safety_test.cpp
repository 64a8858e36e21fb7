// tests/output_safety_test.cpp: no output is ever lost, clobbered or half-written
// (docs/robustness.md "Outputs", docs/cli.md "Outputs"), through the `ohref` binary: a full disk
// or a file-size limit is exit 2 naming the file, with the old file intact and no temporary
// (also in a sequence, whose --resume then renders what is missing); a device, FIFO, folder or
// dangling link as an output is refused before rendering; a symbolic link is written through;
// two outputs naming one file, or an output naming an input, are refused before rendering; an
// output that cannot be created (a name the temporary's suffix pushes past the limit, a folder
// that is a file, a read-only folder) fails before rendering, for every command that writes.
//
// "Before rendering" is tested by order, not by time: the job names a scene that does not exist,
// so an error about the output proves the output was checked before the scene was loaded.
#include "ref/io/output.h"
#include "tests/support/run_ohref.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ohref {
namespace {

namespace fs = std::filesystem;
using ref::testing::TempDir;
using testing::readText;
using testing::RunLimits;
using testing::RunResult;
using testing::runOhrefLimited;

using Args = std::vector<std::string>;

void writeText(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

Args concat(Args a, const Args& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// Every ".tmp-" entry under the folder, at any depth.
std::vector<std::string> temporaries(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (contains(e.path().filename().string(), ".tmp-")) out.push_back(e.path().string());
    return out;
}

std::uintmax_t sizeOf(const std::string& path) { return fs::file_size(path); }

// A job whose scene does not exist: a command that reports its output instead has checked the
// output before loading the scene (and so before rendering anything).
std::string missingSceneJob(const TempDir& dir) {
    const std::string job = dir.file("missing_scene.json");
    writeText(job, R"({"scene": "missing_scene.glb"})");
    return job;
}

const Args kSmall = {"--width", "64", "--height", "36", "--quiet"};

// The EXR, the PNG and the passes sheet each past a file-size limit (EFBIG, what ENOSPC is on a
// full disk): exit 2 naming that file and the problem, its old content intact, the files written
// before it complete, no temporary. The limits sit between the measured sizes of the files, so
// that exactly the one wanted fails (the EXR is made small with --aov triangle_id).
TEST(OutputSafety, EachOutputPastAFileSizeLimitIsExitTwoAndKeepsTheOldFile) {
    TempDir dir("ohref_fsize");
    const Args render = {"render", "--width", "320", "--height", "180", "--quiet", "--aov", "triangle_id"};
    const RunResult measured = runOhrefLimited(concat(render, {"-o", dir.file("m.exr"), "--passes-sheet", dir.file("m_sheet.png")}));
    ASSERT_EQ(measured.exitCode, 0) << measured.output;
    const std::uintmax_t exr = sizeOf(dir.file("m.exr")), png = sizeOf(dir.file("m.png")), sheet = sizeOf(dir.file("m_sheet.png"));
    ASSERT_LT(png, sheet);
    ASSERT_LT(exr, sheet);

    const std::string outExr = dir.file("r.exr"), outPng = dir.file("r.png"), outSheet = dir.file("s.png");
    const Args outputs = {"-o", outExr, "--png", outPng, "--passes-sheet", outSheet};
    struct Case {
        std::string failing;
        std::uintmax_t limit;
    };
    std::vector<Case> cases = {{outExr, exr / 2}, {outSheet, (std::max(exr, png) + sheet) / 2}};
    if (exr < png) cases.push_back({outPng, (exr + png) / 2});
    for (const Case& c : cases) {
        for (const std::string& path : {outExr, outPng, outSheet}) writeText(path, "old");
        const RunResult r = runOhrefLimited(concat(render, outputs), {static_cast<long long>(c.limit)});
        EXPECT_EQ(r.exitCode, 2) << c.failing << ": " << r.output;
        EXPECT_TRUE(contains(r.output, "ohref: " + c.failing + ": cannot write: File too large")) << r.output;
        EXPECT_EQ(readText(c.failing), "old") << c.failing;
        // The files written before the failing one are whole; those after it were not touched.
        for (const std::string& path : {outExr, outPng, outSheet})
            if (readText(path) != "old") {
                EXPECT_EQ(ref::outputDefect(path), "") << path;
            }
        EXPECT_EQ(temporaries(dir.path()), std::vector<std::string>{}) << c.failing;
    }
}

// ohref ignores SIGXFSZ itself: under `ulimit -f` with the signal's default action (a shell's), a
// write past the limit is exit 2, not death by the signal.
TEST(OutputSafety, SigxfszDoesNotKillOhref) {
    TempDir dir("ohref_sigxfsz");
    const RunResult r = runOhrefLimited(concat({"render", "-o", dir.file("r.exr")}, kSmall), {16384, false});
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_TRUE(contains(r.output, dir.file("r.exr") + ": cannot write: File too large")) << r.output;
    EXPECT_EQ(dir.entries(), std::vector<std::string>{});
}

// A sequence that hits the limit stops with exit 2 and leaves no partial file; --resume counts a
// frame as done only when its EXR and PNG exist and are complete, so it renders the frame whose
// PNG failed, and again a frame whose PNG another program truncated (with a warning).
TEST(OutputSafety, ASequencePastAFileSizeLimitStopsAndResumeRendersWhatIsMissing) {
    TempDir dir("ohref_fsize_seq");
    const Args render = {"render", "--width", "320", "--height", "180", "--quiet", "--aov", "triangle_id"};
    const Args seq = concat(render, {"--frames", "0:2"});
    const RunResult measured = runOhrefLimited(concat(render, {"--frames", "0:0", "-o", dir.file("m.%04d.exr")}));
    ASSERT_EQ(measured.exitCode, 0) << measured.output;
    const std::uintmax_t exr = sizeOf(dir.file("m.0000.exr")), png = sizeOf(dir.file("m.0000.png"));
    fs::remove(dir.file("m.0000.exr"));
    fs::remove(dir.file("m.0000.png"));

    const Args out = {"-o", dir.file("f.%04d.exr")};
    const RunResult limited = runOhrefLimited(concat(seq, out), {static_cast<long long>(exr < png ? (exr + png) / 2 : exr / 2)});
    EXPECT_EQ(limited.exitCode, 2) << limited.output;
    EXPECT_TRUE(contains(limited.output, "cannot write: File too large")) << limited.output;
    EXPECT_FALSE(fs::exists(dir.file("f.0000.png")));
    EXPECT_EQ(temporaries(dir.path()), std::vector<std::string>{});

    const RunResult resumed = runOhrefLimited(concat(concat(seq, out), {"--resume"}));
    ASSERT_EQ(resumed.exitCode, 0) << resumed.output;
    for (int f = 0; f <= 2; ++f)
        for (const char* ext : {"exr", "png"}) {
            const std::string path = dir.file("f.000" + std::to_string(f) + "." + ext);
            EXPECT_EQ(ref::outputDefect(path), "") << path;
        }

    // Another program's truncated PNG is not a finished frame.
    const std::string frame1 = readText(dir.file("f.0001.png"));
    writeText(dir.file("f.0001.png"), frame1.substr(0, frame1.size() / 2));
    const RunResult again = runOhrefLimited(concat(seq, {"-o", dir.file("f.%04d.exr"), "--resume"}));
    ASSERT_EQ(again.exitCode, 0) << again.output;
    EXPECT_TRUE(contains(again.output, "warning: frame 1: " + dir.file("f.0001.png") + " is incomplete")) << again.output;
    EXPECT_EQ(readText(dir.file("f.0001.png")), frame1);
    EXPECT_EQ(temporaries(dir.path()), std::vector<std::string>{});
}

// A 16 KiB tmpfs, the full disk itself (needs root and the right to mount; CI runs as root):
// the PNG, the passes sheet and a sequence's files are exit 2 with "No space left on device".
TEST(OutputSafety, ASmallTmpfsIsExitTwoNamingTheFile) {
    if (::geteuid() != 0) GTEST_SKIP() << "not root: mounting a 16 KiB tmpfs needs root (the file-size limit tests cover the same writes)";
    TempDir dir("ohref_tmpfs");
    const std::string small = dir.file("small");
    fs::create_directory(small);
    if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=16k") != 0)
        GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << "); the file-size limit tests cover the same writes";
    struct Unmount {
        std::string path;
        ~Unmount() { ::umount2(path.c_str(), MNT_DETACH); }
    } unmount{small};
    const Args render = {"render", "--width", "320", "--height", "180", "--quiet", "-o", dir.file("r.exr")};
    const std::vector<std::pair<Args, std::string>> cases = {
        {concat(render, {"--png", small + "/o.png"}), small + "/o.png"},
        {concat(render, {"--passes-sheet", small + "/s.png"}), small + "/s.png"},
        {{"render", "--width", "320", "--height", "180", "--quiet", "--frames", "0:1", "-o", small + "/f.%04d.exr"}, small + "/f.0000.exr"},
    };
    for (const auto& [args, failing] : cases) {
        const RunResult r = runOhrefLimited(args);
        EXPECT_EQ(r.exitCode, 2) << r.output;
        EXPECT_TRUE(contains(r.output, "ohref: " + failing + ": cannot write: No space left on device")) << r.output;
        EXPECT_TRUE(fs::is_empty(small)) << failing;
    }
    EXPECT_EQ(temporaries(dir.path()), std::vector<std::string>{});
}

// A FIFO, a link to a FIFO, a dangling link and a folder as any output of any command: exit 2
// before the scene is loaded, naming the path and what it is; nothing is replaced.
TEST(OutputSafety, FifosFoldersAndDanglingLinksAreRefusedBeforeRendering) {
    TempDir dir("ohref_special");
    const std::string job = missingSceneJob(dir);
    ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0644), 0);
    ASSERT_EQ(::mkfifo(dir.file("q0").c_str(), 0644), 0);
    ASSERT_EQ(::mkfifo(dir.file("fifo.json").c_str(), 0644), 0);
    fs::create_symlink("fifo", dir.file("to_fifo"));
    fs::create_symlink("nowhere", dir.file("dangling"));
    fs::create_directory(dir.path() / "folder");
    writeText(dir.file("test.png"), "not read: the outputs are checked first");
    const std::vector<std::pair<std::string, std::string>> specials = {
        {dir.file("fifo"), "is a FIFO; outputs replace only regular files"},
        {dir.file("to_fifo"), "is a symbolic link to " + dir.file("fifo") + ", which is a FIFO"},
        {dir.file("dangling"), "is a symbolic link to " + dir.file("nowhere") + ", which does not exist"},
        {dir.file("folder"), "is a folder; outputs replace only regular files"},
    };
    // Each kind of path as render's EXR; the FIFO (and the link to it) as every other output.
    std::vector<std::pair<Args, std::pair<std::string, std::string>>> cases;
    for (const auto& special : specials) cases.push_back({concat({"render", job, "-o", special.first}, kSmall), special});
    for (const auto& special : {specials[0], specials[1]}) {
        const std::string& path = special.first;
        for (const Args& args : std::vector<Args>{concat({"render", job, "--png", path}, kSmall),
                                                  concat({"render", job, "--passes-sheet", path}, kSmall),
                                                  concat({"pass", "skinning", job, "-o", path}, kSmall),
                                                  {"pose", "-o", path},
                                                  {"diff", dir.file("test.png"), dir.file("test.png"), "--heatmap", path},
                                                  {"diff", dir.file("test.png"), dir.file("test.png"), "--json", path}})
            cases.push_back({args, special});
    }
    for (const auto& [args, special] : cases) {
        const RunResult r = runOhrefLimited(args);
        EXPECT_EQ(r.exitCode, 2) << args[0] << " " << special.first << ": " << r.output;
        EXPECT_TRUE(contains(r.output, "ohref: " + special.first + ": cannot write: " + special.second)) << args[0] << ": " << r.output;
    }
    const RunResult seq = runOhrefLimited(concat({"render", job, "--frames", "0:1", "-o", dir.file("q%d")}, kSmall));
    EXPECT_EQ(seq.exitCode, 2) << seq.output;
    EXPECT_TRUE(contains(seq.output, dir.file("q0") + ": cannot write: is a FIFO")) << seq.output;
    const RunResult golden = runOhrefLimited({"golden", "check", "--golden", dir.file("no_golden"), "--report", dir.file("fifo.json")});
    EXPECT_EQ(golden.exitCode, 2) << golden.output;
    EXPECT_TRUE(contains(golden.output, dir.file("fifo.json") + ": cannot write: is a FIFO")) << golden.output;

    struct stat st {};
    ASSERT_EQ(::lstat(dir.file("fifo").c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
    EXPECT_TRUE(fs::is_empty(dir.path() / "folder"));
    EXPECT_FALSE(fs::exists(dir.file("nowhere")));
    EXPECT_EQ(temporaries(dir.path()), std::vector<std::string>{});
}

// An output that is a symbolic link to a regular file is written through: the target is
// replaced (its temporary beside it), the link stays.
TEST(OutputSafety, ASymbolicLinkIsWrittenThroughToItsTarget) {
    TempDir dir("ohref_link");
    fs::create_directory(dir.path() / "data");
    writeText(dir.file("data/frame.exr"), "old");
    fs::create_symlink("data/frame.exr", dir.file("out.exr"));
    const RunResult r = runOhrefLimited(concat({"render", "-o", dir.file("out.exr")}, kSmall));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(fs::is_symlink(dir.file("out.exr")));
    EXPECT_EQ(fs::read_symlink(dir.file("out.exr")), fs::path("data/frame.exr"));
    EXPECT_EQ(ref::readExrHeader(dir.file("data/frame.exr")).width, 64);
    EXPECT_EQ(ref::outputDefect(dir.file("data/frame.exr")), "");
    EXPECT_EQ(temporaries(dir.path()), std::vector<std::string>{});
}

// Two outputs of one command that are one file (the same name, "sub/..", a link and its target,
// a hard link, two frame patterns that meet), or an output that is an input: exit 2 before
// rendering, naming both options; no file is written.
TEST(OutputSafety, TwoOutputsThatAreOneFileAreRefusedBeforeRendering) {
    TempDir dir("ohref_same");
    const std::string job = missingSceneJob(dir);
    fs::create_directory(dir.path() / "sub");
    writeText(dir.file("a.png"), "old");
    writeText(dir.file("capture.exr"), "old");
    fs::create_symlink("a.png", dir.file("link.png"));
    fs::create_hard_link(dir.file("a.png"), dir.file("hard.png"));
    const std::string same = dir.file("same.exr");
    const std::vector<std::pair<Args, std::string>> cases = {
        {{"render", job, "-o", same, "--png", same}, "-o " + same + " and --png " + same + " are the same file"},
        {{"render", job, "-o", same, "--passes-sheet", same}, "-o " + same + " and --passes-sheet " + same + " are the same file"},
        {{"render", job, "-o", dir.file("x.exr"), "--png", dir.file("a.png"), "--passes-sheet", dir.file("sub/../a.png")},
         "--png " + dir.file("a.png") + " and --passes-sheet " + dir.file("sub/../a.png") + " are the same file"},
        {{"render", job, "-o", dir.file("x.exr"), "--png", dir.file("link.png"), "--passes-sheet", dir.file("a.png")},
         "--png " + dir.file("link.png") + " and --passes-sheet " + dir.file("a.png") + " are the same file"},
        {{"render", job, "-o", dir.file("x.exr"), "--png", dir.file("hard.png"), "--passes-sheet", dir.file("a.png")},
         "--png " + dir.file("hard.png") + " and --passes-sheet " + dir.file("a.png") + " are the same file"},
        {{"render", job, "--frames", "0:2", "-o", dir.file("s%d.exr"), "--png", dir.file("s%d.exr")},
         "-o (frame 0) " + dir.file("s0.exr") + " and --png (frame 0) " + dir.file("s0.exr") + " are the same file"},
        {{"render", job, "--frames", "0:12", "-o", dir.file("a%d.exr"), "--png", dir.file("a1%d.exr")},
         "--png (frame 0) " + dir.file("a10.exr") + " and -o (frame 10) " + dir.file("a10.exr") + " are the same file"},
        {{"render", "--from", "sss", "--inputs", dir.file("capture.exr"), "-o", dir.file("capture.exr")},
         "-o " + dir.file("capture.exr") + ": is the same file as the input --inputs " + dir.file("capture.exr")},
        {{"diff", dir.file("a.png"), dir.file("b.png"), "--heatmap", dir.file("h.png"), "--json", dir.file("h.png")},
         "--heatmap " + dir.file("h.png") + " and --json " + dir.file("h.png") + " are the same file"},
        {{"diff", dir.file("link.png"), dir.file("b.png"), "--heatmap", dir.file("a.png")},
         "--heatmap " + dir.file("a.png") + ": is the same file as the input test " + dir.file("link.png")},
    };
    const std::vector<std::string> before = dir.entries();
    for (const auto& [args, message] : cases) {
        const RunResult r = runOhrefLimited(args);
        EXPECT_EQ(r.exitCode, 2) << r.output;
        EXPECT_TRUE(contains(r.output, "ohref: " + message)) << r.output;
    }
    EXPECT_EQ(dir.entries(), before);
    EXPECT_EQ(readText(dir.file("a.png")), "old");
    EXPECT_EQ(readText(dir.file("capture.exr")), "old");
}

// An output that cannot be created fails before rendering, for every command that writes: a
// name that fits but not with the temporary's ".tmp-<pid>" suffix, and a folder that is a file.
TEST(OutputSafety, UncreatableOutputsFailBeforeRendering) {
    TempDir dir("ohref_uncreatable");
    const std::string job = missingSceneJob(dir);
    writeText(dir.file("plain"), "a file, not a folder");
    writeText(dir.file("test.png"), "not read: the outputs are checked first");
    // The real manifest, without the jobs it names: an error about refs/ comes before any job.
    fs::create_directory(dir.path() / "golden");
    fs::copy_file(fs::path(OHREF_SOURCE_DIR) / "golden" / "manifest.json", dir.path() / "golden" / "manifest.json");
    writeText(dir.file("golden/refs"), "a file, not a folder");
    const long max = ::pathconf(dir.path().c_str(), _PC_NAME_MAX);
    ASSERT_GT(max, 20);
    const std::string stem = std::string(static_cast<std::size_t>(max) - 5, 'n');  // stem + ".exr" fits, + ".tmp-PID" does not
    const std::string longExr = dir.file(stem + ".exr"), longPng = dir.file(stem + ".png"), longJson = dir.file(stem + ".jsn");
    const std::string tooLong = "and with the suffix of the temporary written first";
    const std::string test = dir.file("test.png");
    const std::vector<std::pair<Args, std::string>> cases = {
        {concat({"render", job, "-o", longExr}, kSmall), longExr + ": cannot write: the file name is"},
        {concat({"render", job, "--png", longPng}, kSmall), longPng + ": cannot write: the file name is"},
        {concat({"render", job, "--passes-sheet", longPng}, kSmall), longPng + ": cannot write: the file name is"},
        {concat({"render", job, "--frames", "0:1", "-o", dir.file(std::string(static_cast<std::size_t>(max) - 5, 's') + "%d")}, kSmall),
         ": cannot write: the file name is"},
        {concat({"pass", "skinning", job, "-o", longExr}, kSmall), longExr + ": cannot write: the file name is"},
        {{"pose", job, "-o", longJson}, longJson + ": cannot write: the file name is"},
        {{"diff", test, test, "--heatmap", longPng}, longPng + ": cannot write: the file name is"},
        {{"diff", test, test, "--json", longJson}, longJson + ": cannot write: the file name is"},
        {{"golden", "check", "--golden", dir.file("no_golden"), "--report", dir.file(std::string(static_cast<std::size_t>(max) - 6, 'r') + ".json")},
         ": cannot write: the file name is"},
        {concat({"render", job, "-o", dir.file("plain/x.exr")}, kSmall), dir.file("plain/x.exr") + ": cannot write: " + dir.file("plain") + " is not a folder"},
        {concat({"render", job, "--frames", "0:1", "-o", dir.file("plain/f%d.exr")}, kSmall), dir.file("plain/f0.exr") + ": cannot write: " + dir.file("plain") + " is not a folder"},
        {{"golden", "check", "--golden", dir.file("no_golden"), "--report", dir.file("plain/r.json")},
         "--report " + dir.file("plain/r.json") + ": " + dir.file("plain") + ": cannot write: is not a folder"},
        {{"golden", "check", "--golden", dir.file("no_golden"), "--report", dir.file("plain/reports")},
         dir.file("plain/reports") + ": cannot write: cannot create the folder: " + dir.file("plain") + " is not a folder"},
        {{"golden", "update", "--golden", dir.file("golden")}, dir.file("golden/refs") + ": cannot write: is not a folder"},
        {{"export-scene", "-o", dir.file("plain/export")}, dir.file("plain/export") + ": cannot write: cannot create the folder"},
    };
    for (const auto& [args, message] : cases) {
        const RunResult r = runOhrefLimited(args);
        EXPECT_EQ(r.exitCode, 2) << args[0] << ": " << r.output;
        EXPECT_TRUE(contains(r.output, message)) << args[0] << ": " << r.output;
        EXPECT_TRUE(!contains(message, "file name is") || contains(r.output, tooLong)) << r.output;
    }
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"golden", "missing_scene.json", "plain", "test.png"}));
}

// A read-only folder fails before rendering. Root writes into read-only folders, so this runs
// only as another user (the probe's permission path is the same create(2) as the name tests').
TEST(OutputSafety, AReadOnlyFolderFailsBeforeRendering) {
    if (::geteuid() == 0) GTEST_SKIP() << "running as root, which ignores folder permissions";
    TempDir dir("ohref_readonly");
    const std::string job = missingSceneJob(dir);
    fs::create_directory(dir.path() / "ro");
    fs::permissions(dir.path() / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    const RunResult r = runOhrefLimited(concat({"render", job, "-o", dir.file("ro/x.exr")}, kSmall));
    fs::permissions(dir.path() / "ro", fs::perms::owner_all);
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_TRUE(contains(r.output, dir.file("ro/x.exr") + ": cannot write: cannot create a file in " + dir.file("ro") +
                                       ": Permission denied"))
        << r.output;
}

}  // namespace
}  // namespace ohref
