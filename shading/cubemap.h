// shading/cubemap.h: GLES 3.0 cube maps on the CPU — face selection, seamless trilinear lookups,
// and the conversion of an equirectangular environment into a mipmapped cube.
//
// ALGORITHMS.md §7.5 (face selection with ties x > y > z, bilinear, trilinear, level sizes),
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
// quantization (ALGORITHMS.md §9.10: none in the reference).
#pragma once

#include "raster/image.h"

#include <glm/glm.hpp>

#include <array>
#include <vector>

namespace ohref::shading {

enum CubeFace : int { kPosX = 0, kNegX = 1, kPosY = 2, kNegY = 3, kPosZ = 4, kNegZ = 5 };

struct CubeMap {
    int size = 0;    // level-0 face width = height
    int levels = 0;  // mip levels stored per face
    std::array<std::vector<raster::Image<raster::Rgb32f>>, 6> faces;  // faces[f][level]

    // ALGORITHMS.md §7.5: W_l = max(1, floor(W/2^l)).
    int levelSize(int level) const { return (size >> level) > 0 ? (size >> level) : 1; }
};

// Number of levels of a full chain for a face of `size`: floor(log2(size)) + 1.
int fullMipLevels(int size);

// A cube of `size`² with `levels` levels per face, every texel zero.
CubeMap makeCubeMap(int size, int levels);

// ALGORITHMS.md §7.5: the face of direction d (major axis, ties x > y > z) and its s, t in [0, 1].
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

  private:
    glm::vec3 bilinear(int face, float s, float t, int level) const;
    int size_ = 0;
    int levels_ = 0;
    std::vector<float> texels_;          // RGB floats, (W + 2)² per face level
    std::vector<std::size_t> offsets_;   // into texels_, index level·6 + face
};

// ALGORITHMS.md §9.8: bilinear lookup of an equirect (row 0 = top) in direction d (unit).
raster::Rgb32f sampleEquirect(const raster::Image<raster::Rgb32f>& equirect, glm::vec3 d);

// ALGORITHMS.md §9.8: render the equirect into a size² RGB16F cube (one bilinear fetch at each
// texel centre's direction) and build the full box mip chain (glGenerateMipmap).
CubeMap equirectToCube(const raster::Image<raster::Rgb32f>& equirect, int size);

// Level l + 1 = the 2×2 box average of level l, ((a + b) + (c + d))·0.25, stored as fp16, for
// every level after 0.
void generateBoxMips(CubeMap& cube);

// Rounds a float through RGB16F storage (kHalfRounding).
raster::Rgb32f roundToRgb16f(glm::vec3 v);

}  // namespace ohref::shading
