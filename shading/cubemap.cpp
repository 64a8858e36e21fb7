#include "shading/cubemap.h"

#include "raster/formats.h"
#include "raster/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>

namespace ohref::shading {

namespace {

using detail::floorSmall;
using detail::mixVec;

// π as the IBL shaders write it (3.14159265359; the same float as 3.14159265f).
constexpr float kIblPi = 3.14159265359f;

glm::vec3 toVec(const raster::Rgb32f& c) { return {c.r, c.g, c.b}; }



// One texel of a level; an index outside [0, W) is resolved on the adjacent face (header).
glm::vec3 texelSeamless(const CubeMap& cube, int face, int level, int W, int i, int j) {
    if (i >= 0 && i < W && j >= 0 && j < W) return toVec(cube.faces[face][level](i, j));
    const float sc = ((2.0f * (static_cast<float>(i) + 0.5f)) / static_cast<float>(W)) - 1.0f;
    const float tc = ((2.0f * (static_cast<float>(j) + 0.5f)) / static_cast<float>(W)) - 1.0f;
    float s = 0.0f, t = 0.0f;
    const int f = selectFace(faceDirection(face, sc, tc), s, t);
    const int i2 = std::clamp(static_cast<int>(floorSmall(s * static_cast<float>(W))), 0, W - 1);
    const int j2 = std::clamp(static_cast<int>(floorSmall(t * static_cast<float>(W))), 0, W - 1);
    return toVec(cube.faces[f][level](i2, j2));
}

// docs/algorithms.md §7.5 bilinear on one face: x = s·W − 0.5, i0 = floor(x), α = frac(x), same in t.
glm::vec3 bilinearFace(const CubeMap& cube, int face, float s, float t, int level) {
    const int W = cube.levelSize(level);
    const float x = (s * static_cast<float>(W)) - 0.5f;
    const float y = (t * static_cast<float>(W)) - 0.5f;
    const float fx = floorSmall(x), fy = floorSmall(y);
    const float a = x - fx, b = y - fy;
    const int i0 = static_cast<int>(fx), j0 = static_cast<int>(fy);
    glm::vec3 t00, t10, t01, t11;
    if (i0 >= 0 && i0 + 1 < W && j0 >= 0 && j0 + 1 < W) {
        // Fast path: the footprint lies inside the face.
        const raster::Image<raster::Rgb32f>& img = cube.faces[face][level];
        t00 = toVec(img(i0, j0));
        t10 = toVec(img(i0 + 1, j0));
        t01 = toVec(img(i0, j0 + 1));
        t11 = toVec(img(i0 + 1, j0 + 1));
    } else {
        t00 = texelSeamless(cube, face, level, W, i0, j0);
        t10 = texelSeamless(cube, face, level, W, i0 + 1, j0);
        t01 = texelSeamless(cube, face, level, W, i0, j0 + 1);
        t11 = texelSeamless(cube, face, level, W, i0 + 1, j0 + 1);
    }
    return mixVec(mixVec(t00, t10, a), mixVec(t01, t11, a), b);
}

}  // namespace

int fullMipLevels(int size) {
    int levels = 1;
    while ((size >> levels) > 0) ++levels;
    return levels;
}

CubeMap makeCubeMap(int size, int levels) {
    CubeMap cube;
    cube.size = size;
    cube.levels = levels;
    for (auto& face : cube.faces) {
        face.reserve(static_cast<std::size_t>(levels));
        for (int l = 0; l < levels; ++l) face.emplace_back(cube.levelSize(l), cube.levelSize(l));
    }
    return cube;
}


// The §7.5 table solved for the direction with |ma| = 1.
glm::vec3 faceDirection(int face, float sc, float tc) {
    switch (face) {
        case kPosX: return {1.0f, -tc, -sc};
        case kNegX: return {-1.0f, -tc, sc};
        case kPosY: return {sc, 1.0f, tc};
        case kNegY: return {sc, -1.0f, -tc};
        case kPosZ: return {sc, -tc, 1.0f};
        default: return {-sc, -tc, -1.0f};
    }
}

glm::vec3 texelDirection(int face, int x, int y, int levelSize) {
    const float W = static_cast<float>(levelSize);
    const float sc = ((2.0f * (static_cast<float>(x) + 0.5f)) / W) - 1.0f;
    const float tc = ((2.0f * (static_cast<float>(y) + 0.5f)) / W) - 1.0f;
    return glm::normalize(faceDirection(face, sc, tc));
}

glm::vec3 sampleCubeLevel(const CubeMap& cube, glm::vec3 dir, int level) {
    float s = 0.0f, t = 0.0f;
    const int face = selectFace(dir, s, t);
    return bilinearFace(cube, face, s, t, level);
}

// docs/algorithms.md §7.5 trilinear. The face and (s, t) are the same in both levels (one direction),
// so they are selected once. frac(λ) = 0 skips the upper level: mix(c0, c1, 0) = c0·1 + c1·0 = c0
// exactly for finite c1, so the result is the same bits.
glm::vec3 sampleCube(const CubeMap& cube, glm::vec3 dir, float lod) {
    const float lambda = std::clamp(lod, 0.0f, static_cast<float>(cube.levels - 1));
    const float fl = floorSmall(lambda);
    const int l0 = static_cast<int>(fl);
    const float frac = lambda - fl;
    float s = 0.0f, t = 0.0f;
    const int face = selectFace(dir, s, t);
    const glm::vec3 c0 = bilinearFace(cube, face, s, t, l0);
    if (frac == 0.0f || l0 + 1 >= cube.levels) return c0;
    return mixVec(c0, bilinearFace(cube, face, s, t, l0 + 1), frac);
}

SeamlessCube::SeamlessCube(const CubeMap& cube) : size_(cube.size), levels_(cube.levels) {
    std::size_t total = 0;
    offsets_.resize(static_cast<std::size_t>(levels_) * 6);
    for (int l = 0; l < levels_; ++l)
        for (int f = 0; f < 6; ++f) {
            offsets_[static_cast<std::size_t>(l) * 6 + f] = total;
            const std::size_t Wp = static_cast<std::size_t>(cube.levelSize(l)) + 2;
            total += Wp * Wp * 3;
        }
    texels_.resize(total);
    // Padded texel (i + 1, j + 1) holds texelSeamless(i, j) for i, j in [−1, W].
    for (int l = 0; l < levels_; ++l) {
        const int W = cube.levelSize(l);
        for (int f = 0; f < 6; ++f) {
            float* p = texels_.data() + offsets_[static_cast<std::size_t>(l) * 6 + f];
            for (int j = -1; j <= W; ++j)
                for (int i = -1; i <= W; ++i) {
                    const glm::vec3 c = texelSeamless(cube, f, l, W, i, j);
                    float* q = p + (static_cast<std::size_t>(j + 1) * (W + 2) + (i + 1)) * 3;
                    q[0] = c.x;
                    q[1] = c.y;
                    q[2] = c.z;
                }
        }
    }
}


// docs/algorithms.md §9.8: u = 0.5 + atan2(d.z, d.x)/(2π) (REPEAT), v = acos(d.y)/π from the top row
// (CLAMP_TO_EDGE), bilinear per §7.5. atan2f/acosf come from the C library (glibc's are the same
// bits for g++ and clang++ builds on one machine).
raster::Rgb32f sampleEquirect(const raster::Image<raster::Rgb32f>& equirect, glm::vec3 d) {
    const int W = equirect.width, H = equirect.height;
    const float u = 0.5f + (std::atan2(d.z, d.x) / (2.0f * kIblPi));
    const float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / kIblPi;
    const float x = (u * static_cast<float>(W)) - 0.5f;
    const float y = (v * static_cast<float>(H)) - 0.5f;
    const float fx = floorSmall(x), fy = floorSmall(y);
    const float a = x - fx, b = y - fy;
    const int i0 = static_cast<int>(fx), j0 = static_cast<int>(fy);
    const int ia = ((i0 % W) + W) % W, ib = (((i0 + 1) % W) + W) % W;
    const int ja = std::clamp(j0, 0, H - 1), jb = std::clamp(j0 + 1, 0, H - 1);
    const glm::vec3 top = mixVec(toVec(equirect(ia, ja)), toVec(equirect(ib, ja)), a);
    const glm::vec3 bottom = mixVec(toVec(equirect(ia, jb)), toVec(equirect(ib, jb)), a);
    const glm::vec3 c = mixVec(top, bottom, b);
    return {c.x, c.y, c.z};
}

raster::Rgb32f roundToRgb16f(glm::vec3 v) {
    return {raster::Half::fromFloat(v.x).toFloat(), raster::Half::fromFloat(v.y).toFloat(),
            raster::Half::fromFloat(v.z).toFloat()};
}

CubeMap equirectToCube(const raster::Image<raster::Rgb32f>& equirect, int size) {
    CubeMap cube = makeCubeMap(size, fullMipLevels(size));
    // One task per (face, row): each texel has one writer (docs/architecture.md §7).
    ohref::parallelFor(
        tbb::blocked_range<int>(0, 6 * size, 4),
        [&](const tbb::blocked_range<int>& r) {
            for (int fy = r.begin(); fy != r.end(); ++fy) {
                const int face = fy / size, y = fy % size;
                raster::Image<raster::Rgb32f>& img = cube.faces[face][0];
                for (int x = 0; x < size; ++x)
                    img(x, y) = roundToRgb16f(toVec(sampleEquirect(equirect, texelDirection(face, x, y, size))));
            }
        },
        tbb::simple_partitioner());
    generateBoxMips(cube);
    return cube;
}

void generateBoxMips(CubeMap& cube) {
    for (int l = 1; l < cube.levels; ++l) {
        const int W = cube.levelSize(l), Wp = cube.levelSize(l - 1);
        ohref::parallelFor(
            tbb::blocked_range<int>(0, 6 * W, 8),
            [&](const tbb::blocked_range<int>& r) {
                for (int fy = r.begin(); fy != r.end(); ++fy) {
                    const int face = fy / W, y = fy % W;
                    const raster::Image<raster::Rgb32f>& src = cube.faces[face][l - 1];
                    raster::Image<raster::Rgb32f>& dst = cube.faces[face][l];
                    const int y0 = std::min(2 * y, Wp - 1), y1 = std::min(2 * y + 1, Wp - 1);
                    for (int x = 0; x < W; ++x) {
                        const int x0 = std::min(2 * x, Wp - 1), x1 = std::min(2 * x + 1, Wp - 1);
                        const glm::vec3 sum = (toVec(src(x0, y0)) + toVec(src(x1, y0))) +
                                              (toVec(src(x0, y1)) + toVec(src(x1, y1)));
                        dst(x, y) = roundToRgb16f(sum * 0.25f);
                    }
                }
            },
            tbb::simple_partitioner());
    }
}

}  // namespace ohref::shading
