// ref/io/ktx2.h: the KTX 2.0 container, read and checked (docs/scene.md "KTX2").
//
// What is read: the identifier, the header, the level index and the data format descriptor
// (DFD) of a 2D texture (pixelDepth 0, layerCount 0, faceCount 1) whose vkFormat is
// 145 BC7_UNORM_BLOCK, 146 BC7_SRGB_BLOCK or 141 BC5_UNORM_BLOCK, with supercompressionScheme
// 0 (none) or 2 (Zstandard, each level one zstd frame). The file's own levels are returned,
// level 0 (the largest) first, as their block bytes; none is ever generated (levelCount 0, "the
// loader may generate mipmaps", is read as its one stored level). The DFD must agree with
// vkFormat: colour model BC7 (134) or RGTC/BC5 (132), 4×4 blocks of 16 bytes, and the transfer
// function sRGB (2) for 146, linear (1) for 145 and 141. The key/value data is not read (row 0
// is the top row, KTXorientation's default "rd").
//
// Every size is checked before anything is allocated: width, height and their product against
// the caller's limits, levelCount against the full chain, every byte offset and length against
// the file, each level's length against its block bytes, and a zstd frame's declared content
// size against the level's. Basis Universal data (supercompressionScheme 1, BasisLZ, or
// vkFormat 0 with an ETC1S or UASTC DFD) is refused with the way out: transcode it to BC7/BC5
// offline. Every failure is an InputError "<place>: <field>: <problem>".
#pragma once

#include "ref/io/error.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ohref::ref {

enum class Ktx2Format { Bc7Unorm, Bc7Srgb, Bc5Unorm };

// "BC7_UNORM", "BC7_SRGB", "BC5_UNORM".
const char* ktx2FormatName(Ktx2Format format);

struct Ktx2Limits {
    std::uint64_t maxSide = 0;    // texels, width or height
    std::uint64_t maxPixels = 0;  // width × height
};

struct Ktx2Level {
    int width = 0, height = 0;
    std::vector<std::uint8_t> blocks;  // ceil(W/4)·ceil(H/4) blocks of 16 bytes, decompressed
};

struct Ktx2Texture {
    Ktx2Format format = Ktx2Format::Bc7Unorm;
    std::uint32_t vkFormat = 0;
    std::uint32_t supercompression = 0;  // 0 none, 2 Zstandard
    std::uint32_t levelCountField = 0;   // the header's levelCount (0: one stored level)
    std::vector<Ktx2Level> levels;       // level 0 first
};

// A well-formed KTX2 that ohref does not decode: Basis Universal data, another vkFormat or
// supercompression, a 3D, array, cube or 1D texture. A glTF image of that kind loads without
// texels (Texture::undecodable) and is refused only where shaded; a malformed file (truncated,
// inconsistent, above the limits) is a plain InputError at once.
class Ktx2Unsupported : public InputError {
  public:
    using InputError::InputError;
};

// Whether `bytes` start with the KTX 2.0 identifier («KTX 20»\r\n\x1A\n).
bool isKtx2(std::span<const std::uint8_t> bytes);

// Whether `bytes` are a KTX2 whose header names what readKtx2 decodes (vkFormat 145, 146 or
// 141, supercompressionScheme 0 or 2, a 2D texture); the rest of the file is not checked.
bool ktx2Decodable(std::span<const std::uint8_t> bytes);

// Writes a KTX2 file that readKtx2 reads back as given: vkFormat 145, 146 or 141, typeSize 1,
// a 2D texture of levels.size() levels (level 0 first here, stored smallest first in the file as
// KTX2 lays them out, each at a multiple of 16 bytes), supercompressionScheme 0, no key/value or
// supercompression global data, and a basic DFD (colour model 134 BC7 with one 128-bit sample,
// or 132 BC5 with a 64-bit red and a 64-bit green sample; BT.709 primaries; transfer 2 sRGB for
// 146, 1 linear otherwise; 4×4 blocks, bytesPlane0 16). Level l must be max(1, W >> l) ×
// max(1, H >> l) and hold its block bytes (bcLevelBytes) — a programming error otherwise.
std::vector<std::uint8_t> writeKtx2(Ktx2Format format, const std::vector<Ktx2Level>& levels);

// Reads and checks a KTX2 file; `place` names it in errors (a path, or "<gltf>: image N").
Ktx2Texture readKtx2(std::span<const std::uint8_t> bytes, const std::string& place, const Ktx2Limits& limits);

}  // namespace ohref::ref
