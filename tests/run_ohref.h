// tests/run_ohref.h: running the built `ohref` binary from a test (test-only, header-only).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ohref::testing {

struct RunResult {
    int exitCode = -1;
    std::string output;  // stdout and stderr
};

// Runs `ohref ARGS` through the shell, capturing stdout and stderr together.
inline RunResult runOhref(const std::string& args) {
    // One log per test and process: ctest runs tests in parallel processes.
    const std::filesystem::path log =
        std::filesystem::path(::testing::TempDir()) /
        ("ohref_run_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
         std::to_string(::getpid()) + ".log");
    const std::string cmd = std::string(OHREF_BINARY) + " " + args + " > " + log.string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    r.output = ss.str();
    std::filesystem::remove(log);
    return r;
}

}  // namespace ohref::testing
