// ref/io/atomic_file.h: outputs that appear whole or not at all (docs/robustness.md
// "Outputs").
//
// An output path names its target: the path itself, or, for a symbolic link, the file the link
// finally points to (the link stays, its target is replaced). Only a regular file is replaced,
// or a new one created: a device, FIFO, socket or folder, a dangling link or a link to one of
// those is refused with InputError, before anything is written.
//
// Writers write to "<target>.tmp-<pid>" in the target's folder through an OutputFile, whose
// every write(2) is checked (a full disk, ENOSPC, or a file-size limit, EFBIG, is an InputError
// naming the path), fsync it, close it (checked), then rename it over the target (and fsync the
// folder); on any failure the temporary is removed and an InputError names the path. So even a
// power loss leaves the old file or the whole new one. A process killed while writing (SIGKILL)
// leaves its temporary; the next write of the same path removes temporaries whose process no
// longer exists. With installInterruptHandlers, SIGINT and SIGTERM remove the temporary being
// written and exit at once with 130 and 143: the old file, if any, stays.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ohref::ref {

// The temporary a writeAtomically call writes: a descriptor with a buffer in front. A failed or
// short write(2) (retried while it makes progress) throws InputError "<path>: cannot write:
// <reason>" with the output's path, not the temporary's, and is remembered: later writes throw
// at once and writeAtomically refuses to commit, so a failure a library swallows (OpenEXR's
// destructors catch everything) still fails the write.
class OutputFile {
  public:
    OutputFile(int fd, std::string path);
    ~OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    // Writes at position(), which advances by `size`.
    void write(const void* data, std::size_t size);
    std::uint64_t position() const { return position_; }
    void seek(std::uint64_t position);
    const std::string& path() const { return path_; }

    // Flushes the buffer, fsyncs and closes, each checked (writeAtomically calls it).
    void finish();

  private:
    void flush();
    void writeOut(const char* data, std::size_t size, std::uint64_t offset);
    [[noreturn]] void fail(int error);

    int fd_;
    std::string path_;
    std::uint64_t position_ = 0;      // where the next write goes
    std::uint64_t bufferStart_ = 0;   // the file offset of buffer_[0]
    std::vector<char> buffer_;
    int error_ = 0;                   // errno of the first failure
};

// Calls `write(file)` to produce the file's bytes in the temporary, then commits it: the
// buffer flushed, fsync, close, rename to the target. If `write` throws or any write failed,
// the temporary is removed and the error propagates.
void writeAtomically(const std::string& path, const std::function<void(OutputFile& file)>& write);

// For library writers that open a file by name (OpenImageIO's ImageBuf::write): calls
// `write(tmpPath)`, then, because such writers may ignore a failed write(2), checks the file
// before committing it: an empty file, or a PNG whose chunks do not end with IEND at the end of
// the file, is refused as incomplete, with the reason one more write(2) to it gives (ENOSPC,
// EFBIG) when there is one.
void writeAtomically(const std::string& path, const std::function<void(const std::string& tmpPath)>& write);

// Writes `bytes` to `path` atomically.
void writeFileAtomic(const std::string& path, const std::string& bytes);

// The file `path` writes to: the path, or the final target of a symbolic link (relative links
// resolved against the link's folder). Throws InputError "<path>: cannot write: <why>" when
// the path or the target exists and is not a regular file, or the link dangles or loops.
std::string outputTarget(const std::string& path);

// Before any work: whether `path` can be written. Its target is a regular file or new, its
// folder exists, and the temporary can be created there (it is created and removed at once:
// that catches a read-only folder or file system, a missing permission and a name that the
// ".tmp-<pid>" suffix pushes past the folder's name limit). Throws InputError naming the
// path and the problem.
void probeOutput(const std::string& path);

// Before any work, for a folder an output will be written into, created when missing
// (create_directories): the folder, or its nearest existing ancestor, is a folder in which an
// entry can be created (a temporary file or folder is made and removed at once).
void probeOutputFolder(const std::string& folder);

// What `path` resolves to, to tell whether two outputs are one file: the device and inode of an
// existing target, else its weakly canonical absolute path (symbolic links of the folders
// resolved). Throws what outputTarget throws.
std::string outputIdentity(const std::string& path);

// "" when the file at `path` is a whole PNG (the signature, then chunks whose lengths lead
// exactly to an IEND chunk at the end of the file), else what is wrong. Reads only the chunk
// headers.
std::string pngDefect(const std::string& path);

// SIGINT and SIGTERM: remove the temporary being written, exit with 128 + the signal. SIGXFSZ
// is ignored, so a write past a file-size limit (ulimit -f) fails with EFBIG and is reported
// with exit 2 instead of killing the process.
void installInterruptHandlers();

// Reads a whole regular file of at most kMaxInputFileBytes (ref/io/input_file.h); throws
// InputError "<path>: cannot read: <reason>".
std::string readFile(const std::string& path);

}  // namespace ohref::ref
