#include "raster/rasterizer.h"

#include "raster/formats.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <vector>

namespace ohref::raster {
namespace {

// Clip-space position of a window point (x right, y DOWN in image rows) at depth z_ndc, w = 1.
glm::vec4 px(float x, float y, int w, int h, float z = 0.0f) {
    return {2.0f * x / static_cast<float>(w) - 1.0f, 1.0f - 2.0f * y / static_cast<float>(h), z, 1.0f};
}

std::vector<int> coverage(const std::vector<TriangleSetup>& tris, int w, int h) {
    std::vector<int> hits(static_cast<std::size_t>(w) * h, 0);
    for (const TriangleSetup& t : tris) forEachCoveredPixel(t, [&](int x, int y) { ++hits[y * w + x]; });
    return hits;
}

// docs/algorithms.md §7.2: two triangles sharing an edge cover each pixel centre of their union
// exactly once, even where the diagonal passes through pixel centres (here: every one on it).
TEST(Rasterizer, SharedDiagonalCoversEachPixelOnce) {
    constexpr int kSize = 8;
    std::vector<TriangleSetup> tris;
    const glm::vec4 a = px(0, 0, kSize, kSize), b = px(kSize, 0, kSize, kSize), c = px(kSize, kSize, kSize, kSize),
                    d = px(0, kSize, kSize, kSize);
    assembleTriangle(a, c, b, 0, kSize, kSize, CullMode::None, tris);
    assembleTriangle(a, d, c, 1, kSize, kSize, CullMode::None, tris);
    ASSERT_EQ(tris.size(), 2u);
    const std::vector<int> hits = coverage(tris, kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) EXPECT_EQ(hits[y * kSize + x], 1) << "pixel (" << x << ", " << y << ")";
}

// Fewer sub-pixel bits (an implementation profile's): positions snap to 1/2^b pixel, held in
// 1/256 units, and a left edge 0.75·2^−j pixel right of a pixel centre covers it exactly when
// b < j (the probe's coverage test, backends/gles/probe.h).
TEST(Rasterizer, SubPixelBitsSnapPositionsAndMoveEdges) {
    constexpr int kSize = 8;
    for (int bits = 4; bits <= 8; ++bits) {
        setSubPixelBits(bits);
        for (int j = 4; j <= 9; ++j) {
            const float x0 = 0.5f + 0.75f * std::ldexp(1.0f, -j);
            std::vector<TriangleSetup> tris;
            assembleTriangle(px(x0, 0, kSize, kSize), px(x0, 1, kSize, kSize), px(7.5f, 0, kSize, kSize), 0, kSize, kSize,
                             CullMode::None, tris);
            assembleTriangle(px(x0, 1, kSize, kSize), px(7.5f, 1, kSize, kSize), px(7.5f, 0, kSize, kSize), 1, kSize, kSize,
                             CullMode::None, tris);
            ASSERT_EQ(tris.size(), 2u);
            for (const TriangleSetup& t : tris)
                for (int i = 0; i < 3; ++i) {
                    EXPECT_EQ(t.x[i] % (std::int64_t{1} << (8 - bits)), 0);
                    EXPECT_EQ(t.y[i] % (std::int64_t{1} << (8 - bits)), 0);
                }
            EXPECT_EQ(coverage(tris, kSize, kSize)[0], bits < j ? 1 : 0) << "bits " << bits << ", j " << j;
        }
    }
    setSubPixelBits(8);
    std::vector<TriangleSetup> tris;
    assembleTriangle(px(10.03f, 0, 64, 64), px(10.03f, 8, 64, 64), px(20, 0, 64, 64), 0, 64, 64, CullMode::None, tris);
    EXPECT_EQ(tris.at(0).x[0], 2568);  // round(10.03·256)
    setSubPixelBits(4);
    tris.clear();
    assembleTriangle(px(10.03f, 0, 64, 64), px(10.03f, 8, 64, 64), px(20, 0, 64, 64), 0, 64, 64, CullMode::None, tris);
    EXPECT_EQ(tris.at(0).x[0], 2560);  // round(10.03·16)·16
    setSubPixelBits(8);
}

// A fan of triangles around an interior point at an odd sub-pixel position covers every pixel once.
TEST(Rasterizer, FanAroundAnInteriorVertexCoversEachPixelOnce) {
    constexpr int kSize = 16;
    const glm::vec4 centre = px(7.3f, 8.6f, kSize, kSize);
    const glm::vec4 corners[4] = {px(0, 0, kSize, kSize), px(kSize, 0, kSize, kSize), px(kSize, kSize, kSize, kSize),
                                  px(0, kSize, kSize, kSize)};
    std::vector<TriangleSetup> tris;
    for (int i = 0; i < 4; ++i) assembleTriangle(centre, corners[i], corners[(i + 1) % 4], i, kSize, kSize, CullMode::None, tris);
    const std::vector<int> hits = coverage(tris, kSize, kSize);
    for (int i = 0; i < kSize * kSize; ++i) EXPECT_EQ(hits[i], 1) << "pixel " << i;
}

// Top-left rule (image orientation): a pixel centre exactly on a top or left edge is covered,
// one exactly on a bottom or right edge is not. The square [2, 6) × [1, 5) in pixel units has its
// edges on integer coordinates, so centres are 0.5 away: move it by half a pixel to put them on it.
TEST(Rasterizer, TopLeftRuleOnHorizontalAndVerticalEdges) {
    constexpr int kSize = 8;
    // Square with corners on pixel centres: x from 2.5 to 5.5, y from 1.5 to 4.5.
    const glm::vec4 a = px(2.5f, 1.5f, kSize, kSize), b = px(5.5f, 1.5f, kSize, kSize), c = px(5.5f, 4.5f, kSize, kSize),
                    d = px(2.5f, 4.5f, kSize, kSize);
    std::vector<TriangleSetup> tris;
    assembleTriangle(a, c, b, 0, kSize, kSize, CullMode::None, tris);
    assembleTriangle(a, d, c, 1, kSize, kSize, CullMode::None, tris);
    const std::vector<int> hits = coverage(tris, kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            // Left column x = 2 and top row y = 1 are in; right column 5 and bottom row 4 are out.
            const int expected = (x >= 2 && x <= 4 && y >= 1 && y <= 3) ? 1 : 0;
            EXPECT_EQ(hits[y * kSize + x], expected) << "pixel (" << x << ", " << y << ")";
        }
}

// A right triangle with legs of 10 pixels from (0,0): centres (x+0.5, y+0.5) with x + y + 1 < 10
// are strictly inside, those with x + y + 1 = 10 lie on the hypotenuse (a right/bottom edge, out).
// Count: Σ_{s=0}^{8} (s+1) = 45.
TEST(Rasterizer, RightTriangleHasKnownPixelCount) {
    constexpr int kSize = 16;
    std::vector<TriangleSetup> tris;
    assembleTriangle(px(0, 0, kSize, kSize), px(0, 10, kSize, kSize), px(10, 0, kSize, kSize), 0, kSize, kSize,
                     CullMode::None, tris);
    const std::vector<int> hits = coverage(tris, kSize, kSize);
    int total = 0;
    for (int h : hits) total += h;
    EXPECT_EQ(total, 45);
}

// glFrontFace(GL_CCW): counter-clockwise in GL window coordinates (y up) is front; back faces
// are dropped under CullMode::Back.
TEST(Rasterizer, BackFacesAreCulled) {
    constexpr int kSize = 8;
    const glm::vec4 a{-0.5f, -0.5f, 0, 1}, b{0.5f, -0.5f, 0, 1}, c{0.0f, 0.5f, 0, 1};  // CCW in NDC
    std::vector<TriangleSetup> tris;
    assembleTriangle(a, b, c, 0, kSize, kSize, CullMode::Back, tris);
    EXPECT_EQ(tris.size(), 1u);
    assembleTriangle(a, c, b, 1, kSize, kSize, CullMode::Back, tris);
    EXPECT_EQ(tris.size(), 1u);
    assembleTriangle(a, c, b, 2, kSize, kSize, CullMode::None, tris);
    EXPECT_EQ(tris.size(), 2u);
}

// docs/algorithms.md §7.3: attributes are perspective-correct. A quad in the plane y = 0 seen in
// perspective, with u = world x + 0.5 from 0 to 1: the pixel whose ray hits world x = x* must
// read u = x* + 0.5, which screen-linear interpolation would miss by far.
TEST(Rasterizer, PerspectiveCorrectInterpolationMatchesTheAnalyticValue) {
    constexpr int kW = 64, kH = 64;
    const glm::mat4 proj = glm::perspective(glm::radians(60.0f), 1.0f, 0.1f, 10.0f);
    const glm::mat4 view = glm::lookAt(glm::vec3(0, 1, 1), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0));
    const glm::mat4 vp = proj * view;
    // A long quad along -z in the plane y = 0; triangle (p0, p1, p2) with u = x + 0.5 at each corner.
    const glm::vec3 p0(-0.5f, 0, 0.5f), p1(0.5f, 0, 0.5f), p2(0.5f, 0, -6.0f);
    std::vector<TriangleSetup> tris;
    assembleTriangle(vp * glm::vec4(p0, 1), vp * glm::vec4(p1, 1), vp * glm::vec4(p2, 1), 0, kW, kH, CullMode::None, tris);
    ASSERT_EQ(tris.size(), 1u);
    const TriangleSetup& t = tris[0];
    int checked = 0;
    double maxAffineError = 0.0;
    forEachCoveredPixel(t, [&](int x, int y) {
        // Analytic: unproject the pixel centre, intersect its ray with y = 0.
        const float ndcX = (x + 0.5f) / kW * 2 - 1, ndcY = 1 - (y + 0.5f) / kH * 2;
        const glm::mat4 inv = glm::inverse(vp);
        glm::vec4 n = inv * glm::vec4(ndcX, ndcY, -1, 1), f = inv * glm::vec4(ndcX, ndcY, 1, 1);
        const glm::vec3 o = glm::vec3(n) / n.w, e = glm::vec3(f) / f.w;
        const float s = o.y / (o.y - e.y);
        const glm::vec3 hit = o + s * (e - o);
        const glm::vec3 bc = sourceBarycentrics(t, x, y);
        const float u = bc.x * 0.0f + bc.y * 1.0f + bc.z * 1.0f;
        const float z = bc.x * p0.z + bc.y * p1.z + bc.z * p2.z;
        // Tolerance: vertices snap to 1/256 pixel, and near the horizon one pixel spans ~0.1 in u.
        EXPECT_NEAR(u, hit.x + 0.5f, 5e-4f) << "pixel (" << x << ", " << y << ")";
        EXPECT_NEAR(z, hit.z, 2e-3f) << "pixel (" << x << ", " << y << ")";
        const glm::dvec3 l = screenBarycentrics(t, x, y);
        maxAffineError = std::max(maxAffineError, std::abs(l.y + l.z - (hit.x + 0.5)));
        ++checked;
    });
    EXPECT_GT(checked, 100);
    EXPECT_GT(maxAffineError, 0.05) << "the test must tell perspective-correct from screen-linear";
}

// A triangle crossing the near plane is clipped, not dropped or wrapped: its visible part covers
// the pixels in front of the camera, with depth in [0, 1], and attributes stay interpolated from
// the original vertices (barycentrics sum to 1 and are all >= 0 on covered pixels).
TEST(Rasterizer, TriangleCrossingTheNearPlaneIsClipped) {
    constexpr int kW = 32, kH = 32;
    const glm::mat4 vp = glm::perspective(glm::radians(90.0f), 1.0f, 0.5f, 10.0f);
    // One vertex behind the eye (z = +1), two in front.
    const glm::vec4 a = vp * glm::vec4(-1, -0.5f, -2, 1), b = vp * glm::vec4(1, -0.5f, -2, 1), c = vp * glm::vec4(0, -0.5f, 1, 1);
    ASSERT_LT(c.w, 0.0f);
    std::vector<TriangleSetup> tris;
    assembleTriangle(a, b, c, 7, kW, kH, CullMode::None, tris);
    ASSERT_GE(tris.size(), 1u);
    VisibilityBuffer vis(kW, kH);
    rasterizeVisibility(tris, vis);
    int covered = 0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const std::uint32_t id = vis.triangleAt(x, y);
            if (id == kNoTriangle) continue;
            ++covered;
            EXPECT_EQ(tris[id].source, 7u);
            const glm::vec3 bc = sourceBarycentrics(tris[id], x, y);
            EXPECT_NEAR(bc.x + bc.y + bc.z, 1.0f, 1e-5f);
            EXPECT_GE(std::min({bc.x, bc.y, bc.z}), -1e-5f) << "pixel (" << x << ", " << y << ")";
            // Only the lower half of the image sees the floor at y = -0.5.
            EXPECT_GE(y, kH / 2) << "pixel (" << x << ", " << y << ")";
        }
    EXPECT_GT(covered, 50);
}

