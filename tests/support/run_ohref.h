// tests/support/run_ohref.h: running the built `ohref` binary from a test (test-only, header-only).
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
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

// How runOhrefLimited starts ohref.
struct RunLimits {
    // RLIMIT_FSIZE in bytes (< 0: unchanged): a write(2) past it fails with EFBIG, as on a full
    // disk, without root or a small file system.
    long long fileSizeBytes = -1;
    // SIGXFSZ ignored in the child (inherited through exec): write(2) fails instead of the signal
    // killing the process. false: the default action, to check that ohref ignores it itself.
    bool ignoreSigxfsz = true;
};

// Runs `ohref ARGS` without a shell under `limits`, stdout and stderr captured through a pipe
// (a pipe is no file, so the size limit never cuts the messages). exitCode is -1 when a signal
// ended it.
inline RunResult runOhrefLimited(const std::vector<std::string>& args, const RunLimits& limits = {}) {
    int fds[2];
    if (::pipe(fds) != 0) return {};
    const pid_t pid = fork();
    if (pid == 0) {
        ::close(fds[0]);
        dup2(fds[1], 1);
        dup2(fds[1], 2);
        if (limits.ignoreSigxfsz) ::signal(SIGXFSZ, SIG_IGN);
        else ::signal(SIGXFSZ, SIG_DFL);
        if (limits.fileSizeBytes >= 0) {
            rlimit limit{};
            ::getrlimit(RLIMIT_FSIZE, &limit);
            limit.rlim_cur = static_cast<rlim_t>(limits.fileSizeBytes);
            ::setrlimit(RLIMIT_FSIZE, &limit);
        }
        std::vector<char*> argv{const_cast<char*>(OHREF_BINARY)};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(OHREF_BINARY, argv.data());
        _exit(127);
    }
    ::close(fds[1]);
    RunResult r;
    char buffer[4096];
    for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) != 0;) {
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) break;
        r.output.append(buffer, static_cast<std::size_t>(n));
    }
    ::close(fds[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

// A whole file as text ("" when missing).
inline std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace ohref::testing
