#include "shading/cubemap.h"

#include "raster/formats.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ohref::shading {
namespace {

// A cube whose every texel (all levels) holds f(texel centre direction), not rounded.
template <class F>
CubeMap cubeOf(int size, int levels, const F& f) {
    CubeMap cube = makeCubeMap(size, levels);
    for (int face = 0; face < 6; ++face)
        for (int l = 0; l < levels; ++l) {
            const int W = cube.levelSize(l);
            for (int y = 0; y < W; ++y)
                for (int x = 0; x < W; ++x) {
                    const glm::vec3 c = f(texelDirection(face, x, y, W), l);
                    cube.faces[face][l](x, y) = {c.x, c.y, c.z};
                }
        }
    return cube;
}

// docs/algorithms.md §7.5 face selection test values.
TEST(CubeMap, SelectFaceTestValues) {
    float s = 0.0f, t = 0.0f;
    EXPECT_EQ(selectFace({1.0f, 0.2f, -0.4f}, s, t), kPosX);
    EXPECT_NEAR(s, 0.7f, 1e-6f);
    EXPECT_NEAR(t, 0.4f, 1e-6f);
    EXPECT_EQ(selectFace({0.1f, -1.0f, 0.5f}, s, t), kNegY);
    EXPECT_NEAR(s, 0.55f, 1e-6f);
    EXPECT_NEAR(t, 0.25f, 1e-6f);
    EXPECT_EQ(selectFace({-0.3f, 0.2f, -0.9f}, s, t), kNegZ);
    EXPECT_NEAR(s, 0.666667f, 1e-6f);
    EXPECT_NEAR(t, 0.388889f, 1e-6f);
}

// docs/algorithms.md §7.5: ties in the major axis go x > y > z.
TEST(CubeMap, SelectFaceTiesPreferXThenY) {
    float s = 0.0f, t = 0.0f;
    EXPECT_EQ(selectFace({1.0f, 1.0f, 1.0f}, s, t), kPosX);
    EXPECT_EQ(selectFace({0.0f, -1.0f, 1.0f}, s, t), kNegY);
    EXPECT_EQ(selectFace({-0.5f, 0.5f, -0.5f}, s, t), kNegX);
}

// faceDirection inverts the §7.5 table on every face.
TEST(CubeMap, FaceDirectionInvertsSelectFace) {
    for (int face = 0; face < 6; ++face)
        for (float sc : {-0.9f, -0.25f, 0.0f, 0.5f, 0.75f})
            for (float tc : {-0.6f, 0.0f, 0.3f, 0.9f}) {
                float s = 0.0f, t = 0.0f;
                ASSERT_EQ(selectFace(faceDirection(face, sc, tc), s, t), face) << sc << " " << tc;
                EXPECT_NEAR(s, 0.5f * (sc + 1.0f), 1e-6f);
                EXPECT_NEAR(t, 0.5f * (tc + 1.0f), 1e-6f);
            }
}

// GLES 3.0 seamless filtering: on a smooth function of direction, directions just either side of
// every face edge give nearly the same value. Clamping at the edge would differ by ~0.1 here
// (8² faces, f = the direction itself: half a texel of gradient on each side).
TEST(CubeMap, SeamlessAcrossEveryEdge) {
    const CubeMap cube = cubeOf(8, 1, [](glm::vec3 d, int) { return d; });
    const float eps = 1e-4f;
    int edges = 0;
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b)
            for (float sa : {-1.0f, 1.0f})
                for (float sb : {-1.0f, 1.0f}) {
                    // The edge between the faces of axes a and b, at 0.3 along the third axis.
                    glm::vec3 onA(0.3f), onB(0.3f);
                    onA[a] = sa;
                    onA[b] = sb * (1.0f - eps);
                    onB[a] = sa * (1.0f - eps);
                    onB[b] = sb;
                    float s = 0.0f, t = 0.0f;
                    const int fa = selectFace(onA, s, t), fb = selectFace(onB, s, t);
                    ASSERT_NE(fa, fb);
                    const glm::vec3 va = sampleCubeLevel(cube, onA, 0), vb = sampleCubeLevel(cube, onB, 0);
                    for (int c = 0; c < 3; ++c)
                        EXPECT_NEAR(va[c], vb[c], 2e-3f) << "faces " << fa << "/" << fb << " channel " << c;
                    ++edges;
                }
    EXPECT_EQ(edges, 12);
}

