// ref/scene/texture_file.h: one encoded image (PNG, JPEG or KTX2) into a scene Texture
// (docs/scene.md "Textures" and "KTX2"), for glTF images and `ohref texture`.
//
// PNG and JPEG decode through stb_image (tinygltf::LoadImageData) to RGBA8: grey, grey+alpha
// and RGB expanded, 16 bits rounded; the frame builds their mip chains per colour space. A KTX2
// (ref/io/ktx2.h) keeps the file's own levels, each decoded to linear float as the GPU samples
// its format: BC7 through OpenImageIO (ref/io/bc_decode.h), then sRGB rgb through the exact
// 256-entry table and alpha byte / 255 (BC7_SRGB, the same per-texel decode a PNG gets in an
// sRGB slot) or every channel byte / 255 (BC7_UNORM); BC5 as the specification's float (blue
// 0, alpha 1). Sizes above ref/scene/limits.h are refused before decoding, from the PNG/JPEG
// header or the KTX2 header. Errors are InputError naming `place`.
#pragma once

#include "ref/scene/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ohref::ref {

// Decodes `bytes` (PNG, JPEG or KTX2, told apart by their first bytes) into a Texture named `name`.
Texture decodeTexture(const std::vector<unsigned char>& bytes, const std::string& place, const std::string& name);

// The same from a file (a regular file within kMaxEncodedImageBytes; ref/io/input_file.h).
Texture readTextureFile(const std::string& path);

}  // namespace ohref::ref
