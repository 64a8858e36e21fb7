#include "ref/io/atomic_file.h"

#include "ref/io/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <csignal>
#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

namespace ohref::ref {

namespace {

std::string tempPathFor(const std::string& path) {
    return path + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
}

// The temporary being written now, for the signal handler (one writer at a time: outputs are
// written one after the other by the main thread).
char gActiveTemp[4096];
volatile std::sig_atomic_t gHaveActiveTemp = 0;

void setActiveTemp(const std::string& tmp) {
    if (tmp.size() >= sizeof gActiveTemp) return;  // not removable on a signal; still never renamed half-written
    std::memcpy(gActiveTemp, tmp.c_str(), tmp.size() + 1);
    gHaveActiveTemp = 1;
}

extern "C" void onInterrupt(int signal) {
    // Only async-signal-safe calls: unlink, write, _exit.
    if (gHaveActiveTemp) ::unlink(gActiveTemp);
    static const char kMessage[] = "\nohref: interrupted: no partial output was left\n";
    const ssize_t ignored = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    (void)ignored;
    ::_exit(128 + signal);
}

// "<name>.tmp-<pid>" files beside `path` left by a process that no longer exists (killed while
// writing): removed. One whose PID is alive (or reused) is left alone, and never read.
void removeStaleTemporaries(const std::string& path) {
    const std::filesystem::path target(path);
    const std::string prefix = target.filename().string() + ".tmp-";
    const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
    std::error_code ec;
    for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(prefix, 0) != 0 || name.size() == prefix.size()) continue;
        const std::string digits = name.substr(prefix.size());
        if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
        const pid_t pid = static_cast<pid_t>(std::stol(digits));
        if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
        std::error_code removeError;
        std::filesystem::remove(it->path(), removeError);
    }
}

// Flushes a file's data (or a folder's entries) to the device. Without it a power loss after the
// rename could leave the new name on an empty or partial file on file systems that do not order
// data before metadata. Returns 0 or the errno.
int syncToDisk(const std::string& path, int flags) {
    const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
    if (fd < 0) return errno;
    int error = 0;
    while (::fsync(fd) != 0) {
        if (errno == EINTR) continue;
        error = errno;
        break;
    }
    ::close(fd);
    return error;
}

}  // namespace

void installInterruptHandlers() {
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write) {
    const std::string tmp = tempPathFor(path);
    removeStaleTemporaries(path);
    setActiveTemp(tmp);
    try {
        write(tmp);
        std::error_code ec;
        if (!std::filesystem::is_regular_file(tmp, ec))
            throw InputError(path + ": cannot write: the writer produced no file");
        if (const int error = syncToDisk(tmp, O_RDONLY))
            throw InputError(path + ": cannot write: fsync: " + std::strerror(error));
        std::filesystem::rename(tmp, path, ec);
        gHaveActiveTemp = 0;
        if (ec) throw InputError(path + ": cannot write: " + ec.message());
        // The rename itself made durable: best effort (some file systems cannot sync a folder,
        // and the new file is complete under its name either way).
        const std::filesystem::path target(path);
        syncToDisk(target.has_parent_path() ? target.parent_path().string() : std::string("."),
                   O_RDONLY | O_DIRECTORY);
    } catch (...) {
        gHaveActiveTemp = 0;
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw;
    }
}

void writeFileAtomic(const std::string& path, const std::string& bytes) {
    writeAtomically(path, [&](const std::string& tmp) {
        std::FILE* f = std::fopen(tmp.c_str(), "wb");
        if (!f) throw InputError(path + ": cannot write: " + std::strerror(errno));
        const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
        const bool closed = std::fclose(f) == 0;
        if (!ok || !closed) throw InputError(path + ": cannot write: " + std::strerror(errno));
    });
}

std::string readFile(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": cannot read: is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot read: " + std::strerror(errno));
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(path + ": cannot read: I/O error");
    return ss.str();
}

}  // namespace ohref::ref
