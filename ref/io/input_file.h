// ref/io/input_file.h: how ohref opens a file it reads as input (docs/robustness.md "Inputs").
//
// Only regular files are inputs. A FIFO, a device (/dev/zero, /dev/stdin), a socket or a
// directory is refused at once, before anything waits on it or reads it: a FIFO would block
// until a writer came, /dev/zero never ends, a directory reads as garbage sizes. Every kind of
// input has a size limit, checked from the file's size before a byte is read, and again while
// reading (a file that grows, or a /proc file that reports size 0, stops at the limit). Every
// refusal is an InputError "<path>: cannot read: <why>", e.g.
//   "/dev/zero: cannot read: not a regular file (a character device)"
//   "big.json: cannot read: 80000000 bytes, above the limit of 67108864 for a JSON file".
// Readers that hand a path to a library (OpenImageIO, OpenEXR) call checkInputFile first.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace ohref::ref {

// Limits per kind of input that ref/io reads itself (the scene's are in ref/scene/limits.h).
inline constexpr std::uint64_t kMaxInputFileBytes = std::uint64_t{1} << 30;  // any file read whole (caches, posed vertices)
inline constexpr std::uint64_t kMaxJsonFileBytes = std::uint64_t{64} << 20;  // pose files, golden manifest and reports, tolerances
inline constexpr std::uint64_t kMaxJobFileBytes = std::uint64_t{1} << 20;    // a job file
// An EXR read as input (pass --input/--inputs, render --inputs, diff): OpenEXR reads it by its
// offsets, never whole, and ref/io/exr_header_check.h bounds its windows; this limit only
// refuses what no frame ohref writes could be (every buffer of a 16384² frame is about 40 GiB).
inline constexpr std::uint64_t kMaxExrInputBytes = std::uint64_t{64} << 30;
// A PNG or other image read through OpenImageIO as input (pass --input, diff).
inline constexpr std::uint64_t kMaxImageInputBytes = std::uint64_t{4} << 30;

// What `path` is when it is not a regular file: "a directory", "a FIFO", "a character device",
// "a block device", "a socket"; "" for a regular file.
std::string_view fileKindName(unsigned mode);

// Checks that `path` names a regular file (after symbolic links) of at most `maxBytes`; `what`
// names the kind of input in the size message ("a JSON file"). Returns its size. Throws
// InputError "<path>: cannot read: no such file", "...: not a regular file (a FIFO)", "...: N
// bytes, above the limit of M for <what>", or the system's reason (permission denied).
std::uint64_t checkInputFile(const std::string& path, std::uint64_t maxBytes, std::string_view what);

// Reads the whole of `path` after the same checks, on the descriptor it reads from (so a path
// swapped for a FIFO between the check and the read is still refused, and opening never blocks).
std::string readInputFile(const std::string& path, std::uint64_t maxBytes, std::string_view what);

}  // namespace ohref::ref