// Seamless bilinear of a constant cube is the constant everywhere, corners included (the corner's
// missing texel comes from a neighbouring face), at every level down to 1×1.
TEST(CubeMap, ConstantCubeSamplesConstantIncludingCorners) {
    const CubeMap cube = cubeOf(4, 3, [](glm::vec3, int) { return glm::vec3(0.5f, 1.5f, 2.5f); });
    for (int l = 0; l < 3; ++l)
        for (glm::vec3 d : {glm::vec3(1.0f, 1.0f, 1.0f), glm::vec3(-1.0f, 0.999f, 1.0f), glm::vec3(0.2f, -1.0f, 0.1f)}) {
            const glm::vec3 v = sampleCubeLevel(cube, d, l);
            EXPECT_EQ(v, glm::vec3(0.5f, 1.5f, 2.5f)) << "level " << l;
        }
}

// docs/algorithms.md §7.5 trilinear: levels floor(λ) and floor(λ) + 1 mixed by frac(λ), λ clamped.
TEST(CubeMap, TrilinearMixesLevelsAndClampsLod) {
    const CubeMap cube = cubeOf(8, 4, [](glm::vec3, int l) { return glm::vec3(static_cast<float>(l)); });
    const glm::vec3 d(0.3f, -0.2f, 1.0f);
    EXPECT_FLOAT_EQ(sampleCube(cube, d, 1.25f).x, 1.25f);
    EXPECT_FLOAT_EQ(sampleCube(cube, d, -2.0f).x, 0.0f);
    EXPECT_FLOAT_EQ(sampleCube(cube, d, 9.0f).x, 3.0f);
    EXPECT_FLOAT_EQ(sampleCube(cube, d, 2.5f).y, 2.5f);
}

// docs/algorithms.md §9.8 equirect mapping: u = 0.5 + atan2(z, x)/(2π) with REPEAT, v = acos(y)/π from
// the top row with CLAMP. Column index in r, row index in g, so a lookup returns x and y.
TEST(CubeMap, EquirectMappingAndWrap) {
    const int W = 16, H = 8;
    raster::Image<raster::Rgb32f> eq(W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) eq(x, y) = {static_cast<float>(x), static_cast<float>(y), 0.0f};
    EXPECT_NEAR(sampleEquirect(eq, {1.0f, 0.0f, 0.0f}).r, 0.5f * W - 0.5f, 1e-5f);   // u = 0.5
    EXPECT_NEAR(sampleEquirect(eq, {0.0f, 0.0f, 1.0f}).r, 0.75f * W - 0.5f, 1e-4f);  // u = 0.75
    EXPECT_NEAR(sampleEquirect(eq, {0.0f, 0.0f, -1.0f}).r, 0.25f * W - 0.5f, 1e-4f);  // u = 0.25
    EXPECT_NEAR(sampleEquirect(eq, {1.0f, 0.0f, 0.0f}).g, 0.5f * H - 0.5f, 1e-5f);   // v = 0.5
    // Up is the top row (clamped), down the bottom row.
    EXPECT_EQ(sampleEquirect(eq, {0.0f, 1.0f, 0.0f}).g, 0.0f);
    EXPECT_EQ(sampleEquirect(eq, {0.0f, -1.0f, 0.0f}).g, static_cast<float>(H - 1));
    // u just below 0 wraps: the blend of the last and the first column.
    const float u0 = 0.25f / W;  // u = 0.25 texel: x = −0.25 → columns W − 1 and 0, α = 0.75
    const float phi = (u0 - 0.5f) * 2.0f * 3.14159265f;
    const float r = sampleEquirect(eq, {std::cos(phi), 0.0f, std::sin(phi)}).r;
    EXPECT_NEAR(r, (W - 1) * 0.25f + 0.0f * 0.75f, 1e-3f);
}

