// shading/cubemap.h: GLES 3.0 cube maps on the CPU — face selection, seamless trilinear lookups,
// and the conversion of an equirectangular environment into a mipmapped cube.
//
// docs/algorithms.md §7.5 (face selection with ties x > y > z, bilinear, trilinear, level sizes),
// §9.8 (equirect mapping u = 0.5 + atan2(d.z, d.x)/(2π), v = acos(d.y)/π from the top row;
// bilinear fetches with u REPEAT and v CLAMP; full box mip chain). GLES 3.0 always filters cube
// maps seamlessly; how is up to the GPU. The reference's rule (the usual one): a bilinear
// footprint texel whose index falls outside [0, size) is replaced by the texel of the adjacent
// face that contains that texel centre's direction — the centre (i + 0.5, j + 0.5) is turned into
// a direction on the face's plane (outside the face square), the face is re-selected for it and
// its texel is floor(s·W), floor(t·W). Across an edge this is exactly the neighbouring texel; at a
// corner (both indices outside) the missing fourth texel becomes the corner texel of one of the
// three meeting faces (the one the tie order picks).
//
// Storage: faces[f][level] is an Image<Rgb32f> with x along s and row j along t (row 0 = t = 0),
// face order +X, −X, +Y, −Y, +Z, −Z (GL_TEXTURE_CUBE_MAP_POSITIVE_X + f). Values are what the GPU
// holds: the converters here round every stored texel through fp16 (raster::Half, RGB16F).
//
// Not here: implicit-derivative LOD (callers pass λ, as textureLod does), anisotropy, weight
// quantization (docs/algorithms.md §9.10: none in the reference).
#pragma once

#include "raster/image.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ohref::shading {

enum CubeFace : int { kPosX = 0, kNegX = 1, kPosY = 2, kNegY = 3, kPosZ = 4, kNegZ = 5 };

struct CubeMap {
    int size = 0;    // level-0 face width = height
    int levels = 0;  // mip levels stored per face
    std::array<std::vector<raster::Image<raster::Rgb32f>>, 6> faces;  // faces[f][level]

    // docs/algorithms.md §7.5: W_l = max(1, floor(W/2^l)).
    int levelSize(int level) const { return (size >> level) > 0 ? (size >> level) : 1; }
};

// Number of levels of a full chain for a face of `size`: floor(log2(size)) + 1.
int fullMipLevels(int size);

// A cube of `size`² with `levels` levels per face, every texel zero.
CubeMap makeCubeMap(int size, int levels);

// The texel bytes makeCubeMap(size, levels) allocates: six faces, each level W_l², Rgb32f texels.
inline std::uint64_t cubeMapBytes(int size, int levels) {
    std::uint64_t texels = 0;
    for (int l = 0; l < levels; ++l) {
        const std::uint64_t s = static_cast<std::uint64_t>(std::max(1, size >> l));
        texels += s * s;
    }
    return 6 * texels * sizeof(raster::Rgb32f);
}

// docs/algorithms.md §7.5: the face of direction d (major axis, ties x > y > z) and its s, t in [0, 1].
// Inline (below): it is in the innermost loop of the IBL convolutions.
int selectFace(glm::vec3 d, float& s, float& t);

// The inverse: the (unnormalised) direction of face coordinates sc = 2s − 1, tc = 2t − 1, also
// valid outside [−1, 1] (used for the seamless footprint).
glm::vec3 faceDirection(int face, float sc, float tc);

// The unit direction of the centre of texel (x, y) of a face at a level of width `levelSize`.
glm::vec3 texelDirection(int face, int x, int y, int levelSize);

// Seamless bilinear lookup of one level.
glm::vec3 sampleCubeLevel(const CubeMap& cube, glm::vec3 dir, int level);

// textureLod(cube, dir, lod) with LINEAR_MIPMAP_LINEAR: λ clamped to [0, levels − 1], seamless
// bilinear in floor(λ) and floor(λ) + 1 mixed by frac(λ) (GLSL mix order).
glm::vec3 sampleCube(const CubeMap& cube, glm::vec3 dir, float lod);

// The same lookups, faster, for the IBL convolutions: a read-only copy of a cube whose every face
// level carries a one-texel border filled by the seamless rule above (corners included), so a
// bilinear footprint never leaves the padded face and the inner loop has no branch. Same texels,
// same weights, same operation order: the results are the bits of sampleCubeLevel / sampleCube
// (tested).
class SeamlessCube {
  public:
    explicit SeamlessCube(const CubeMap& cube);
    int size() const { return size_; }
    int levels() const { return levels_; }
    glm::vec3 sampleLevel(glm::vec3 dir, int level) const;
    glm::vec3 sample(glm::vec3 dir, float lod) const;
    // The padded texels, RGB floats, and where face level (level, face) starts in them: padded
    // texel (i + 1, j + 1) of a level of width W is at offset + ((j + 1)·(W + 2) + i + 1)·3
    // (the vector lookups of shading/forward_simd.cpp).
    const float* texels() const { return texels_.data(); }
    std::size_t texelCount() const { return texels_.size(); }
    std::size_t offset(int level, int face) const { return offsets_[static_cast<std::size_t>(level) * 6 + face]; }