// Depth test LESS with 24-bit codes: the nearer triangle wins wherever they overlap, regardless
// of order; at equal depth the first one submitted keeps the pixel.
TEST(Rasterizer, DepthTestLessKeepsNearestAndFirstOnTies) {
    constexpr int kSize = 8;
    const auto quadTris = [&](float z, std::uint32_t source, std::vector<TriangleSetup>& out) {
        assembleTriangle(px(0, 0, kSize, kSize, z), px(0, 8, kSize, kSize, z), px(8, 0, kSize, kSize, z), source, kSize, kSize,
                         CullMode::None, out);
    };
    std::vector<TriangleSetup> tris;
    quadTris(0.5f, 0, tris);
    quadTris(-0.5f, 1, tris);  // nearer, submitted second
    quadTris(-0.5f, 2, tris);  // tie with 1: loses
    VisibilityBuffer vis(kSize, kSize);
    rasterizeVisibility(tris, vis);
    EXPECT_EQ(vis.triangleAt(1, 1), 1u);
    EXPECT_EQ(vis.depthAt(1, 1), toDepth24(0.25f));
    EXPECT_EQ(vis.triangleAt(7, 7), kNoTriangle);
    EXPECT_EQ(vis.depthAt(7, 7), kDepth24Max);
}

// docs/architecture.md §7: the same triangles give the same buffers for 1, 2, 7 and 16 threads.
TEST(Rasterizer, ThreadCountDoesNotChangeTheResult) {
    constexpr int kW = 200, kH = 150;
    std::vector<TriangleSetup> tris;
    std::uint32_t seed = 12345u;
    const auto rnd = [&]() {
        seed = seed * 1664525u + 1013904223u;
        return static_cast<float>(seed >> 8) / 16777216.0f;
    };
    for (std::uint32_t i = 0; i < 2000; ++i) {
        const glm::vec4 a{rnd() * 2 - 1, rnd() * 2 - 1, rnd() * 2 - 1, 1};
        const glm::vec4 b = a + glm::vec4(rnd() * 0.3f - 0.15f, rnd() * 0.3f - 0.15f, rnd() * 0.2f - 0.1f, 0);
        const glm::vec4 c = a + glm::vec4(rnd() * 0.3f - 0.15f, rnd() * 0.3f - 0.15f, rnd() * 0.2f - 0.1f, 0);
        assembleTriangle(a, b, c, i, kW, kH, CullMode::None, tris);
    }
    const auto render = [&](int threads) {
        VisibilityBuffer vis(kW, kH);
        tbb::task_arena(threads).execute([&] { rasterizeVisibility(tris, vis); });
        return vis;
    };
    const VisibilityBuffer one = render(1);
    int covered = 0;
    for (std::uint32_t id : one.triangle) covered += id != kNoTriangle;
    EXPECT_GT(covered, kW * kH / 2);
    for (int threads : {2, 7, 16}) {
        const VisibilityBuffer many = render(threads);
        EXPECT_EQ(many.depth, one.depth) << threads << " threads";
        EXPECT_EQ(many.triangle, one.triangle) << threads << " threads";
    }
}

}  // namespace
}  // namespace ohref::raster

