// ref/io/bc_decode.h: BC7 and BC5 blocks decoded as the GPU samples them (docs/scene.md "KTX2").
//
// Both formats store 4×4 texel blocks of 16 bytes, row-major, blocks left to right and top to
// bottom; a level of W×H texels has ceil(W/4)·ceil(H/4) blocks, and the texels of a partial
// block beyond the level's edge are dropped.
//
// BC7 (BPTC, Khronos Data Format Specification): every texel is an exact 8-bit RGBA value, so
// the decode is exact in 8 bits. It goes through OpenImageIO 2.4's DDS reader (which embeds
// bcdec), in the image plugin loaded on first use (ref/io/image_library.h): the blocks are wrapped in an in-memory DDS with a DX10 header (DXGI_FORMAT_BC7_UNORM,
// 98) and read through an IOProxy, the DDS padded to whole blocks and cropped here. The sRGB
// variant has the same bytes; its decode to linear (per texel, before any filtering) is the
// caller's (ref/scene/texture_file.h), because OIIO 2.4 does not know DXGI 99.
//
// BC5 (RGTC, two BC4 channels): decoded here to float as the specification defines it, each
// channel's value in real arithmetic ((6·c0 + c1)/7 and so on) divided by 255 and rounded once
// to float; not through OIIO, whose decoder rounds each interpolated value to 8 bits first.
// Blue is 0 and alpha 1, as GL samples an RG texture.
#pragma once

#include "raster/image.h"

#include <cstdint>
#include <span>
#include <string>

namespace ohref::ref {

inline constexpr std::size_t kBcBlockBytes = 16;

// The bytes of a W×H level of 16-byte blocks.
std::uint64_t bcLevelBytes(std::uint64_t width, std::uint64_t height);

// Decodes a W×H BC7 level; `blocks` must hold exactly bcLevelBytes(W, H) bytes. Throws
// InputError naming `place` when OpenImageIO cannot decode it.
raster::Image<raster::Rgba8> decodeBc7(std::span<const std::uint8_t> blocks, int width, int height,
                                       const std::string& place);

// Decodes a W×H BC5 UNORM level (R and G in [0, 1], B 0, A 1); `blocks` as for decodeBc7.
raster::Image<raster::Rgba32f> decodeBc5(std::span<const std::uint8_t> blocks, int width, int height);

// One BC4 channel of a BC5 block (8 bytes): the 16 values, texel x + 4·y, in [0, 1].
void decodeBc4Unorm(const std::uint8_t* block8, float out[16]);

}  // namespace ohref::ref