  private:
    glm::vec3 bilinear(int face, float s, float t, int level) const;
    int size_ = 0;
    int levels_ = 0;
    std::vector<float> texels_;          // RGB floats, (W + 2)² per face level
    std::vector<std::size_t> offsets_;   // into texels_, index level·6 + face
};

// docs/algorithms.md §9.8: bilinear lookup of an equirect (row 0 = top) in direction d (unit).
raster::Rgb32f sampleEquirect(const raster::Image<raster::Rgb32f>& equirect, glm::vec3 d);

// docs/algorithms.md §9.8: render the equirect into a size² RGB16F cube (one bilinear fetch at each
// texel centre's direction) and build the full box mip chain (glGenerateMipmap).
CubeMap equirectToCube(const raster::Image<raster::Rgb32f>& equirect, int size);

// Level l + 1 = the 2×2 box average of level l, ((a + b) + (c + d))·0.25, stored as fp16, for
// every level after 0.
void generateBoxMips(CubeMap& cube);

// Rounds a float through RGB16F storage (raster::halfStore()).
raster::Rgb32f roundToRgb16f(glm::vec3 v);


// ---- Inline definitions of the hot lookups ----

namespace detail {

// floor(x) for the texel coordinates here (|x| < 2^23, so the int conversion is exact). Same value
// as std::floor, which without SSE4.1 is a libm call in the innermost loop of the convolutions.
inline float floorSmall(float x) {
    const float t = static_cast<float>(static_cast<int>(x));
    return t > x ? t - 1.0f : t;
}

// GLSL mix(x, y, a) = x·(1 − a) + y·a.
inline glm::vec3 mixVec(glm::vec3 x, glm::vec3 y, float a) { return (x * (1.0f - a)) + (y * a); }

}  // namespace detail

// docs/algorithms.md §7.5: major axis ma = max |component| with ties x > y > z; s = ½(sc/|ma| + 1),
// t = ½(tc/|ma| + 1) with the table's sc, tc per face.
inline int selectFace(glm::vec3 d, float& s, float& t) {
    const float ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
    int face;
    float sc, tc, ma;
    if (ax >= ay && ax >= az) {
        face = d.x >= 0.0f ? kPosX : kNegX;
        sc = d.x >= 0.0f ? -d.z : d.z;
        tc = -d.y;
        ma = ax;
    } else if (ay >= az) {
        face = d.y >= 0.0f ? kPosY : kNegY;
        sc = d.x;
        tc = d.y >= 0.0f ? d.z : -d.z;
        ma = ay;
    } else {
        face = d.z >= 0.0f ? kPosZ : kNegZ;
        sc = d.z >= 0.0f ? d.x : -d.x;
        tc = -d.y;
        ma = az;
    }
    s = 0.5f * ((sc / ma) + 1.0f);
    t = 0.5f * ((tc / ma) + 1.0f);
    return face;
}

// bilinearFace on the padded face: i0, j0 ∈ [−1, W − 1] for s, t ∈ [0, 1], so i0 + 1 and i0 + 2
// are inside the (W + 2)² padded face.
inline glm::vec3 SeamlessCube::bilinear(int face, float s, float t, int level) const {
    const int W = (size_ >> level) > 0 ? (size_ >> level) : 1;
    const float x = (s * static_cast<float>(W)) - 0.5f;
    const float y = (t * static_cast<float>(W)) - 0.5f;
    const float fx = detail::floorSmall(x), fy = detail::floorSmall(y);
    const float a = x - fx, b = y - fy;
    const std::size_t stride = static_cast<std::size_t>(W + 2) * 3;
    const float* r0 = texels_.data() + offsets_[static_cast<std::size_t>(level) * 6 + face] +
                      static_cast<std::size_t>(static_cast<int>(fy) + 1) * stride +
                      static_cast<std::size_t>(static_cast<int>(fx) + 1) * 3;
    const float* r1 = r0 + stride;
    const glm::vec3 t00(r0[0], r0[1], r0[2]), t10(r0[3], r0[4], r0[5]);
    const glm::vec3 t01(r1[0], r1[1], r1[2]), t11(r1[3], r1[4], r1[5]);
    return detail::mixVec(detail::mixVec(t00, t10, a), detail::mixVec(t01, t11, a), b);
}

inline glm::vec3 SeamlessCube::sampleLevel(glm::vec3 dir, int level) const {
    float s = 0.0f, t = 0.0f;
    const int face = selectFace(dir, s, t);
    return bilinear(face, s, t, level);
}

// sampleCube's steps, on the padded faces.
inline glm::vec3 SeamlessCube::sample(glm::vec3 dir, float lod) const {
    const float lambda = std::clamp(lod, 0.0f, static_cast<float>(levels_ - 1));
    const float fl = detail::floorSmall(lambda);
    const int l0 = static_cast<int>(fl);
    const float frac = lambda - fl;
    float s = 0.0f, t = 0.0f;
    const int face = selectFace(dir, s, t);
    const glm::vec3 c0 = bilinear(face, s, t, l0);
    if (frac == 0.0f || l0 + 1 >= levels_) return c0;
    return detail::mixVec(c0, bilinear(face, s, t, l0 + 1), frac);
}

}  // namespace ohref::shading
