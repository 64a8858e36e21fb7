// ref/io/exr_header_check.h: an EXR's headers checked against its own size before OpenEXR reads it.
//
// OpenEXR allocates each header attribute at the size the file claims before it reads the
// value, so a corrupt or hostile file claiming a 1.4 GB attribute in a 4 KB file makes it
// allocate (and under a sanitizer, clear) gigabytes before it finds the end of the file (found
// by the image fuzzer, fuzz/regressions/fuzz_image/). ohref walks the headers first (magic,
// version, every attribute's name, type and size, single- and multi-part) and refuses, naming
// the file, the attribute and the numbers, an attribute larger than what follows it in the
// file, a name longer than the format allows, a header that runs past the end, and a
// dataWindow or displayWindow whose width or height is not between 1 and kMaxExrSide. Every
// EXR that ohref reads as input goes through it first.
#pragma once

#include <cstdint>
#include <string>

namespace ohref::ref {

// The largest width or height of an EXR window ohref reads: a 16384-wide output supersampled 8×.
inline constexpr std::int64_t kMaxExrSide = std::int64_t{16384} * 8;

// Whether the file starts with the EXR magic number (what decides that an input is read as an
// EXR rather than through OpenImageIO). False for a missing or unreadable file.
bool isExrFile(const std::string& path);

// Throws InputError "<path>: cannot read: not a valid EXR: <what>" for the problems above; returns quietly for
// a file whose headers are sound (its pixels are left to OpenEXR).
void checkExrHeaders(const std::string& path);

}  // namespace ohref::ref
