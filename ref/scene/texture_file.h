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

#include "ref/io/ktx2.h"
#include "ref/scene/scene.h"
#include "shading/texture.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ohref::ref {

// Decodes `bytes` (PNG, JPEG or KTX2, told apart by their first bytes) into a Texture named `name`.
Texture decodeTexture(const std::vector<unsigned char>& bytes, const std::string& place, const std::string& name);

// `image` as a KTX2 of `format` (145, 146 or 141, no supercompression) with the full mip chain
// down to 1×1, for `ohref export-scene --ktx2`. Level 0 is `image` itself; each further level is
// the frame's own 2×2 box filter (shading::downsampleBox) in linear float, as the frame builds a
// PNG's chain: BC7_SRGB decodes rgb through the sRGB table first and encodes each level back to
// 8-bit sRGB (rounded), the others filter byte / 255 and round back to 8 bits. Every level is then
// encoded by ohref's own encoders (ref/io/bc_encode.h; BC5 keeps red and green).
std::vector<std::uint8_t> encodeKtx2Texture(const raster::Image<raster::Rgba8>& image, Ktx2Format format);

// The scene's textures as KTX2 by the slot that uses them, each decoded as a loaded KTX2 is
// (what `export-scene --ktx2` writes and the job key "textures": "ktx2" renders): base colour and
// emissive BC7_SRGB, metallic-roughness and occlusion BC7_UNORM, normal maps BC5_UNORM, every
// one encoded by encodeKtx2Texture from the texture's 8-bit image. One texture per (texture,
// format) the materials use, in texture order and then BC7_SRGB, BC7_UNORM, BC5_UNORM, and the
// material slots renumbered: a texture in slots of two formats becomes two. A texture already a
// KTX2 of the slot's format, one without texels (Texture::undecodable) and one no material uses
// are kept as they are.
void compressSceneTextures(Scene& scene);

// The levels the frame samples of `texture`: a KTX2's decoded levels as they are (its format
// decides the decode), else the mip chain shading::makeTexture builds from the 8-bit image
// (sRGB-decoded per texel when `srgb`). Throws InputError for a texture without texels
// (requireDecoded). What a GPU backend uploads so that it filters ohref's own texels.
shading::Texture2D referenceLevels(const Texture& texture, bool srgb);

// The same from a file (a regular file within kMaxEncodedImageBytes; ref/io/input_file.h).
Texture readTextureFile(const std::string& path);

}  // namespace ohref::ref
