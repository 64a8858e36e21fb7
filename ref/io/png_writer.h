// ref/io/png_writer.h: 8-bit PNG encoding in memory, with zlib (which OpenEXR already loads), so
// that writing a frame's PNG needs no image library.
//
// The file is the signature, IHDR (8 bits a channel, colour type 6 RGBA or 2 RGB, no interlace),
// one IDAT and IEND: no time, text, gamma or offset chunk, so the same pixels give the same bytes.
// Each row is filtered with the one of PNG's five filters whose output has the smallest sum of
// absolute values as signed bytes (the heuristic libpng uses); the rows are then deflated in
// fixed bands of rows, each band its own deflate stream ended on a byte boundary (a full flush),
// concatenated into one zlib stream whose Adler-32 is combined from the bands'. The bands are
// compressed in parallel (ohref::parallelFor), and since the bands never depend on the thread
// count, neither do the bytes.
#pragma once

#include "raster/formats.h"
#include "raster/image.h"

#include <cstdint>
#include <vector>

namespace ohref::ref {

// `pixels` holds `height` rows of `width` pixels of `channels` bytes (3: RGB, 4: RGBA straight
// alpha), row 0 the top row. zlibLevel is zlib's 0..9.
std::vector<unsigned char> encodePng(const std::uint8_t* pixels, int width, int height, int channels, int zlibLevel);

// encodePng of an RGBA8 image at the level ohref writes its PNGs with. Level 3, measured on the
// default 1920x1080 frame: 0.58 MB in 134 ms of CPU, where level 6 takes 207 ms for 0.48 MB
// (the size libpng's default gave) and level 1 122 ms for 0.62 MB.
inline constexpr int kPngZlibLevel = 3;
std::vector<unsigned char> encodePng(const raster::Image<raster::Rgba8>& image);

}  // namespace ohref::ref
