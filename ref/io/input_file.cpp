#include "ref/io/input_file.h"

#include "ref/io/error.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace ohref::ref {

namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
    throw InputError(path + ": cannot read: " + why);
}

std::string systemReason(int error) { return error == ENOENT || error == ENOTDIR ? "no such file" : std::strerror(error); }

// The size of a regular file of at most `maxBytes`, from its stat.
std::uint64_t checkedSize(const std::string& path, const struct stat& st, std::uint64_t maxBytes, std::string_view what) {
    if (const std::string_view kind = fileKindName(st.st_mode); !kind.empty())
        refuse(path, "not a regular file (" + std::string(kind) + ")");
    const auto size = static_cast<std::uint64_t>(st.st_size);
    if (size > maxBytes)
        refuse(path, std::to_string(size) + " bytes, above the limit of " + std::to_string(maxBytes) + " for " + std::string(what) +
                         " (docs/robustness.md \"Inputs\")");
    return size;
}

// Closes the descriptor on every path out.
struct Descriptor {
    int fd;
    ~Descriptor() { ::close(fd); }
};

}  // namespace

std::string_view fileKindName(unsigned mode) {
    switch (mode & S_IFMT) {
        case S_IFREG: return "";
        case S_IFDIR: return "a directory";
        case S_IFIFO: return "a FIFO";
        case S_IFCHR: return "a character device";
        case S_IFBLK: return "a block device";
        case S_IFSOCK: return "a socket";
        default: return "not a file";
    }
}

std::uint64_t checkInputFile(const std::string& path, std::uint64_t maxBytes, std::string_view what) {
    if (path.empty()) refuse("(empty path)", "no such file");
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) refuse(path, systemReason(errno));
    return checkedSize(path, st, maxBytes, what);
}

std::string readInputFile(const std::string& path, std::uint64_t maxBytes, std::string_view what) {
    if (path.empty()) refuse("(empty path)", "no such file");
    // O_NONBLOCK: opening a FIFO for reading then returns at once instead of waiting for a writer;
    // it is refused by its fstat below. Reads of a regular file ignore the flag.
    const Descriptor in{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
    if (in.fd < 0) refuse(path, systemReason(errno));
    struct stat st {};
    if (::fstat(in.fd, &st) != 0) refuse(path, std::strerror(errno));
    const std::uint64_t size = checkedSize(path, st, maxBytes, what);
    std::string bytes;
    bytes.resize(static_cast<std::size_t>(size));
    std::size_t got = 0;
    // Up to the stat's size, then on to the end: a file may grow, or report no size at all.
    for (;;) {
        if (got == bytes.size()) {
            if (got > maxBytes) break;
            const std::uint64_t grown = std::max<std::uint64_t>(got + 65536, got + got / 2);
            bytes.resize(static_cast<std::size_t>(std::min<std::uint64_t>(grown, maxBytes + 1)));
        }
        const ssize_t n = ::read(in.fd, bytes.data() + got, bytes.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) refuse(path, std::strerror(errno));
        if (n == 0) break;
        got += static_cast<std::size_t>(n);
    }
    if (got > maxBytes)
        refuse(path, "more than " + std::to_string(maxBytes) + " bytes, the limit for " + std::string(what) +
                         " (docs/robustness.md \"Inputs\")");
    bytes.resize(got);
    return bytes;
}

}  // namespace ohref::ref
