// ref/io/atomic_file.h: outputs that appear whole or not at all (STYLE.md §5).
//
// Writers write to "<path>.tmp-<pid>" in the same folder, fsync it, then rename over `path` (and
// fsync the folder); on any failure the temporary is removed and an InputError names the path.
// So even a power loss leaves the old file or the whole new one. A process killed while
// writing (SIGKILL) leaves its temporary; the next write of the same path removes temporaries
// whose process no longer exists. With installInterruptHandlers, SIGINT and SIGTERM remove the
// temporary being written and exit at once with 130 and 143: the old file, if any, stays.
#pragma once

#include <functional>
#include <string>

namespace ohref::ref {

// Writes `bytes` to `path` atomically.
void writeFileAtomic(const std::string& path, const std::string& bytes);

// Calls `write(tmpPath)` to produce the file, then renames it to `path`. If `write` throws or
// leaves no file, the temporary is removed and the error propagates.
void writeAtomically(const std::string& path, const std::function<void(const std::string& tmpPath)>& write);

// SIGINT and SIGTERM: remove the temporary being written, exit with 128 + the signal.
void installInterruptHandlers();

// Reads a whole file; throws InputError "<path>: cannot read: <reason>".
std::string readFile(const std::string& path);

}  // namespace ohref::ref
