// ref/io/bc_encode.h: ohref's own BC7 and BC5 block encoders (docs/scene.md "KTX2 textures").
//
// Simple and deterministic, made for `ohref export-scene --ktx2`, not for quality: every block is
// encoded alone, the same input always gives the same bytes, and each choice is an exhaustive
// search over a small set measured by exact squared error against the 8-bit input.
//
// BC7: mode 6 only (one subset, RGBA endpoints of 7 bits plus one p-bit each, 4-bit indices).
// The candidate endpoint pairs are the corners of the block's per-channel min/max box on the
// eight diagonals that keep red ascending (green, blue and alpha each ascending or descending);
// for each, the four p-bit pairs are tried, every endpoint channel quantised
// to the nearest 7-bit value for that p-bit, and every texel takes the index whose decoded
// colour ((64 − w)·e0 + w·e1 + 32) >> 6 has the least squared RGBA error (lowest index on a
// tie). The pair of least total error wins (the first on a tie). Texel 0's index must have its
// top bit clear (the anchor); when it does not, the endpoints are swapped and every index
// inverted, which decodes to the same texels.
//
// BC5: each channel a BC4 block in its 8-value mode, endpoint 0 the block's max and endpoint 1 its
// min (a flat block stores max = min, whose 6-value mode decodes the same for index 0); each
// texel takes the index of the least |value − texel| in the specification's real arithmetic
// (lowest index on a tie).
//
// Blocks are laid out as the decoder reads them (ref/io/bc_decode.h): left to right, top to
// bottom; a partial block at the right or bottom edge repeats the level's last column / row.
#pragma once

#include "raster/image.h"

#include <cstdint>
#include <vector>

namespace ohref::ref {

// One 4×4 BC7 mode-6 block from 16 texels (x + 4·y).
void encodeBc7Block(const raster::Rgba8 texels[16], std::uint8_t out[16]);

// One BC4 UNORM block (8 bytes) from 16 channel values (x + 4·y).
void encodeBc4Block(const std::uint8_t values[16], std::uint8_t out[8]);

// A whole level: ceil(W/4)·ceil(H/4) blocks of 16 bytes.
std::vector<std::uint8_t> encodeBc7(const raster::Image<raster::Rgba8>& image);
// BC5 of the image's red and green (blue and alpha are not stored).
std::vector<std::uint8_t> encodeBc5(const raster::Image<raster::Rgba8>& image);

}  // namespace ohref::ref
