// shading/shadow_test.cpp: shadow fitting, the shadow pass and the PCF lookup.
#include "shading/shadow.h"

#include "raster/formats.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace ohref::shading {
namespace {

constexpr int kTableSize = 2048;

// Maps world [0, 1]³ onto the clip cube: clip = 2·p − 1, w = 1, so that the lookup's
// p = clip·0.5 + 0.5 gives back posWorld exactly (every step is exact for the coordinates used
// below: 2x is exact, 2x − 1 is exact by Sterbenz for x in [0.25, 1], ·0.5 is exact, and +0.5
// lands on x, which is a float). So u·W and currentDepth are the table's values to the bit.
glm::mat4 identityLike() {
    glm::mat4 m(2.0f);
    m[3] = glm::vec4(-1.0f, -1.0f, -1.0f, 1.0f);
    return m;
}

// docs/algorithms.md §6.5's map: texels with x < 1024 hold depth 0.3, the rest 1.0.
ShadowMap tableMap() {
    ShadowMap map;
    map.size = kTableSize;
    map.depth.resize(static_cast<std::size_t>(kTableSize) * kTableSize);
    for (int row = 0; row < kTableSize; ++row)
        for (int s = 0; s < kTableSize; ++s)
            map.depth[static_cast<std::size_t>(row) * kTableSize + s] = s < 1024 ? raster::toDepth24(0.3f) : raster::kDepth24Max;
    return map;
}

// A lookup at u·W = uTimesW, v at the centre of texel row 700 (from the bottom), depth z.
glm::vec3 tablePoint(float uTimesW, float currentDepth) {
    return {uTimesW / kTableSize, 700.5f / kTableSize, currentDepth};
}

struct TableRow {
    float uTimesW, currentDepth, NdotL, bias, pcf3x3, pcf2x2;
};

// docs/algorithms.md §6.5, columns 3×3 and 2×2 (b) (the spec's choice, §9.3; the tie row is 0).
constexpr TableRow kTable[] = {
    {1024.50f, 0.50f, 1.0f, 0.0050f, 1.0f / 3.0f, 0.0f},
    {1024.25f, 0.50f, 1.0f, 0.0050f, 1.0f / 3.0f, 0.5f},
    {1023.75f, 0.50f, 0.5f, 0.0250f, 2.0f / 3.0f, 0.5f},
    {1025.50f, 0.50f, 1.0f, 0.0050f, 0.0f, 0.0f},
    {1024.50f, 0.32f, 0.8f, 0.0100f, 1.0f / 3.0f, 0.0f},
    {1024.50f, 0.32f, 0.2f, 0.0400f, 0.0f, 0.0f},  // peter-panning: the bias hides the occluder
};

// The mapping the table tests rely on: u·W and currentDepth arrive unrounded.
TEST(Shadow, IdentityLikeMatrixMapsWorldToTexCoordsExactly) {
    const glm::vec3 p = tablePoint(1024.25f, 0.32f);
    const glm::vec4 clip = raster::transformToClip(identityLike(), p);
    EXPECT_EQ(clip.x * 0.5f + 0.5f, p.x);
    EXPECT_EQ(clip.y * 0.5f + 0.5f, p.y);
    EXPECT_EQ(clip.z * 0.5f + 0.5f, p.z);
    EXPECT_EQ(p.x * kTableSize, 1024.25f);
}

// docs/algorithms.md §6.5: every row, 3×3 and 2×2 (b); each is a multiple of 1/9 or 1/4, so exact.
TEST(Shadow, AlgorithmsTableValues) {
    const ShadowMap map = tableMap();
    for (const TableRow& r : kTable) {
        SCOPED_TRACE("u·W " + std::to_string(r.uTimesW) + ", currentDepth " + std::to_string(r.currentDepth) + ", N·L " +
                     std::to_string(r.NdotL));
        const glm::vec3 p = tablePoint(r.uTimesW, r.currentDepth);
        // One float ulp of the bias near 0.01 (0.05·(1 − 0.8) is not a float product of exact values).
        EXPECT_NEAR(shadowBias(r.NdotL), r.bias, 1e-8f);
        EXPECT_EQ(shadowAmount({PcfKernel::Pcf3x3, identityLike()}, map, p, r.NdotL), r.pcf3x3);
        EXPECT_EQ(shadowAmount({PcfKernel::Pcf2x2, identityLike()}, map, p, r.NdotL), r.pcf2x2);
    }
}

// docs/algorithms.md §6.1 bias: max(0.05·(1 − N·L), 0.005), the floor reached at N·L = 0.9.
TEST(Shadow, BiasValues) {
    EXPECT_EQ(shadowBias(1.0f), 0.005f);
    EXPECT_EQ(shadowBias(0.95f), 0.005f);
    EXPECT_NEAR(shadowBias(0.5f), 0.025f, 1e-8f);  // two float roundings: a few ulps
    EXPECT_EQ(shadowBias(0.0f), 0.05f);
    EXPECT_NEAR(shadowBias(0.2f), 0.04f, 1e-8f);
}

// 1×1: one NEAREST tap at floor(u·W), strict compare.
TEST(Shadow, HardLookupIsOneNearestTap) {
    const ShadowMap map = tableMap();
    const ShadowParams hard{PcfKernel::Hard1x1, identityLike()};
    EXPECT_EQ(shadowAmount(hard, map, tablePoint(1023.75f, 0.5f), 1.0f), 1.0f);
    EXPECT_EQ(shadowAmount(hard, map, tablePoint(1024.25f, 0.5f), 1.0f), 0.0f);
    EXPECT_EQ(shadowAmount(hard, map, tablePoint(100.5f, 0.29f), 1.0f), 0.0f);
}

// §6.1: the compare is strict. A texel whose dequantised depth equals currentDepth − bias
// exactly is lit; one code nearer the light shadows.
TEST(Shadow, CompareIsStrict) {
    const float currentDepth = 0.75f;  // exact through identityLike()
    const float target = currentDepth - shadowBias(1.0f);
    std::uint32_t code = 0;
    bool found = false;
    const auto guess = static_cast<std::uint32_t>(std::llround(static_cast<double>(target) * raster::kDepth24Max));
    for (std::uint32_t c = guess - 2; c <= guess + 2 && !found; ++c)
        if (raster::fromDepth24(c) == target) code = c, found = true;
    ASSERT_TRUE(found) << "no DEPTH24 code dequantises to " << target;
    ShadowMap map;
    map.size = 4;
    const ShadowParams hard{PcfKernel::Hard1x1, identityLike()};
    const glm::vec3 p(0.625f, 0.625f, currentDepth);
    map.depth.assign(16, code);
    EXPECT_EQ(shadowAmount(hard, map, p, 1.0f), 0.0f);
    map.depth.assign(16, code - 1);
    EXPECT_EQ(shadowAmount(hard, map, p, 1.0f), 1.0f);
}

// §6.2 / §9.3: a lookup outside the map in u or v is lit, even behind a map full of occluders.
TEST(Shadow, OutsideTheMapIsLit) {
    ShadowMap map = tableMap();
    std::fill(map.depth.begin(), map.depth.end(), 0u);  // depth 0 everywhere: all occluded inside
    for (const PcfKernel k : {PcfKernel::Pcf3x3, PcfKernel::Pcf2x2, PcfKernel::Hard1x1}) {
        const ShadowParams params{k, identityLike()};
        EXPECT_EQ(shadowAmount(params, map, {0.5f, 0.5f, 0.5f}, 1.0f), 1.0f);
        for (const glm::vec3 p : {glm::vec3(-0.001f, 0.5f, 0.5f), glm::vec3(1.001f, 0.5f, 0.5f), glm::vec3(0.5f, -0.001f, 0.5f),
                                  glm::vec3(0.5f, 1.001f, 0.5f)})
            EXPECT_EQ(shadowAmount(params, map, p, 1.0f), 0.0f) << "at (" << p.x << ", " << p.y << ")";
        // On the border itself (u = 0 or 1) the lookup is inside and clamps to the edge texels.
        EXPECT_EQ(shadowAmount(params, map, {1.0f, 0.0f, 0.5f}, 1.0f), 1.0f);
    }
}

// §6.1: p.z > 1 (beyond the light's far plane) is lit.
TEST(Shadow, BeyondTheFarPlaneIsLit) {
    ShadowMap map = tableMap();
    std::fill(map.depth.begin(), map.depth.end(), 0u);
    for (const PcfKernel k : {PcfKernel::Pcf3x3, PcfKernel::Pcf2x2, PcfKernel::Hard1x1}) {
        EXPECT_EQ(shadowAmount({k, identityLike()}, map, {0.5f, 0.5f, 1.0f}, 1.0f), 1.0f);
        EXPECT_EQ(shadowAmount({k, identityLike()}, map, {0.5f, 0.5f, 1.01f}, 1.0f), 0.0f);
    }
}

// §6.2 CLAMP_TO_EDGE: the 3×3 neighbours of a texel on the border repeat the border texel.
TEST(Shadow, NeighboursClampToTheEdge) {
    ShadowMap map;
    map.size = 8;
    map.depth.assign(64, raster::kDepth24Max);
    for (int t = 0; t < 8; ++t) map.depth[static_cast<std::size_t>(7 - t) * 8 + 0] = 0u;  // column s = 0 occluded
    // u at texel 0's centre: taps s = clamp(−1) = 0, 0, 1 → 6 of 9 occluded.
    EXPECT_EQ(shadowAmount({PcfKernel::Pcf3x3, identityLike()}, map, {0.5f / 8.0f, 0.5f, 0.5f}, 1.0f), 6.0f / 9.0f);
    // 2×2 at u·W = 0.25: taps floor(−0.25) = −1 → 0 and 0 → 0: all occluded.
    EXPECT_EQ(shadowAmount({PcfKernel::Pcf2x2, identityLike()}, map, {0.25f / 8.0f, 0.5f, 0.5f}, 1.0f), 1.0f);
}

// Orientation: GL texel (s, t) with t from the bottom is stored in row size − 1 − t; a lookup
// at v near 0 reads the LAST stored row. An asymmetric single occluded texel checks both axes.
TEST(Shadow, LookupReadsGlTexelRowsFromTheBottom) {
    ShadowMap map;
    map.size = 8;
    map.depth.assign(64, raster::kDepth24Max);
    map.depth[static_cast<std::size_t>(8 - 1 - 2) * 8 + 6] = 0u;  // GL texel (6, 2)
    EXPECT_EQ(map.texel(6, 2), 0u);
    const ShadowParams hard{PcfKernel::Hard1x1, identityLike()};
    for (int t = 0; t < 8; ++t)
        for (int s = 0; s < 8; ++s) {
            const glm::vec3 p((s + 0.5f) / 8.0f, (t + 0.5f) / 8.0f, 0.5f);
            EXPECT_EQ(shadowAmount(hard, map, p, 1.0f), s == 6 && t == 2 ? 1.0f : 0.0f) << "GL texel (" << s << ", " << t << ")";
        }
}

// docs/pipeline.md §5.3: the AABB's bounding sphere, the eye at c − r·dir, looking at c.
TEST(Shadow, FitForAKnownBox) {
    const ShadowFit fit = fitShadow({-1.0f, 0.0f, -2.0f}, {1.0f, 2.0f, 0.0f}, {0.0f, 0.0f, -2.0f});
    EXPECT_EQ(fit.centre, glm::vec3(0.0f, 1.0f, -1.0f));
    EXPECT_FLOAT_EQ(fit.radius, std::sqrt(3.0f));
    EXPECT_EQ(fit.dir, glm::vec3(0.0f, 0.0f, -1.0f));
    EXPECT_EQ(fit.up, glm::vec3(0.0f, 1.0f, 0.0f));
    EXPECT_FLOAT_EQ(fit.eye.z, -1.0f + std::sqrt(3.0f));
    EXPECT_EQ(fit.eye.x, 0.0f);
    EXPECT_EQ(fit.eye.y, 1.0f);
    // The eye is the view's origin; the centre is on its −Z axis at distance r, i.e. mid-depth.
    const glm::vec4 eyeView = fit.view * glm::vec4(fit.eye, 1.0f);
    EXPECT_NEAR(glm::length(glm::vec3(eyeView)), 0.0f, 1e-6f);
    const glm::vec4 c = fit.viewProjection() * glm::vec4(fit.centre, 1.0f);
    EXPECT_NEAR(c.x, 0.0f, 1e-6f);
    EXPECT_NEAR(c.y, 0.0f, 1e-6f);
    EXPECT_NEAR(c.z, 0.0f, 1e-6f);  // z_ndc 0: window depth 0.5
    EXPECT_EQ(c.w, 1.0f);           // orthographic
    // Box corners: inside [−1, 1]³ of clip space. The eye is at depth 0, the far side at 1.
    const glm::vec4 e = fit.viewProjection() * glm::vec4(fit.eye, 1.0f);
    EXPECT_NEAR(e.z, -1.0f, 1e-6f);
    const glm::vec4 farSide = fit.viewProjection() * glm::vec4(fit.centre + fit.radius * fit.dir, 1.0f);
    EXPECT_NEAR(farSide.z, 1.0f, 1e-6f);
    // up +Y, looking −Z: world +X is clip +x and world +Y is clip +y.
    const glm::vec4 px = fit.viewProjection() * glm::vec4(fit.centre + glm::vec3(1.0f, 0.0f, 0.0f), 1.0f);
    const glm::vec4 py = fit.viewProjection() * glm::vec4(fit.centre + glm::vec3(0.0f, 1.0f, 0.0f), 1.0f);
    EXPECT_NEAR(px.x, 1.0f / std::sqrt(3.0f), 1e-6f);
    EXPECT_NEAR(py.y, 1.0f / std::sqrt(3.0f), 1e-6f);
}

// docs/pipeline.md §5.3: up is +Z when |dir·Y| > 0.99, else +Y.
TEST(Shadow, UpSwitchesToZNearVertical) {
    const glm::vec3 lo(-1.0f), hi(1.0f);
    EXPECT_EQ(fitShadow(lo, hi, {-1.0f, -1.0f, -1.0f}).up, glm::vec3(0.0f, 1.0f, 0.0f));
    EXPECT_EQ(fitShadow(lo, hi, {0.2f, -1.0f, 0.0f}).up, glm::vec3(0.0f, 1.0f, 0.0f));  // |dir·Y| = 0.9806
    EXPECT_EQ(fitShadow(lo, hi, {0.1f, -1.0f, 0.0f}).up, glm::vec3(0.0f, 0.0f, 1.0f));  // |dir·Y| = 0.9950
    EXPECT_EQ(fitShadow(lo, hi, {0.0f, 1.0f, 0.0f}).up, glm::vec3(0.0f, 0.0f, 1.0f));
    // Straight down with up +Z: the view is well defined (lookAt would be degenerate with +Y).
    const ShadowFit down = fitShadow(lo, hi, {0.0f, -1.0f, 0.0f});
    const glm::vec4 p = down.viewProjection() * glm::vec4(0.0f, 0.0f, 1.0f, 1.0f);
    EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
    EXPECT_NEAR(p.y, 1.0f / std::sqrt(3.0f), 1e-6f);  // world +Z is the map's up
}

TEST(Shadow, FitRejectsEmptyBoxesAndZeroDirections) {
    EXPECT_THROW(fitShadow(glm::vec3(1.0f), glm::vec3(-1.0f), {0.0f, 0.0f, -1.0f}), std::invalid_argument);
    EXPECT_THROW(fitShadow(glm::vec3(1.0f), glm::vec3(1.0f), {0.0f, 0.0f, -1.0f}), std::invalid_argument);
    EXPECT_THROW(fitShadow(glm::vec3(-1.0f), glm::vec3(1.0f), glm::vec3(0.0f)), std::invalid_argument);
}

TEST(Shadow, QualityPresets) {
    EXPECT_EQ(shadowMapSize(0), 2048);
    EXPECT_EQ(shadowMapSize(1), 1024);
    EXPECT_EQ(shadowMapSize(2), 512);
    EXPECT_EQ(pcfKernel(0), PcfKernel::Pcf3x3);
    EXPECT_EQ(pcfKernel(1), PcfKernel::Pcf2x2);
    EXPECT_EQ(pcfKernel(2), PcfKernel::Hard1x1);
    EXPECT_THROW(shadowMapSize(3), std::invalid_argument);
    EXPECT_THROW(pcfKernel(-1), std::invalid_argument);
}

// A square occluder at world x ∈ [0.4, 0.6], y ∈ [0.1, 0.3], z = 0.5, facing +Z, seen by a light
// travelling −Z over the box [−1, 1]³; clockwise seen from the light, so a culled pass would drop it.
struct QuadScene {
    std::vector<glm::vec3> positions{{0.4f, 0.1f, 0.5f}, {0.4f, 0.3f, 0.5f}, {0.6f, 0.3f, 0.5f}, {0.6f, 0.1f, 0.5f}};
    std::vector<std::uint32_t> indices{0, 1, 2, 0, 2, 3};
    ShadowFit fit = fitShadow(glm::vec3(-1.0f), glm::vec3(1.0f), {0.0f, 0.0f, -1.0f});
    raster::DrawCall draw() const { return {positions, indices, raster::CullMode::Back}; }
};

// The shadow pass: no culling, DEPTH_COMPONENT24 codes round(z·(2²⁴ − 1)) where covered and 1
// elsewhere, and the occluder (at +X, +Y of the light view) stored in the right half and the
// TOP rows (image orientation), where GL texel rows t > size/2 are.
TEST(Shadow, RenderedQuadHasExpectedCodesAndOrientation) {
    const QuadScene q;
    const raster::DrawCall draws[] = {q.draw()};
    constexpr int kSize = 64;
    const ShadowMap map = renderShadowMap(draws, q.fit, kSize);
    ASSERT_EQ(map.size, kSize);
    ASSERT_EQ(map.depth.size(), static_cast<std::size_t>(kSize * kSize));
    // Depth from the eye at z = √3: d = √3 − 0.5 of 2r = 2√3; z_w = d/(2r), in double.
    const double zw = (std::sqrt(3.0) - 0.5) / (2.0 * std::sqrt(3.0));
    const auto expected = static_cast<std::uint32_t>(std::llround(zw * raster::kDepth24Max));
    int covered = 0;
    for (int row = 0; row < kSize; ++row)
        for (int s = 0; s < kSize; ++s) {
            const std::uint32_t code = map.depth[static_cast<std::size_t>(row) * kSize + s];
            // Texel centre in world x, y: clip x = (s + 0.5)/32 − 1 of r = √3; rows count down.
            const double x = ((s + 0.5) / 32.0 - 1.0) * std::sqrt(3.0);
            const double y = (1.0 - (row + 0.5) / 32.0) * std::sqrt(3.0);
            const bool inside = x > 0.4 && x < 0.6 && y > 0.1 && y < 0.3;
            if (inside) {
                ++covered;
                // float matrices and float window z: within one code of the double value.
                EXPECT_NEAR(static_cast<double>(code), static_cast<double>(expected), 1.0) << "row " << row << ", s " << s;
                EXPECT_GT(s, kSize / 2);
                EXPECT_LT(row, kSize / 2);
            } else {
                EXPECT_EQ(code, raster::kDepth24Max) << "row " << row << ", s " << s;
            }
        }
    EXPECT_GT(covered, 0);
}

// Round trip: behind the occluder (at +X, +Y) is in shadow, its mirror images in x or y are lit,
// and the occluder's own surface is not shadowed by itself (bias).
TEST(Shadow, RenderedQuadShadowsWhatIsBehindIt) {
    const QuadScene q;
    const raster::DrawCall draws[] = {q.draw()};
    const ShadowMap map = renderShadowMap(draws, q.fit, 256);
    for (const PcfKernel k : {PcfKernel::Pcf3x3, PcfKernel::Pcf2x2, PcfKernel::Hard1x1}) {
        const ShadowParams params{k, q.fit.viewProjection()};
        EXPECT_EQ(shadowAmount(params, map, {0.5f, 0.2f, -0.5f}, 1.0f), 1.0f);
        EXPECT_EQ(shadowAmount(params, map, {-0.5f, 0.2f, -0.5f}, 1.0f), 0.0f);
        EXPECT_EQ(shadowAmount(params, map, {0.5f, -0.2f, -0.5f}, 1.0f), 0.0f);
        EXPECT_EQ(shadowAmount(params, map, {0.5f, 0.2f, 0.5f}, 1.0f), 0.0f);
        EXPECT_EQ(shadowAmount(params, map, {0.5f, 0.2f, 0.9f}, 1.0f), 0.0f);  // in front of it
    }
}

// docs/architecture.md §7: the map is bit-identical for one and three threads.
TEST(Shadow, SameMapForOneAndThreeThreads) {
    const QuadScene q;
    const raster::DrawCall draws[] = {q.draw()};
    ShadowMap one, three;
    tbb::task_arena(1).execute([&] { one = renderShadowMap(draws, q.fit, 128); });
    tbb::task_arena(3).execute([&] { three = renderShadowMap(draws, q.fit, 128); });
    EXPECT_TRUE(one.depth == three.depth);
}

}  // namespace
}  // namespace ohref::shading
