#include "raster/quad.h"

#include "raster/rasterizer.h"

#include <gtest/gtest.h>

#include <vector>

namespace ohref::raster {
namespace {

// docs/algorithms.md §7.4: on a linear UV ramp u = x/W, v = y_gl/H over the whole viewport, every
// pixel's fine derivatives are du/dx = 1/W and dv/dy = 1/H (GL y up), dv/dx = du/dy = 0, also
// for pixels whose quad partner lies in the other triangle of the quad (helper pixels).
TEST(Quad, FineDerivativesOfALinearUvRamp) {
    constexpr int kW = 10, kH = 6;
    // Full-screen quad as two triangles; u = 0 at the left, v = 0 at the bottom (GL).
    const glm::vec4 bl{-1, -1, 0, 1}, br{1, -1, 0, 1}, tr{1, 1, 0, 1}, tl{-1, 1, 0, 1};
    const glm::vec2 uvBl{0, 0}, uvBr{1, 0}, uvTr{1, 1}, uvTl{0, 1};
    std::vector<TriangleSetup> tris;
    assembleTriangle(bl, br, tr, 0, kW, kH, CullMode::None, tris);
    assembleTriangle(bl, tr, tl, 1, kW, kH, CullMode::None, tris);
    ASSERT_EQ(tris.size(), 2u);
    const glm::vec2 uvs[2][3] = {{uvBl, uvBr, uvTr}, {uvBl, uvTr, uvTl}};
    VisibilityBuffer vis(kW, kH);
    rasterizeVisibility(tris, vis);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const std::uint32_t id = vis.triangleAt(x, y);
            ASSERT_NE(id, kNoTriangle);
            const QuadSample q = quadSample(tris[id], x, y, kH);
            const glm::vec2* uv = uvs[tris[id].source];
            const glm::vec2 at = uv[0] * q.bary.x + uv[1] * q.bary.y + uv[2] * q.bary.z;
            const glm::vec2 ddx = uv[0] * q.ddx.x + uv[1] * q.ddx.y + uv[2] * q.ddx.z;
            const glm::vec2 ddy = uv[0] * q.ddy.x + uv[1] * q.ddy.y + uv[2] * q.ddy.z;
            // Tolerance: float32 barycentrics, a few ulp of values near 1.
            EXPECT_NEAR(at.x, (x + 0.5f) / kW, 1e-6f) << "pixel (" << x << ", " << y << ")";
            EXPECT_NEAR(at.y, (kH - 1 - y + 0.5f) / kH, 1e-6f) << "pixel (" << x << ", " << y << ")";
            EXPECT_NEAR(ddx.x, 1.0f / kW, 1e-6f) << "pixel (" << x << ", " << y << ")";
            EXPECT_NEAR(ddx.y, 0.0f, 1e-6f) << "pixel (" << x << ", " << y << ")";
            EXPECT_NEAR(ddy.x, 0.0f, 1e-6f) << "pixel (" << x << ", " << y << ")";
            EXPECT_NEAR(ddy.y, 1.0f / kH, 1e-6f) << "pixel (" << x << ", " << y << ")";
        }
}

// Both pixels of a quad's row pair report the same dFdx (the difference is per pair, not per pixel).
TEST(Quad, PairsShareTheirDerivative) {
    constexpr int kW = 8, kH = 8;
    std::vector<TriangleSetup> tris;
    // A perspective triangle: w differs per vertex, so the barycentrics are not affine.
    assembleTriangle({-1, -1, 0, 1}, {2, -2, 0, 2}, {0, 3, 0, 3}, 0, kW, kH, CullMode::None, tris);
    ASSERT_EQ(tris.size(), 1u);
    const QuadSample a = quadSample(tris[0], 2, 5, kH), b = quadSample(tris[0], 3, 5, kH);
    EXPECT_EQ(a.ddx, b.ddx);
    const QuadSample c = quadSample(tris[0], 2, 4, kH);  // image rows 4 and 5 are GL rows 3 and 2: one pair
    EXPECT_EQ(a.ddy, c.ddy);
    EXPECT_NE(a.ddx, c.ddx);  // non-affine: the other row's pair differs
}

// QuadRowSampler gives quadSample's bits, visiting a perspective triangle's pixels along rows (the
// reuse within a pair), skipping pixels, and switching triangles in the middle of a pair.
TEST(Quad, RowSamplerHasQuadSampleBits) {
    constexpr int kW = 16, kH = 12;
    std::vector<TriangleSetup> tris;
    assembleTriangle({-1, -1, 0, 1}, {2, -2, 0, 2}, {0, 3, 0, 3}, 0, kW, kH, CullMode::None, tris);
    assembleTriangle({-1, 1, 0, 1}, {1.5f, 1.5f, 0, 1.5f}, {-1, -1, 0, 1}, 1, kW, kH, CullMode::None, tris);
    ASSERT_EQ(tris.size(), 2u);
    const auto same = [](const QuadSample& a, const QuadSample& b) { return a.bary == b.bary && a.ddx == b.ddx && a.ddy == b.ddy; };
    for (int step : {1, 3}) {
        QuadRowSampler rows;
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; x += step) {
                const TriangleSetup& t = tris[(x / 3 + y) % 2];  // the triangle changes inside pairs too
                EXPECT_TRUE(same(rows.sample(t, x, y, kH), quadSample(t, x, y, kH))) << x << ", " << y << " step " << step;
            }
    }
}

}  // namespace
}  // namespace ohref::raster
