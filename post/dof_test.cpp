#include "post/dof.h"

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace ohref::post {
namespace {

using raster::Half;
using raster::Image;
using raster::Rgba16f;

Rgba16f hdr(float r, float g, float b, float a = 1.0f) {
    return {Half::fromFloat(r), Half::fromFloat(g), Half::fromFloat(b), Half::fromFloat(a)};
}

// A small frame: HDR colour, mask (1 = background) and linear view depth.
struct Frame {
    Image<Rgba16f> colour;
    Image<std::uint8_t> mask;
    Image<float> depth;
    Frame(int w, int h, Rgba16f c, float d) : colour(w, h, c), mask(w, h, 1), depth(w, h, d) {}
};

Image<Rgba16f> run(const DofParams& params, const Frame& f, float clearDepth = 100.0f) {
    Image<Rgba16f> out(f.colour.width, f.colour.height);
    DofScratch scratch;
    dof(params, clearDepth, f.colour.view(), f.mask.view(), f.depth.view(), scratch, out.view());
    return out;
}

// A deterministic, varied HDR pattern (no randomness: docs/architecture.md §7).
Rgba16f pattern(int x, int y) {
    return hdr(0.05f + 0.13f * static_cast<float>((x * 7 + y * 3) % 11), 0.5f + 0.25f * static_cast<float>((x + 2 * y) % 5),
               2.0f * static_cast<float>((x * y) % 3), 1.0f);
}

// Exactly representable parameters so the CoC arithmetic is exact in float32.
const DofParams kExact{2.0f, 0.5f, 8.0f};

// docs/algorithms.md §9.6: 0 inside the focal range, maxBlur at focalDistance ± 2·focalRange and
// beyond, maxBlur/2 halfway; all exact here (every intermediate is a short binary fraction).
TEST(Dof, CircleOfConfusionValues) {
    EXPECT_EQ(circleOfConfusion(kExact, 2.0f), 0.0f);
    EXPECT_EQ(circleOfConfusion(kExact, 2.4f), 0.0f);
    EXPECT_EQ(circleOfConfusion(kExact, 1.5f), 0.0f);  // on the range's edge
    EXPECT_EQ(circleOfConfusion(kExact, 3.0f), 8.0f);  // focalDistance + 2·focalRange
    EXPECT_EQ(circleOfConfusion(kExact, 1.0f), 8.0f);  // focalDistance − 2·focalRange
    EXPECT_EQ(circleOfConfusion(kExact, 2.75f), 4.0f);
    EXPECT_EQ(circleOfConfusion(kExact, 1.25f), 4.0f);
    EXPECT_EQ(circleOfConfusion(kExact, 50.0f), 8.0f);  // saturated
    EXPECT_EQ(circleOfConfusion(kExact, std::numeric_limits<float>::quiet_NaN()), 0.0f);  // GPU clamp
    // docs/pipeline.md §3's defaults (1.2, 0.3, 8): float32 round-off of 0.3 and 1.2, a few ulps of 8.
    const DofParams defaults;
    EXPECT_EQ(circleOfConfusion(defaults, 1.2f), 0.0f);
    EXPECT_NEAR(circleOfConfusion(defaults, 1.8f), 8.0f, 1e-5f);
    EXPECT_NEAR(circleOfConfusion(defaults, 1.65f), 4.0f, 1e-5f);
}

// docs/algorithms.md §8.2/§9.6: r_i = sqrt((i + 0.5)/N)·R, θ_i = i·2.399963230; values from a float64
// evaluation, to float32 round-off of cos/sin of a large angle (θ_31 ≈ 74.4 rad).
TEST(Dof, GoldenSpiralTapPositions) {
    const glm::vec2 t0 = goldenSpiralTap(0, kDofTaps, 1.0f);
    EXPECT_EQ(t0.x, 0.125f);
    EXPECT_EQ(t0.y, 0.0f);
    const glm::vec2 t1 = goldenSpiralTap(1, kDofTaps, 1.0f);
    EXPECT_NEAR(t1.x, -0.159645045f, 1e-6f);
    EXPECT_NEAR(t1.y, 0.146247939f, 1e-6f);
    const glm::vec2 t31 = goldenSpiralTap(31, kDofTaps, 1.0f);
    EXPECT_NEAR(t31.x, 0.536595815f, 1e-5f);
    EXPECT_NEAR(t31.y, -0.834529766f, 1e-5f);
    // Scales with the radius; the spec's quoted N = 16 taps (5 decimals).
    EXPECT_NEAR(goldenSpiralTap(1, kDofTaps, 8.0f).x, 8.0f * -0.159645045f, 8e-6f);
    const float quoted16[3][2] = {{-0.22577f, 0.20683f}, {0.03456f, -0.39377f}, {0.28457f, 0.37117f}};
    EXPECT_NEAR(goldenSpiralTap(0, 16, 1.0f).x, 0.17678f, 1e-5f);
    for (int i = 1; i <= 3; ++i) {
        EXPECT_NEAR(goldenSpiralTap(i, 16, 1.0f).x, quoted16[i - 1][0], 1e-5f) << "tap " << i;
        EXPECT_NEAR(goldenSpiralTap(i, 16, 1.0f).y, quoted16[i - 1][1], 1e-5f) << "tap " << i;
    }
}

// docs/algorithms.md §9.6: pixels covered by the character never change, bit for bit, whatever the
// background around them does; the background does blur (the pass is not a copy).
TEST(Dof, CharacterPixelsBitIdentical) {
    Frame f(16, 16, hdr(0, 0, 0), 50.0f);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            f.colour(x, y) = pattern(x, y);
            f.mask(x, y) = (x >= 5 && x < 11 && y >= 4 && y < 12) ? 0 : 1;
            f.depth(x, y) = f.mask(x, y) ? 50.0f : 1.2f + 0.01f * static_cast<float>(x);
        }
    const Image<Rgba16f> out = run(DofParams{}, f);
    int changed = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            if (f.mask(x, y) == 0)
                EXPECT_EQ(out(x, y), f.colour(x, y)) << "character pixel (" << x << ", " << y << ")";
            else
                changed += out(x, y) == f.colour(x, y) ? 0 : 1;
        }
    EXPECT_GT(changed, 100);
}

