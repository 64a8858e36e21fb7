#include "ref/io/radiance_hdr.h"

#include "ref/io/error.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>

namespace ohref::ref {

namespace {

// The next line of the header (without its '\n') from `at`, or nothing at the end of the file.
std::optional<std::string_view> nextLine(std::span<const std::uint8_t> file, std::size_t& at) {
    if (at >= file.size()) return std::nullopt;
    const auto* begin = reinterpret_cast<const char*>(file.data()) + at;
    const void* nl = std::memchr(begin, '\n', file.size() - at);
    if (!nl) return std::nullopt;
    const std::size_t n = static_cast<const char*>(nl) - begin;
    at += n + 1;
    return std::string_view(begin, n);
}

void toFloat(const std::uint8_t rgbe[4], float* out) {
    if (rgbe[3] == 0) {
        out[0] = out[1] = out[2] = 0.0f;
        return;
    }
    const float f = static_cast<float>(std::ldexp(1.0, static_cast<int>(rgbe[3]) - (128 + 8)));
    out[0] = static_cast<float>(rgbe[0]) * f;
    out[1] = static_cast<float>(rgbe[1]) * f;
    out[2] = static_cast<float>(rgbe[2]) * f;
}

}  // namespace

std::optional<RadianceHeader> radianceHeader(std::span<const std::uint8_t> file) {
    if (file.size() < 2 || file[0] != '#' || file[1] != '?') return std::nullopt;
    std::size_t at = 0;
    if (!nextLine(file, at)) return std::nullopt;  // the "#?RADIANCE" line
    for (;;) {
        const std::optional<std::string_view> line = nextLine(file, at);
        if (!line) return std::nullopt;
        if (line->empty()) break;
        if (line->rfind("FORMAT=", 0) == 0 && *line != "FORMAT=32-bit_rle_rgbe") return std::nullopt;
    }
    const std::optional<std::string_view> size = nextLine(file, at);
    if (!size || size->size() > 64) return std::nullopt;
    const std::string text(*size);
    int height = 0, width = 0, consumed = 0;
    if (std::sscanf(text.c_str(), "-Y %d +X %d%n", &height, &width, &consumed) != 2 ||
        consumed != static_cast<int>(text.size()) || width <= 0 || height <= 0)
        return std::nullopt;
    return RadianceHeader{width, height, at};
}

std::vector<float> decodeRadiance(std::span<const std::uint8_t> file, const RadianceHeader& header,
                                  const std::string& path) {
    const std::size_t width = static_cast<std::size_t>(header.width), height = static_cast<std::size_t>(header.height);
    std::vector<float> rgb(width * height * 3);
    std::size_t at = header.dataOffset;
    const auto fail = [&](const std::string& why) -> void {
        throw InputError(path + ": cannot decode: " + why);
    };
    const auto flat = [&](std::size_t firstPixel) {
        const std::size_t pixels = width * height - firstPixel;
        if (file.size() - at < pixels * 4)
            fail("the pixels end at byte " + std::to_string(file.size()) + ", " + std::to_string(pixels * 4 + at) +
                 " expected");
        for (std::size_t i = 0; i < pixels; ++i) toFloat(file.data() + at + 4 * i, rgb.data() + 3 * (firstPixel + i));
    };
    if (width < 8 || width > 0x7fff) {
        flat(0);
        return rgb;
    }
    std::vector<std::uint8_t> row(width * 4);
    for (std::size_t y = 0; y < height; ++y) {
        if (file.size() - at < 4) fail("row " + std::to_string(y) + " is cut short");
        const std::uint8_t* start = file.data() + at;
        if (start[0] != 2 || start[1] != 2 || (start[2] & 0x80)) {
            flat(y * width);  // not run-length encoded: flat from here to the end
            return rgb;
        }
        if ((static_cast<std::size_t>(start[2]) << 8 | start[3]) != width)
            fail("row " + std::to_string(y) + " says it is " + std::to_string(start[2] << 8 | start[3]) + " pixels wide, not " +
                 std::to_string(width));
        at += 4;
        for (int c = 0; c < 4; ++c) {
            std::uint8_t* channel = row.data() + c * width;
            for (std::size_t x = 0; x < width;) {
                if (at >= file.size()) fail("row " + std::to_string(y) + " is cut short");
                const unsigned count = file[at++];
                if (count > 128) {
                    const std::size_t n = count - 128;
                    if (x + n > width || at >= file.size()) fail("a run overflows row " + std::to_string(y));
                    std::memset(channel + x, file[at++], n);
                    x += n;
                } else {
                    if (count == 0 || x + count > width || file.size() - at < count)
                        fail("a run overflows row " + std::to_string(y));
                    std::memcpy(channel + x, file.data() + at, count);
                    at += count;
                    x += count;
                }
            }
        }
        for (std::size_t x = 0; x < width; ++x) {
            const std::uint8_t rgbe[4] = {row[x], row[width + x], row[2 * width + x], row[3 * width + x]};
            toFloat(rgbe, rgb.data() + 3 * (y * width + x));
        }
    }
    return rgb;
}

}  // namespace ohref::ref
