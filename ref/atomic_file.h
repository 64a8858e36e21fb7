// ref/atomic_file.h: outputs that appear whole or not at all (STYLE.md §5).
//
// Writers write to "<path>.tmp-<pid>" in the same folder, then rename over `path`; on any
// failure the temporary is removed and an InputError names the path.
#pragma once

#include <functional>
#include <string>

namespace ohref::ref {

// Writes `bytes` to `path` atomically.
void writeFileAtomic(const std::string& path, const std::string& bytes);

// Calls `write(tmpPath)` to produce the file, then renames it to `path`. If `write` throws or
// leaves no file, the temporary is removed and the error propagates.
void writeAtomically(const std::string& path, const std::function<void(const std::string& tmpPath)>& write);

// Reads a whole file; throws InputError "<path>: cannot read: <reason>".
std::string readFile(const std::string& path);

}  // namespace ohref::ref
