// ref/io/radiance_hdr.h: Radiance RGBE (.hdr) images read by ohref itself, so that an
// environment in the most common format loads without the image plugin (ref/io/image_library.h).
//
// What is read: a header whose first line starts with "#?", its lines up to an empty one with
// FORMAT absent or 32-bit_rle_rgbe, then the standard resolution line "-Y H +X W" (rows top to
// bottom, left to right); the scanlines flat (4 bytes a pixel) or run-length encoded (each row
// "2 2 W/256 W%256", then each of the four channels in runs: a count above 128 repeats the next
// byte count − 128 times, otherwise that many bytes follow), as Greg Ward's reference reader
// takes them: rows narrower than 8 or wider than 32767 are flat, and a row that does not start
// with the run-length marker makes the rest of the file flat. Each pixel (m_r, m_g, m_b, e) is
// m · 2^(e − 136), or 0 when e is 0: exact in float, the values OpenImageIO's reader gives
// (tested). Anything else (XYZE, another orientation) is not taken (radianceHeader gives
// nothing) and is left to the plugin.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace ohref::ref {

struct RadianceHeader {
    int width = 0;
    int height = 0;
    std::size_t dataOffset = 0;  // where the scanlines start
};

// The header of a Radiance RGBE file ohref reads itself, or nothing (not one: another reader's).
std::optional<RadianceHeader> radianceHeader(std::span<const std::uint8_t> file);

// The pixels as RGB floats, row-major from the top row. Throws InputError "<path>: cannot
// decode: <why>" when the scanlines are cut short or a run overflows its row.
std::vector<float> decodeRadiance(std::span<const std::uint8_t> file, const RadianceHeader& header,
                                  const std::string& path);

}  // namespace ohref::ref