// A constant environment gives fp16(c) in every texel of every level of the cube (the box of four
// equal values is exact).
TEST(CubeMap, ConstantEquirectGivesConstantCubeAtEveryLevel) {
    raster::Image<raster::Rgb32f> eq(32, 16, raster::Rgb32f{0.1f, 2.0f, 7.3f});
    const CubeMap cube = equirectToCube(eq, 16);
    ASSERT_EQ(cube.levels, 5);
    const raster::Rgb32f expected = roundToRgb16f({0.1f, 2.0f, 7.3f});
    EXPECT_EQ(expected.r, raster::halfBitsToFloat(0x2E66));  // docs/algorithms.md §7.7: 0.1 → 0x2E66
    for (int f = 0; f < 6; ++f)
        for (int l = 0; l < cube.levels; ++l)
            for (const raster::Rgb32f& p : cube.faces[f][l].pixels) ASSERT_EQ(p, expected) << f << " " << l;
}

// glGenerateMipmap as a box: level 1 texel = the mean of its 2×2 parent texels, stored fp16.
TEST(CubeMap, BoxMipIsTheMeanOfFour) {
    CubeMap cube = makeCubeMap(2, 2);
    for (int f = 0; f < 6; ++f) {
        cube.faces[f][0](0, 0) = {1.0f, 0.0f, 0.0f};
        cube.faces[f][0](1, 0) = {2.0f, 0.0f, 0.0f};
        cube.faces[f][0](0, 1) = {3.0f, 0.0f, 0.0f};
        cube.faces[f][0](1, 1) = {4.0f + static_cast<float>(f), 0.0f, 0.0f};
    }
    generateBoxMips(cube);
    for (int f = 0; f < 6; ++f) EXPECT_EQ(cube.faces[f][1](0, 0).r, (10.0f + static_cast<float>(f)) * 0.25f);
}

// The texel centre direction of a face maps back to that texel.
TEST(CubeMap, TexelDirectionRoundTrips) {
    for (int f = 0; f < 6; ++f)
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                float s = 0.0f, t = 0.0f;
                ASSERT_EQ(selectFace(texelDirection(f, x, y, 8), s, t), f);
                EXPECT_EQ(static_cast<int>(std::floor(s * 8.0f)), x);
                EXPECT_EQ(static_cast<int>(std::floor(t * 8.0f)), y);
            }
}

// SeamlessCube (padded faces) gives the bits of sampleCube / sampleCubeLevel everywhere, edges
// and corners included.
TEST(CubeMap, SeamlessCubeMatchesSampleCubeBitForBit) {
    const CubeMap cube = cubeOf(8, 4, [](glm::vec3 d, int l) { return d * (1.0f + static_cast<float>(l)) + 0.1f * d.x * d.y; });
    const SeamlessCube fast(cube);
    int n = 0;
    for (int i = 0; i < 4000; ++i) {
        // A fixed scatter of directions (golden-ratio spiral), plus exact edges and corners.
        const float z = 1.0f - (2.0f * (static_cast<float>(i) + 0.5f)) / 4000.0f;
        const float r = std::sqrt(1.0f - z * z), phi = 2.39996323f * static_cast<float>(i);
        const glm::vec3 d = i % 10 == 0 ? glm::vec3(1.0f, (i % 20 == 0) ? 1.0f : -0.4f, (i % 30 == 0) ? -1.0f : 0.7f)
                                        : glm::vec3(r * std::cos(phi), z, r * std::sin(phi));
        const float lod = static_cast<float>(i % 17) * 0.25f - 0.5f;
        ASSERT_EQ(fast.sample(d, lod), sampleCube(cube, d, lod)) << "direction " << i;
        ASSERT_EQ(fast.sampleLevel(d, i % 4), sampleCubeLevel(cube, d, i % 4)) << "direction " << i;
        ++n;
    }
    EXPECT_EQ(n, 4000);
}

}  // namespace
}  // namespace ohref::shading
