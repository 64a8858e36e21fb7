// tests/support/run_ohref.h: running the built `ohref` binary from a test (test-only, header-only).
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// Starts `ohref ARGS` without a shell (so its pid, signals and rusage are ohref's own), stdout
// and stderr into `log`; the caller waits for it (waitpid, wait4).
inline pid_t startOhref(const std::vector<std::string>& args, const std::string& log) {
    const pid_t pid = fork();
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 1);
        dup2(fd, 2);
        std::vector<char*> argv{const_cast<char*>(OHREF_BINARY)};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(OHREF_BINARY, argv.data());
        _exit(127);
    }
    return pid;
}

// A whole file as text ("" when missing).
inline std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace ohref::testing