// coc = 0 (inside the focal range) gives exactly the input, even among blurred neighbours; so does
// a clear pixel when the clear depth is in focus.
TEST(Dof, InFocusBackgroundUnchanged) {
    Frame f(8, 8, hdr(0, 0, 0), 10.0f);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) f.colour(x, y) = pattern(x, y);
    f.depth(3, 3) = 2.25f;  // |d − 2| ≤ 0.5
    f.depth(5, 2) = 0.0f;   // nothing drawn: read as the clear depth
    Image<Rgba16f> out = run(kExact, f, 2.0f);
    EXPECT_EQ(out(3, 3), f.colour(3, 3));
    EXPECT_EQ(out(5, 2), f.colour(5, 2));
    EXPECT_NE(out(4, 3), f.colour(4, 3));
    // A far clear depth blurs the undrawn pixel instead.
    out = run(kExact, f, 100.0f);
    EXPECT_NE(out(5, 2), f.colour(5, 2));
}

// A mean of equal taps is the tap: a constant background stays constant. Tolerance one fp16 ulp
// below: mix(c, c, α) = c·(1 − α) + c·α may round one float ulp below c, and the toward-zero
// store (§9.5) then drops to the half below (not observed on these values, but not excluded).
TEST(Dof, ConstantBackgroundStaysConstant) {
    const Rgba16f c = hdr(0.3f, 0.7f, 2.5f, 1.0f);
    Frame f(12, 10, c, 100.0f);
    const Image<Rgba16f> out = run(DofParams{}, f);
    auto ulpsBelow = [](Half got, Half want) { return static_cast<int>(want.bits) - static_cast<int>(got.bits); };
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 12; ++x) {
            const Rgba16f& o = out(x, y);
            for (auto [got, want] : {std::pair{o.r, c.r}, std::pair{o.g, c.g}, std::pair{o.b, c.b}, std::pair{o.a, c.a}}) {
                const int d = ulpsBelow(got, want);
                EXPECT_TRUE(d == 0 || d == 1) << "pixel (" << x << ", " << y << "): " << got.toFloat() << " vs "
                                              << want.toFloat();
            }
        }
}

// An independent float64 port of §9.6 for one pixel, for the exclusion test.
double referenceRed(const Frame& f, int x, int y, double coc) {
    const int w = f.colour.width, h = f.colour.height;
    auto texel = [&](int i, int j) { return static_cast<double>(f.colour(std::clamp(i, 0, w - 1), std::clamp(j, 0, h - 1)).r.toFloat()); };
    double sum = texel(x, y), weight = 1.0;
    for (int i = 0; i < 32; ++i) {
        const double r = std::sqrt((i + 0.5) / 32.0) * coc, theta = i * 2.399963230;
        const double px = x + 0.5 + r * std::cos(theta), py = y + 0.5 + r * std::sin(theta);
        const int nx = std::clamp(static_cast<int>(std::floor(px)), 0, w - 1);
        const int ny = std::clamp(static_cast<int>(std::floor(py)), 0, h - 1);
        if (f.mask(nx, ny) == 0) continue;
        const double sx = px - 0.5, sy = py - 0.5, a = sx - std::floor(sx), b = sy - std::floor(sy);
        const int i0 = static_cast<int>(std::floor(sx)), j0 = static_cast<int>(std::floor(sy));
        sum += (1 - b) * ((1 - a) * texel(i0, j0) + a * texel(i0 + 1, j0)) +
               b * ((1 - a) * texel(i0, j0 + 1) + a * texel(i0 + 1, j0 + 1));
        weight += 1.0;
    }
    return sum / weight;
}

