// shading/texture.h: 2D textures as GL / GLES 3.0 samples them: decode, mip chain, wrap,
// filtering and LOD (docs/pipeline.md §5.4 "textures"; docs/algorithms.md §7.4, §7.5, §7.6, §9.10).
//
// makeTexture decodes every texel to linear float RGBA before anything is filtered (sRGB
// through shading/color.h's exact 256-entry table, alpha and linear data as byte / 255), then
// builds the full mip chain down to 1×1 with a 2×2 box filter in linear space. sampleGrad picks
// the level from UV derivatives (isotropic ρ of §7.4, no LOD bias, no weight quantization:
// §9.10); sampleLod takes λ directly (textureLod). UV (0,0) is the top-left of the image, as in
// glTF: image row 0 is v = 0, so the texel row is floor(v·H) with no flip.
//
// Decisions GL leaves open, fixed here:
// - Odd sizes: level l+1 is max(1, floor(W_l/2)) × max(1, floor(H_l/2)); its texel (x, y) is
//   the mean of the 2×2 block of level l starting at (2x, 2y), with coordinates clamped to level
//   l (so a trailing odd column or row is dropped, and a 1-wide level averages a texel with
//   itself). The sum is (t00 + t10 + t01 + t11) · 0.25 in float, in that order.
// - Mipmap-nearest modes select level ceil(λ + 0.5) − 1 for λ > 0.5 and level 0 otherwise (the
//   GL ES 3.0 §3.8.10 formula: round to nearest, ties to the lower level), clamped to the last.
// - The magnification switch-over is GL's c: λ ≤ 0.5 when the mag filter is LINEAR and the min
//   filter is NEAREST_MIPMAP_NEAREST or NEAREST_MIPMAP_LINEAR, λ ≤ 0 otherwise.
//
// KHR_texture_transform (applyTextureTransform) is here too, as plain math on UVs: which slot
// uses which transform is the caller's business. Not here: cube maps, anisotropic filtering,
// LOD bias or clamps, depth comparison; this unit knows no glTF (ref/ maps its enums).
#pragma once

#include "raster/image.h"

#include <glm/glm.hpp>

#include <vector>

namespace ohref::shading {

enum class WrapMode { Repeat, ClampToEdge, MirroredRepeat };
enum class MinFilter {
    Nearest,
    Linear,
    NearestMipmapNearest,
    LinearMipmapNearest,
    NearestMipmapLinear,
    LinearMipmapLinear,
};

struct SamplerState {
    WrapMode wrapS = WrapMode::Repeat;
    WrapMode wrapT = WrapMode::Repeat;
    bool magLinear = true;  // false: NEAREST
    MinFilter minFilter = MinFilter::LinearMipmapLinear;
};

// Linear float RGBA per mip level, level 0 first, down to 1×1. `sizes[l]` is (W_l, H_l) as
// floats, precomputed for the sampling loop; makeTexture fills both.
struct Texture2D {
    std::vector<raster::Image<raster::Rgba32f>> levels;
    std::vector<glm::vec2> sizes;
    int maxLevel() const { return static_cast<int>(levels.size()) - 1; }
};

// Decodes `image` (sRGB: rgb via srgb8ToLinear, alpha byte / 255; linear: every channel
// byte / 255) and builds the full mip chain. Throws std::invalid_argument for an empty image.
Texture2D makeTexture(const raster::Image<raster::Rgba8>& image, bool srgb);

// The same chain from linear float data already decoded (environments, tests).
Texture2D makeTexture(raster::Image<raster::Rgba32f> level0);

// The per-texel decode of makeTexture alone (no mips): sRGB rgb via srgb8ToLinear and alpha
// byte / 255, or every channel byte / 255.
raster::Image<raster::Rgba32f> decodeTexels(const raster::Image<raster::Rgba8>& image, bool srgb);

// A texture of the given levels as they are, none generated (KTX2: the file's own levels).
// Level l must be max(1, floor(W/2^l)) × max(1, floor(H/2^l)) of level 0, and there may be
// fewer levels than the full chain: the sampler then clamps the level of detail to the last
// one, as GL does with TEXTURE_MAX_LEVEL = levels − 1. Throws std::invalid_argument otherwise.
Texture2D makeTextureFromLevels(std::vector<raster::Image<raster::Rgba32f>> levels);

// The 2×2 box reduction of one level into the next (sizes and odd-size rule above).
raster::Image<raster::Rgba32f> downsampleBox(const raster::Image<raster::Rgba32f>& level);

// docs/algorithms.md §7.4: λ = log2(ρ), ρ = max(|∂uv/∂x|, |∂uv/∂y|) in texels of level 0, no bias.
// -inf when both derivatives are zero (magnification).
float textureLod(const Texture2D& tex, glm::vec2 dUVdx, glm::vec2 dUVdy);

// texture(): the level (or levels) and filter chosen from λ = textureLod(dUVdx, dUVdy).
glm::vec4 sampleGrad(const Texture2D& tex, const SamplerState& sampler, glm::vec2 uv, glm::vec2 dUVdx, glm::vec2 dUVdy);

// textureLod(): as sampleGrad with λ given (no derivatives).
glm::vec4 sampleLod(const Texture2D& tex, const SamplerState& sampler, glm::vec2 uv, float lod);

// One level, one filter (docs/algorithms.md §7.5); the building blocks of the two above.
glm::vec4 sampleNearest(const Texture2D& tex, int level, WrapMode wrapS, WrapMode wrapT, glm::vec2 uv);
glm::vec4 sampleBilinear(const Texture2D& tex, int level, WrapMode wrapS, WrapMode wrapT, glm::vec2 uv);

// Texel index i wrapped into [0, size) (GL ES 3.0 table 3.20).
int wrapTexel(int i, int size, WrapMode mode);

// KHR_texture_transform, uv' = T·R·S·uv, precomputed for a material slot. The rotation is the
// extension's prose ("rotate the UVs counter-clockwise", in UV space with v down):
//   u' = cos·u + sin·v,  v' = −sin·u + cos·v
// which is what the sample model (TextureTransformTest's green marker), Babylon.js, three.js
// and Blender implement; the GLSL listing in the extension has the opposite sign (glTF issue
// #1563, still open). Evaluated in float as S, then R, then T.
struct TextureTransform {
    glm::vec2 offset{0.0f};
    float cosRotation = 1.0f;
    float sinRotation = 0.0f;
    glm::vec2 scale{1.0f};
};

TextureTransform makeTextureTransform(glm::vec2 offset, float rotation, glm::vec2 scale);
glm::vec2 applyTextureTransform(const TextureTransform& t, glm::vec2 uv);
// The linear part (R·S) only, for UV derivatives.
glm::vec2 applyTextureTransformToDerivative(const TextureTransform& t, glm::vec2 dUV);

glm::vec2 applyTextureTransform(glm::vec2 uv, glm::vec2 offset, float rotation, glm::vec2 scale);
glm::vec2 applyTextureTransformToDerivative(glm::vec2 dUV, float rotation, glm::vec2 scale);

}  // namespace ohref::shading
