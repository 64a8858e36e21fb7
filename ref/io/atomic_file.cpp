#include "ref/io/atomic_file.h"

#include "ref/io/error.h"
#include "ref/io/input_file.h"

#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

namespace ohref::ref {

namespace fs = std::filesystem;

namespace {

// Writes are gathered into this much memory and written with one write(2): OpenEXR writes its
// header and every chunk's line number and size a few bytes at a time.
constexpr std::size_t kBufferBytes = std::size_t{1} << 20;
constexpr int kMaxLinkHops = 40;  // Linux's own limit (ELOOP)

std::string pidText() { return std::to_string(static_cast<long>(::getpid())); }

std::string tempPathFor(const std::string& target) { return target + ".tmp-" + pidText(); }

std::string folderOf(const std::string& target) {
    const fs::path folder = fs::path(target).parent_path();
    return folder.empty() ? std::string(".") : folder.string();
}

[[noreturn]] void cannotWrite(const std::string& path, const std::string& reason) {
    throw InputError(path + ": cannot write: " + reason);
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
    // Only async-signal-safe calls: unlink, rmdir, write, _exit. (A folder probe is a folder.)
    if (gHaveActiveTemp && ::unlink(gActiveTemp) != 0) ::rmdir(gActiveTemp);
    static const char kMessage[] = "\nohref: interrupted: no partial output was left\n";
    const ssize_t ignored = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    (void)ignored;
    ::_exit(128 + signal);
}

// "<name>.tmp-<pid>" files beside `target` left by a process that no longer exists (killed while
// writing): removed. One whose PID is alive (or reused) is left alone, and never read.
void removeStaleTemporaries(const std::string& target) {
    const std::string prefix = fs::path(target).filename().string() + ".tmp-";
    std::error_code ec;
    for (fs::directory_iterator it(folderOf(target), ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(prefix, 0) != 0 || name.size() == prefix.size()) continue;
        const std::string digits = name.substr(prefix.size());
        if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
        const pid_t pid = static_cast<pid_t>(std::stol(digits));
        if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
        std::error_code removeError;
        fs::remove(it->path(), removeError);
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

const char* kindOf(mode_t mode) {
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

// The target's folder exists and is a folder ("no such folder F" otherwise).
void checkFolder(const std::string& path, const std::string& target) {
    const fs::path folder = fs::path(target).parent_path();
    if (folder.empty()) return;
    struct stat st {};
    if (::stat(folder.c_str(), &st) != 0) {
        if (errno == ENOENT || errno == ENOTDIR) cannotWrite(path, "no such folder " + folder.string());
        cannotWrite(path, "folder " + folder.string() + ": " + std::strerror(errno));
    }
    if (!S_ISDIR(st.st_mode)) cannotWrite(path, folder.string() + " is not a folder");
}

long nameMax(const std::string& folder) {
    const long max = ::pathconf(folder.c_str(), _PC_NAME_MAX);
    return max > 0 ? max : 255;
}

// Why the temporary of `target` cannot be created, for ENAMETOOLONG: the name, or the name with
// the temporary's suffix, is over the folder's limit, or the path over PATH_MAX.
std::string nameTooLong(const std::string& target, const std::string& tmp) {
    if (tmp.size() >= PATH_MAX)
        return "the path is too long: its temporary " + tmp.substr(0, 40) + "... is " + std::to_string(tmp.size()) +
               " bytes, the system's limit is " + std::to_string(PATH_MAX - 1);
    const std::size_t name = fs::path(target).filename().string().size();
    const std::size_t withSuffix = fs::path(tmp).filename().string().size();
    const long max = nameMax(folderOf(target));
    if (static_cast<long>(name) > max)
        return "the file name is " + std::to_string(name) + " bytes, above the folder's limit of " + std::to_string(max);
    return "the file name is " + std::to_string(name) + " bytes, and with the suffix of the temporary written first (\".tmp-" +
           pidText() + "\") " + std::to_string(withSuffix) + ", above the folder's limit of " + std::to_string(max) +
           "; shorten it by " + std::to_string(static_cast<long>(withSuffix) - max) + " bytes";
}

// Creates the temporary (a new file: never through a link someone left at that name).
int createTemp(const std::string& path, const std::string& target, const std::string& tmp) {
    for (int attempt = 0;; ++attempt) {
        const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (fd >= 0) return fd;
        const int error = errno;
        // One of this PID's own name: left by an earlier process with the same PID.
        if (error == EEXIST && attempt == 0 && ::unlink(tmp.c_str()) == 0) continue;
        if (error == ENAMETOOLONG) cannotWrite(path, nameTooLong(target, tmp));
        cannotWrite(path, "cannot create a file in " + folderOf(target) + ": " + std::strerror(error));
    }
}

// Renames the finished temporary over the target, then syncs the folder (best effort: some file
// systems cannot sync a folder, and the new file is complete under its name either way).
void commit(const std::string& path, const std::string& target, const std::string& tmp) {
    std::error_code ec;
    fs::rename(tmp, target, ec);
    gHaveActiveTemp = 0;
    if (ec) cannotWrite(path, ec.message());
    syncToDisk(folderOf(target), O_RDONLY | O_DIRECTORY);
}

std::uint32_t bigEndian32(const unsigned char* b) {
    return (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) | (std::uint32_t{b[2]} << 8) | std::uint32_t{b[3]};
}

bool isChunkType(const unsigned char* t) {
    for (int i = 0; i < 4; ++i)
        if (!((t[i] >= 'A' && t[i] <= 'Z') || (t[i] >= 'a' && t[i] <= 'z'))) return false;
    return true;
}

// Why a file a library wrote by name is incomplete ("" when it looks whole): empty, or a PNG
// whose chunks do not reach IEND at the end of the file.
std::string writtenFileDefect(const std::string& tmp) {
    struct stat st {};
    if (::lstat(tmp.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return "the writer produced no file";
    if (st.st_size == 0) return "the writer wrote nothing";
    unsigned char signature[8] = {};
    std::ifstream in(tmp, std::ios::binary);
    in.read(reinterpret_cast<char*>(signature), sizeof signature);
    static const unsigned char kPng[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    const bool png = std::memcmp(signature, kPng, sizeof kPng) == 0;
    if (!png && st.st_size < 8) return "the writer stopped after " + std::to_string(st.st_size) + " bytes";
    return png ? pngDefect(tmp) : std::string();
}

// The errno a one-byte write at the end of `tmp` gets now (ENOSPC, EFBIG), or 0: the reason a
// writer that ignored its failed write(2) stopped.
int appendError(const std::string& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0) return errno;
    const char byte = 0;
    ssize_t n;
    do n = ::write(fd, &byte, 1);
    while (n < 0 && errno == EINTR);
    const int error = n == 1 ? 0 : n < 0 ? errno : EIO;
    ::close(fd);
    return error;
}

}  // namespace

OutputFile::OutputFile(int fd, std::string path) : fd_(fd), path_(std::move(path)) { buffer_.reserve(kBufferBytes); }

OutputFile::~OutputFile() {
    if (fd_ >= 0) ::close(fd_);
}

void OutputFile::fail(int error) {
    if (error_ == 0) error_ = error;
    cannotWrite(path_, std::strerror(error_));
}

void OutputFile::write(const void* data, std::size_t size) {
    if (error_) fail(error_);
    const char* bytes = static_cast<const char*>(data);
    if (buffer_.empty()) bufferStart_ = position_;
    if (buffer_.size() + size > kBufferBytes) {
        flush();
        bufferStart_ = position_;
        if (size >= kBufferBytes) {  // large blocks (pixel data, a whole file) go out directly
            writeOut(bytes, size, position_);
            position_ += size;
            return;
        }
    }
    buffer_.insert(buffer_.end(), bytes, bytes + size);
    position_ += size;
}

void OutputFile::seek(std::uint64_t position) {
    if (position == position_) return;
    flush();  // the buffer holds the bytes just before position_ only
    position_ = position;
}

void OutputFile::flush() {
    if (error_) fail(error_);
    if (buffer_.empty()) return;
    writeOut(buffer_.data(), buffer_.size(), bufferStart_);
    buffer_.clear();
}

void OutputFile::writeOut(const char* data, std::size_t size, std::uint64_t offset) {
    while (size > 0) {
        const ssize_t n = ::pwrite(fd_, data, size, static_cast<off_t>(offset));
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) fail(errno);
        if (n == 0) fail(EIO);  // no progress: never a silent stop
        data += n;
        size -= static_cast<std::size_t>(n);
        offset += static_cast<std::uint64_t>(n);
    }
}

void OutputFile::finish() {
    flush();
    while (::fsync(fd_) != 0)
        if (errno != EINTR) fail(errno);
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0 && errno != EINTR) fail(errno);  // EINTR: Linux has closed it already
}

void installInterruptHandlers() {
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    std::signal(SIGXFSZ, SIG_IGN);
}

std::string outputTarget(const std::string& path) {
    if (path.empty()) throw InputError("an output path is empty");
    fs::path current(path);
    for (int hops = 0;; ++hops) {
        struct stat st {};
        if (::lstat(current.c_str(), &st) != 0) {
            // Missing: a new file (or a dangling link). Other failures (a folder missing or not a
            // folder, a name too long) are reported by the folder check and the probe.
            if (errno == ENOENT && hops > 0)
                cannotWrite(path, "is a symbolic link to " + current.string() + ", which does not exist");
            return current.string();
        }
        if (S_ISREG(st.st_mode)) return current.string();
        if (!S_ISLNK(st.st_mode))
            cannotWrite(path, (hops > 0 ? "is a symbolic link to " + current.string() + ", which is " : std::string("is ")) +
                                  kindOf(st.st_mode) + "; outputs replace only regular files");
        if (hops >= kMaxLinkHops) cannotWrite(path, "is a loop of symbolic links");
        std::error_code ec;
        const fs::path link = fs::read_symlink(current, ec);
        if (ec) cannotWrite(path, "cannot read the symbolic link " + current.string() + ": " + ec.message());
        current = link.is_absolute() ? link : current.parent_path() / link;
    }
}

void probeOutput(const std::string& path) {
    const std::string target = outputTarget(path);
    checkFolder(path, target);
    const std::string tmp = tempPathFor(target);
    setActiveTemp(tmp);
    int fd = -1;
    try {
        fd = createTemp(path, target, tmp);
    } catch (...) {
        gHaveActiveTemp = 0;
        throw;
    }
    ::close(fd);
    ::unlink(tmp.c_str());
    gHaveActiveTemp = 0;
}

void probeOutputFolder(const std::string& folder) {
    fs::path current = fs::path(folder.empty() ? std::string(".") : folder).lexically_normal();
    std::vector<std::string> missing;  // the components create_directories will make
    for (;;) {
        struct stat st {};
        if (::stat(current.c_str(), &st) == 0) {
            if (S_ISDIR(st.st_mode)) break;
            if (missing.empty()) cannotWrite(folder, "is not a folder");
            cannotWrite(folder, "cannot create the folder: " + current.string() + " is not a folder");
        }
        if (errno != ENOENT && errno != ENOTDIR && errno != ENAMETOOLONG) cannotWrite(folder, current.string() + ": " + std::strerror(errno));
        missing.push_back(current.filename().string());
        const fs::path parent = current.parent_path();
        if (parent.empty() || parent == current) {
            current = ".";
            if (::stat(".", &st) != 0) cannotWrite(folder, std::string("the current folder: ") + std::strerror(errno));
            break;
        }
        current = parent;
    }
    const long max = nameMax(current.string());
    for (const std::string& name : missing)
        if (static_cast<long>(name.size()) > max)
            cannotWrite(folder, "the folder name " + name.substr(0, 40) + "... is " + std::to_string(name.size()) +
                                    " bytes, above the limit of " + std::to_string(max));
    // A probe entry: a file in an existing folder, a folder where folders will be made.
    const std::string probe = (current / (".ohref-probe.tmp-" + pidText())).string();
    setActiveTemp(probe);
    int error = 0;
    if (missing.empty()) {
        const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (fd < 0) error = errno;
        else {
            ::close(fd);
            ::unlink(probe.c_str());
        }
    } else if (::mkdir(probe.c_str(), 0777) != 0) {
        error = errno;
    } else {
        ::rmdir(probe.c_str());
    }
    gHaveActiveTemp = 0;
    if (error) cannotWrite(folder, "cannot create " + std::string(missing.empty() ? "a file" : "a folder") + " in " +
                                       current.string() + ": " + std::strerror(error));
}

std::string outputIdentity(const std::string& path) {
    const std::string target = outputTarget(path);
    struct stat st {};
    if (::stat(target.c_str(), &st) == 0)
        return "inode " + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
    std::error_code ec;
    const fs::path absolute = fs::absolute(target, ec).lexically_normal();
    const fs::path canonical = fs::weakly_canonical(absolute, ec);
    return "path " + (ec ? absolute : canonical).string();
}

std::string pngDefect(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return "cannot be opened";
    const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
    unsigned char header[8] = {};
    in.seekg(0);
    static const unsigned char kPng[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    if (size < 8 || !in.read(reinterpret_cast<char*>(header), 8) || std::memcmp(header, kPng, 8) != 0)
        return "no PNG signature";
    std::string last = "the signature";
    for (std::uint64_t offset = 8;;) {
        if (offset + 8 > size)
            return "truncated: " + std::to_string(size) + " bytes, ending after " + last + " without an IEND chunk";
        in.seekg(static_cast<std::streamoff>(offset));
        if (!in.read(reinterpret_cast<char*>(header), 8)) return "cannot be read at byte " + std::to_string(offset);
        const std::uint32_t length = bigEndian32(header);
        const std::string type(reinterpret_cast<const char*>(header + 4), 4);
        if (!isChunkType(header + 4) || length > 0x7fffffffu)
            return "damaged: no chunk at byte " + std::to_string(offset) + " (after " + last + ")";
        const std::uint64_t end = offset + 12 + length;  // length, type, data, CRC
        if (end > size)
            return "truncated: the " + type + " chunk at byte " + std::to_string(offset) + " ends at byte " +
                   std::to_string(end) + ", the file has " + std::to_string(size);
        if (type == "IEND")
            return end == size ? std::string() : std::to_string(size - end) + " bytes follow the IEND chunk";
        last = "the " + type + " chunk at byte " + std::to_string(offset);
        offset = end;
    }
}

namespace {

// The life of one output's temporary, shared by both writers: the target and its folder checked,
// stale temporaries removed, `<target>.tmp-<pid>` registered for the interrupt handlers; then
// `fill(target, tmp)` writes it and commits it, and on any failure the temporary is removed.
template <class Fill>
void withTemporary(const std::string& path, Fill&& fill) {
    const std::string target = outputTarget(path);
    checkFolder(path, target);
    removeStaleTemporaries(target);
    const std::string tmp = tempPathFor(target);
    setActiveTemp(tmp);
    try {
        fill(target, tmp);
    } catch (...) {
        gHaveActiveTemp = 0;
        std::error_code ec;
        fs::remove(tmp, ec);
        throw;
    }
}

}  // namespace

void writeAtomically(const std::string& path, const std::function<void(OutputFile&)>& write) {
    withTemporary(path, [&](const std::string& target, const std::string& tmp) {
        OutputFile file(createTemp(path, target, tmp), path);
        write(file);
        file.finish();
        commit(path, target, tmp);
    });
}

void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write) {
    withTemporary(path, [&](const std::string& target, const std::string& tmp) {
        ::close(createTemp(path, target, tmp));  // the name is ours (and fits); the writer opens it again
        write(tmp);
        if (const std::string defect = writtenFileDefect(tmp); !defect.empty()) {
            const int error = appendError(tmp);
            cannotWrite(path, error ? std::string(std::strerror(error)) + " (the image writer left an incomplete file: " + defect + ")"
                                    : "the image writer left an incomplete file: " + defect);
        }
        if (const int error = syncToDisk(tmp, O_RDONLY)) cannotWrite(path, std::string("fsync: ") + std::strerror(error));
        commit(path, target, tmp);
    });
}

void writeFileAtomic(const std::string& path, const std::string& bytes) {
    writeAtomically(path, [&](OutputFile& file) { file.write(bytes.data(), bytes.size()); });
}

std::string readFile(const std::string& path) {
    // Regular files only, at most kMaxInputFileBytes (ref/io/input_file.h).
    return readInputFile(path, kMaxInputFileBytes, "a file read whole");
}

}  // namespace ohref::ref