namespace ohref::raster {
namespace {

// glTF MASK: a fragment that fails the coverage test is discarded before the depth write, so
// the triangle behind shows through; unmasked triangles never call the test.
TEST(Rasterizer, AlphaTestedFragmentsAreDiscardedBeforeTheDepthWrite) {
    constexpr int kSize = 8;
    const auto quad = [&](float z, std::uint32_t source, bool masked, std::vector<TriangleSetup>& out) {
        const std::size_t first = out.size();
        assembleTriangle(px(0, 0, kSize, kSize, z), px(0, 16, kSize, kSize, z), px(16, 0, kSize, kSize, z), source, kSize,
                         kSize, CullMode::None, out);
        for (std::size_t i = first; i < out.size(); ++i) out[i].alphaTested = masked;
    };
    std::vector<TriangleSetup> tris;
    quad(0.5f, 0, false, tris);  // behind
    quad(-0.5f, 1, true, tris);  // in front, masked with a checkerboard
    struct Counter {
        int calls = 0;
    };
    Counter counter;
    const CoverageTest checker{[](const void* ctx, std::uint32_t triangle, int x, int y) {
                                   ++const_cast<Counter*>(static_cast<const Counter*>(ctx))->calls;
                                   EXPECT_EQ(triangle, 1u);
                                   return (x + y) % 2 == 0;
                               },
                               &counter};
    VisibilityBuffer vis(kSize, kSize);
    rasterizeVisibility(tris, vis, checker);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) EXPECT_EQ(vis.triangleAt(x, y), (x + y) % 2 == 0 ? 1u : 0u) << x << ", " << y;
    EXPECT_EQ(counter.calls, kSize * kSize);
}

}  // namespace
}  // namespace ohref::raster