// §9.6: a tap whose nearest pixel is the character does not count. A dark background pixel beside
// a bright character block: its mean matches the float64 port of the rule (to fp16 and float32
// round-off at 1000), and stays far below what counting those taps would give: only the bilinear
// half-texel next to the block (which §9.6 keeps) reaches it.
TEST(Dof, TapsOnCharacterExcluded) {
    Frame f(16, 16, hdr(0.0f, 0.0f, 0.0f), 100.0f);
    for (int y = 0; y < 16; ++y)
        for (int x = 10; x < 16; ++x) {
            f.colour(x, y) = hdr(1000.0f, 1000.0f, 1000.0f);
            f.mask(x, y) = 0;
            f.depth(x, y) = 1.2f;
        }
    const Image<Rgba16f> out = run(kExact, f);
    for (int x : {6, 8, 9}) {
        const double want = referenceRed(f, x, 8, 8.0);
        EXPECT_NEAR(out(x, 8).r.toFloat(), want, 1.0 + 1e-3 * want) << "pixel (" << x << ", 8)";
    }
    // The pixel beside the block: with the character's taps counted, about a third of the 33 taps
    // (those right of x = 10) would each bring ~1000.
    Frame all = f;
    for (int y = 0; y < 16; ++y)
        for (int x = 10; x < 16; ++x) all.mask(x, y) = 1;
    const double counted = referenceRed(all, 9, 8, 8.0);
    EXPECT_GT(counted, 200.0);
    EXPECT_LT(out(9, 8).r.toFloat(), 0.5 * counted);
    // Pixel 1's farthest tap is at 1.5 + 8·sqrt(31.5/32) ≈ 9.44 < 9.5: no bilinear footprint
    // reaches column 10, so it stays exactly black.
    EXPECT_EQ(out(1, 8).r.toFloat(), 0.0f);
}

// docs/architecture.md §7: one thread and the default arena give the same bits.
TEST(Dof, OneThreadMatchesMany) {
    Frame f(40, 70, hdr(0, 0, 0), 100.0f);
    for (int y = 0; y < 70; ++y)
        for (int x = 0; x < 40; ++x) {
            f.colour(x, y) = pattern(x, y);
            f.mask(x, y) = ((x / 7 + y / 9) % 3) ? 1 : 0;
            f.depth(x, y) = 0.5f + 0.05f * static_cast<float>(x + y);
        }
    const Image<Rgba16f> many = run(DofParams{}, f);
    Image<Rgba16f> one;
    tbb::task_arena(1).execute([&] { one = run(DofParams{}, f); });
    for (int y = 0; y < 70; ++y)
        for (int x = 0; x < 40; ++x) ASSERT_EQ(one(x, y), many(x, y)) << "pixel (" << x << ", " << y << ")";
}

// post/dof.h DofScratch: one scratch reused across calls, first for a larger frame with other
// content, then for a smaller one and again for that one, gives the bits of a fresh scratch, and
// the repeated call keeps the planes where they were (it allocates nothing).
TEST(Dof, ReusedScratchGivesFreshScratchBits) {
    const Frame big(53, 31, hdr(9.0f, 8.0f, 7.0f), 0.3f);
    Frame frame(40, 24, hdr(0, 0, 0), 100.0f);
    for (int y = 0; y < frame.colour.height; ++y)
        for (int x = 0; x < frame.colour.width; ++x) {
            frame.colour(x, y) = pattern(x, y);
            frame.mask(x, y) = ((x / 5 + y / 7) % 3) ? 1 : 0;
            frame.depth(x, y) = 0.5f + 0.07f * static_cast<float>(x + y);
        }
    const Frame& f = frame;
    const Image<Rgba16f> fresh = run(DofParams{}, f);
    DofScratch scratch;
    Image<Rgba16f> scratchOut(big.colour.width, big.colour.height);
    dof(DofParams{}, 100.0f, big.colour.view(), big.mask.view(), big.depth.view(), scratch, scratchOut.view());
    for (int pass = 0; pass < 2; ++pass) {
        const float* planes = scratch.planes.data();
        Image<Rgba16f> out(f.colour.width, f.colour.height);
        dof(DofParams{}, 100.0f, f.colour.view(), f.mask.view(), f.depth.view(), scratch, out.view());
        EXPECT_EQ(scratch.planes.data(), planes) << "call " << pass << " reallocated the scratch";
        EXPECT_EQ(scratch.planes.size(), dofScratchFloats(f.colour.width, f.colour.height));
        for (int y = 0; y < f.colour.height; ++y)
            for (int x = 0; x < f.colour.width; ++x)
                ASSERT_EQ(out(x, y), fresh(x, y)) << "call " << pass << ", pixel (" << x << ", " << y << ")";
    }
}

}  // namespace
}  // namespace ohref::post
