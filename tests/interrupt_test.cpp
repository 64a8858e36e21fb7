// tests/interrupt_test.cpp: nothing lost: a render killed with SIGKILL at several
// moments, the last ones while it writes its EXR, leaves the previous file or a complete new
// one, never a partial one, and at most the one temporary it was writing, which the next run
// removes; SIGINT and SIGTERM stop a render promptly with 130 and 143 and leave no output.
#include "ref/io/output.h"
#include "tests/support/test_temp_dir.h"
#include "tests/support/run_ohref.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>


#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

namespace ohref::ref {
namespace {

using testing::TempDir;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

using ohref::testing::readText;
using ohref::testing::startOhref;

std::vector<std::string> temporaries(const TempDir& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir.path()))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) out.push_back(e.path().filename().string());
    return out;
}

// Waits until the render's temporary EXR appears (it is writing) or it exits; true when it appeared.
bool waitForWriting(const TempDir& dir, pid_t pid) {
    const std::string tmp = "out.exr.tmp-" + std::to_string(pid);
    for (auto start = Clock::now(); Clock::now() - start < std::chrono::seconds(60);) {
        if (fs::exists(dir.path() / tmp)) return true;
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
}

// Waits until the process catches SIGINT and SIGTERM (its main() has started), from the SigCgt
// mask of /proc/PID/status.
void waitForHandlers(pid_t pid) {
    for (auto start = Clock::now(); Clock::now() - start < std::chrono::seconds(30);) {
        std::ifstream status("/proc/" + std::to_string(pid) + "/status");
        std::string key, value;
        while (status >> key >> value)
            if (key == "SigCgt:") {
                const unsigned long long mask = std::stoull(value, nullptr, 16);
                const unsigned long long wanted = (1ull << (SIGINT - 1)) | (1ull << (SIGTERM - 1));
                if ((mask & wanted) == wanted) return;
            }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

const std::vector<std::string> kArgs = {"render", "--width", "1280", "--height", "720", "--quiet"};

TEST(Interrupt, SigkillLeavesTheOldFileOrACompleteNewOne) {
    TempDir dir("ohref_kill");
    const std::string out = dir.file("out.exr");
    // The previous file: a complete render of another size.
    std::vector<std::string> old = {"render", "--width", "64", "--height", "36", "--quiet", "-o", out};
    {
        const pid_t pid = startOhref(old, dir.file("log.txt"));
        int status = 0;
        waitpid(pid, &status, 0);
        ASSERT_EQ(WEXITSTATUS(status), 0);
    }
    const std::string previous = readText(out);
    ASSERT_EQ(readExrHeader(out).width, 64);

    std::vector<std::string> args = kArgs;
    args.insert(args.end(), {"-o", out});
    // Kill after 0.2 s (loading, rendering), 1 s, when the EXR's temporary appears, and 30 ms into writing it.
    struct When {
        const char* what;
        int afterMs;
        bool atWrite;
    };
    int killedWhileWriting = 0;
    for (const When& when : {When{"rendering", 200, false}, When{"later", 1000, false}, When{"writing starts", 0, true},
                             When{"writing", 30, true}}) {
        const pid_t pid = startOhref(args, dir.file("log.txt"));
        if (when.atWrite) {
            if (waitForWriting(dir, pid)) ++killedWhileWriting;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(when.afterMs));
        kill(pid, SIGKILL);
        int status = 0;
        waitpid(pid, &status, 0);
        // The output is the previous file, or a complete new one.
        const std::string now = readText(out);
        if (now != previous) {
            const ExrContents c = readExrHeader(out);
            EXPECT_EQ(c.width, 1280) << when.what;
            EXPECT_EQ(readExrChannels(out, "final", 4).size(), 1280u * 720u * 4u) << when.what;
        }
        // At most the one temporary it was writing.
        EXPECT_LE(temporaries(dir).size(), 1u) << when.what;
    }
    EXPECT_GE(killedWhileWriting, 1) << "no kill landed while the EXR was being written";
    // The next run removes the temporaries of killed processes.
    const pid_t pid = startOhref(old, dir.file("log.txt"));
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_EQ(temporaries(dir), std::vector<std::string>{});
}

TEST(Interrupt, SigintAndSigtermStopPromptlyWithNoOutput) {
    for (const int signal : {SIGINT, SIGTERM}) {
        for (const bool whileWriting : {false, true}) {
            TempDir dir("ohref_sig");
            std::vector<std::string> args = kArgs;
            args.insert(args.end(), {"-o", dir.file("out.exr")});
            const pid_t pid = startOhref(args, dir.file("log.txt"));
            if (whileWriting) {
                ASSERT_TRUE(waitForWriting(dir, pid)) << readText(dir.file("log.txt"));
            } else {
                waitForHandlers(pid);  // then into the render
                std::this_thread::sleep_for(std::chrono::milliseconds(300));
            }
            const auto sent = Clock::now();
            kill(pid, signal);
            int status = 0;
            waitpid(pid, &status, 0);
            const double ms = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
            ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of exiting";
            EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
            EXPECT_LT(ms, 2000.0) << "it took " << ms << " ms to stop";
            EXPECT_FALSE(fs::exists(dir.file("out.exr")));
            EXPECT_FALSE(fs::exists(dir.file("out.png")));
            EXPECT_EQ(temporaries(dir), std::vector<std::string>{});
            EXPECT_NE(readText(dir.file("log.txt")).find("interrupted"), std::string::npos);
        }
    }
}

}  // namespace
}  // namespace ohref::ref
