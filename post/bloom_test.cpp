#include "post/bloom.h"

#include "shading/color.h"

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace ohref::post {
namespace {

using raster::Half;
using raster::Image;
using raster::Rgba16f;

Rgba16f rgba(float r, float g, float b, float a) {
    return {Half::fromFloat(r), Half::fromFloat(g), Half::fromFloat(b), Half::fromFloat(a)};
}

// Σ of the red channel in float64 (exact for the few hundred fp16 values summed here).
double sumRed(const Image<Rgba16f>& img) {
    double sum = 0.0;
    for (const Rgba16f& p : img.pixels) sum += p.r.toFloat();
    return sum;
}

float maxRed(const Image<Rgba16f>& img) {
    float m = 0.0f;
    for (const Rgba16f& p : img.pixels) m = std::max(m, p.r.toFloat());
    return m;
}

// A fixed hash of (x, y, channel) to [0, 1): test inputs without a generator (docs/architecture.md §7).
float hash01(int x, int y, int c) {
    std::uint32_t h = static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u ^
                      static_cast<std::uint32_t>(c) * 83492791u;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return static_cast<float>(h & 0xffffu) / 65536.0f;
}

// An HDR test image: colours in [0, 3) (about a third of the pixels bright at threshold 0.9),
// alpha in [0, 1).
Image<Rgba16f> hashImage(int w, int h) {
    Image<Rgba16f> img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            img(x, y) = rgba(3.0f * hash01(x, y, 0), 3.0f * hash01(x, y, 1), 3.0f * hash01(x, y, 2), hash01(x, y, 3));
    return img;
}

// The 64×64 impulse of docs/algorithms.md §3.2 step 4: one texel of value 1 at (31, 31).
Image<Rgba16f> impulse64() {
    Image<Rgba16f> img(64, 64, Rgba16f{});
    img(31, 31) = rgba(1.0f, 1.0f, 1.0f, 1.0f);
    return img;
}

// fp16 stores round toward zero (§9.5): a value v loses less than one ulp, 2^-10·v for normal
// halves, and each of the chain's stores can lose it again.
double fp16Tolerance(double value, int stores) {
    return stores * std::ldexp(std::fabs(value), -10) + stores * std::ldexp(1.0, -24);
}

// docs/algorithms.md §9.2: offset = 1 + 2·radius; radius 0 is offset 1, the default 0.4 is 1.8.
TEST(Bloom, RadiusZeroIsOffsetOne) {
    EXPECT_EQ(bloomOffset(0.0f), 1.0f);
    EXPECT_EQ(bloomOffset(0.4f), 1.8f);
}

// docs/algorithms.md §3.2 step 4: with offset 1 each Down of the impulse is a 2×2 box, so every level
// keeps the energy exactly (Σ·area = 1) and L4 (4×4) is 0.00390625 at (1, 1), zero elsewhere.
TEST(Bloom, ImpulseDownLevelsKeepEnergy) {
    const Image<Rgba16f> hdr = impulse64();
    Image<Rgba16f> out(64, 64);
    BloomScratch scratch;
    bloom({.threshold = 0.9f, .intensity = 1.0f, .radius = 0.0f}, hdr.view(), scratch, out.view());

    EXPECT_EQ(sumRed(scratch.bright), 1.0);
    const int sizes[] = {32, 16, 8, 4};
    const float peaks[] = {0.25f, 0.0625f, 0.015625f, 0.00390625f};
    const int peakAt[] = {15, 7, 3, 1};
    for (int k = 0; k < 4; ++k) {
        const Image<Rgba16f>& level = scratch.down[k];
        SCOPED_TRACE(::testing::Message() << "L" << (k + 1));
        ASSERT_EQ(level.width, sizes[k]);
        ASSERT_EQ(level.height, sizes[k]);
        // Σ·area, area relative to the source texel: one L_k texel covers 4^k source texels.
        EXPECT_EQ(sumRed(level) * std::ldexp(1.0, 2 * (k + 1)), 1.0);
        for (int y = 0; y < level.height; ++y)
            for (int x = 0; x < level.width; ++x)
                EXPECT_EQ(level(x, y).r.toFloat(), x == peakAt[k] && y == peakAt[k] ? peaks[k] : 0.0f)
                    << "pixel (" << x << ", " << y << ")";
    }
}

// docs/algorithms.md §3.2 step 4, additive chain (U_k = Up(U_{k+1}) + L_k, then Up to 64×64):
// Σ = 3.976471304 and 6.352087e-2 at (31, 31), float64 values; ours are fp16 levels rounded toward
// zero, 4 lossy stores deep (L1..L4 are exact, then U3, U2, U1, bloom), hence the tolerance.
// Measured: Σ = 3.971182, (31, 31) = 6.347656e-2 (toward zero biases every store down, 0.13%).
TEST(Bloom, ImpulseAdditiveChainMatchesAlgorithms32) {
    const Image<Rgba16f> hdr = impulse64();
    Image<Rgba16f> out(64, 64);
    BloomScratch scratch;
    bloom({.threshold = 0.9f, .intensity = 1.0f, .radius = 0.0f}, hdr.view(), scratch, out.view());

    EXPECT_EQ(scratch.up[3].pixels, scratch.down[3].pixels) << "U4 = L4";
    EXPECT_NEAR(sumRed(scratch.bloom), 3.976471304, fp16Tolerance(3.976471304, 4));
    EXPECT_NEAR(scratch.bloom(31, 31).r.toFloat(), 6.352087e-2, fp16Tolerance(6.352087e-2, 4) + 5e-9);
    // The composite with intensity 1: the impulse texel is 1 + bloom, the rest is the bloom.
    EXPECT_EQ(out(31, 31).r.toFloat(), Half::fromFloat(1.0f + scratch.bloom(31, 31).r.toFloat()).toFloat());
    EXPECT_EQ(out(0, 0).r, scratch.bloom(0, 0).r);
}

// docs/algorithms.md §3.2 step 4, Bjørge's pure chain (each Up reads only the previous Up) from L4 back
// to 64×64: Σ = 0.976471304 (border leakage), U0(31,31) = 6.104886e-4, U0(32,32) = 5.745286e-4,
// max = 7.323268e-4. Four fp16 stores after the exact L4. Measured: Σ = 0.975002,
// 6.093979e-4, 5.736351e-4, max 7.314682e-4.
TEST(Bloom, ImpulsePureChainMatchesAlgorithms32) {
    const Image<Rgba16f> hdr = impulse64();
    Image<Rgba16f> out(64, 64);
    BloomScratch scratch;
    bloom({.threshold = 0.9f, .intensity = 1.0f, .radius = 0.0f}, hdr.view(), scratch, out.view());

    Image<Rgba16f> u = scratch.down[3];
    for (int size : {8, 16, 32, 64}) {
        Image<Rgba16f> next(size, size);
        kawaseUp(std::as_const(u).view(), 1.0f, next.view());
        u = std::move(next);
    }
    EXPECT_NEAR(sumRed(u), 0.976471304, fp16Tolerance(0.976471304, 4));
    EXPECT_NEAR(u(31, 31).r.toFloat(), 6.104886e-4, fp16Tolerance(6.104886e-4, 4) + 5e-11);
    EXPECT_NEAR(u(32, 32).r.toFloat(), 5.745286e-4, fp16Tolerance(5.745286e-4, 4) + 5e-11);
    EXPECT_NEAR(maxRed(u), 7.323268e-4, fp16Tolerance(7.323268e-4, 4) + 5e-11);
}

// docs/algorithms.md §9.2 "exceeds": a pixel whose Rec.709 luminance equals the threshold is black; one
// float below the luminance keeps the whole pixel (alpha included); one float above is black.
TEST(Bloom, BrightPassKeepsOnlyLuminanceAboveThreshold) {
    Image<Rgba16f> src(1, 1, rgba(1.25f, 0.75f, 0.5f, 0.625f));
    const Rgba16f p = src(0, 0);
    const float lum = shading::luminanceRec709({p.r.toFloat(), p.g.toFloat(), p.b.toFloat()});
    Image<Rgba16f> dst(1, 1);

    bloomBrightPass(lum, std::as_const(src).view(), dst.view());
    EXPECT_EQ(dst(0, 0), Rgba16f{}) << "at the threshold";
    bloomBrightPass(std::nextafter(lum, 0.0f), std::as_const(src).view(), dst.view());
    EXPECT_EQ(dst(0, 0), p) << "below the threshold";
    bloomBrightPass(std::nextafter(lum, 2.0f), std::as_const(src).view(), dst.view());
    EXPECT_EQ(dst(0, 0), Rgba16f{}) << "above the threshold";

    // The same through the pass, which stores its bright pass in the scratch.
    BloomScratch scratch;
    Image<Rgba16f> out(1, 1);
    bloom({.threshold = lum, .intensity = 0.15f, .radius = 0.4f}, std::as_const(src).view(), scratch, out.view());
    EXPECT_EQ(scratch.bright(0, 0), Rgba16f{});
    EXPECT_EQ(out(0, 0), p) << "nothing bright: the bloom is 0";
}

// docs/architecture.md §6 property: a Kawase step (Down or Up, any offset, odd sizes) preserves a constant
// image to one fp16 ulp (the bilinear mix and the /8, /12 are float32; the store rounds toward zero).
TEST(Bloom, KawaseStepPreservesConstant) {
    const float c = Half::fromFloat(0.7269474f).toFloat();  // 0.7265625, fp16 ulp 2^-11 in [0.5, 1)
    const double ulp = std::ldexp(1.0, -11);
    Image<Rgba16f> big(17, 9, rgba(c, c, c, c));
    Image<Rgba16f> small(8, 4, rgba(c, c, c, c));
    for (float offset : {1.0f, 1.8f, 3.0f}) {
        SCOPED_TRACE(::testing::Message() << "offset " << offset);
        Image<Rgba16f> down(8, 4), up(17, 9);
        kawaseDown(std::as_const(big).view(), offset, down.view());
        kawaseUp(std::as_const(small).view(), offset, up.view());
        for (const Image<Rgba16f>* img : {&down, &up})
            for (int y = 0; y < img->height; ++y)
                for (int x = 0; x < img->width; ++x) {
                    const Rgba16f& q = (*img)(x, y);
                    for (Half h : {q.r, q.g, q.b, q.a})
                        EXPECT_NEAR(h.toFloat(), c, ulp) << img->width << "x" << img->height << " pixel (" << x << ", "
                                                         << y << ")";
                }
    }
}

// docs/algorithms.md §3.1: with an exact 2:1 ratio and offset 1, Down is the 2×2 box. Inputs are
// multiples of 1/8 below 4, so every float32 step is exact and the bits can be compared.
TEST(Bloom, DownWithOffsetOneIsTwoByTwoBox) {
    Image<Rgba16f> src(16, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) {
            const float v = std::floor(32.0f * hash01(x, y, 0)) / 8.0f;
            src(x, y) = rgba(v, v, v, v);
        }
    Image<Rgba16f> dst(8, 4);
    kawaseDown(std::as_const(src).view(), 1.0f, dst.view());
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) {
            const float box = (src(2 * x, 2 * y).r.toFloat() + src(2 * x + 1, 2 * y).r.toFloat() +
                               src(2 * x, 2 * y + 1).r.toFloat() + src(2 * x + 1, 2 * y + 1).r.toFloat()) /
                              4.0f;
            EXPECT_EQ(dst(x, y).r.toFloat(), box) << "pixel (" << x << ", " << y << ")";
        }
}

// docs/algorithms.md §3.2 step 2: level sizes max(1, floor(size/2)); 17×9 → 8×4, 4×2, 2×1, 1×1. Each
// up[k] has down[k]'s size; bright and bloom have the internal size.
TEST(Bloom, LevelSizesForOddSizes) {
    const Image<Rgba16f> hdr = hashImage(17, 9);
    Image<Rgba16f> out(17, 9);
    BloomScratch scratch;
    bloom({}, hdr.view(), scratch, out.view());
    const int widths[] = {8, 4, 2, 1}, heights[] = {4, 2, 1, 1};
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(scratch.down[k].width, widths[k]) << "L" << (k + 1);
        EXPECT_EQ(scratch.down[k].height, heights[k]) << "L" << (k + 1);
        EXPECT_EQ(scratch.up[k].width, widths[k]) << "U" << (k + 1);
        EXPECT_EQ(scratch.up[k].height, heights[k]) << "U" << (k + 1);
    }
    EXPECT_EQ(scratch.bright.width, 17);
    EXPECT_EQ(scratch.bright.height, 9);
    EXPECT_EQ(scratch.bloom.width, 17);
    EXPECT_EQ(scratch.bloom.height, 9);

    // A 1×1 image stays 1×1 at every level, and the scratch shrinks to it when reused.
    const Image<Rgba16f> one(1, 1, rgba(2.0f, 2.0f, 2.0f, 1.0f));
    Image<Rgba16f> oneOut(1, 1);
    bloom({}, one.view(), scratch, oneOut.view());
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(scratch.down[k].width, 1);
        EXPECT_EQ(scratch.down[k].height, 1);
    }
    EXPECT_EQ(bloomLevelSize(1), 1);
    EXPECT_EQ(bloomLevelSize(3), 1);
    EXPECT_EQ(bloomLevelSize(1081), 540);
}

// docs/pipeline.md §5.5: HDR += 0·bloom leaves HDR bit for bit (finite, non-negative inputs).
TEST(Bloom, IntensityZeroLeavesHdrUnchanged) {
    const Image<Rgba16f> hdr = hashImage(37, 23);
    Image<Rgba16f> out(37, 23);
    BloomScratch scratch;
    bloom({.threshold = 0.9f, .intensity = 0.0f, .radius = 0.4f}, hdr.view(), scratch, out.view());
    ASSERT_GT(maxRed(scratch.bloom), 0.0f) << "the test needs a non-zero bloom";
    for (int y = 0; y < 23; ++y)
        for (int x = 0; x < 37; ++x) EXPECT_EQ(out(x, y), hdr(x, y)) << "pixel (" << x << ", " << y << ")";
}

// bloom.h: hdrOut keeps hdrIn's alpha bits; only rgb receives the bloom. In place (hdrOut = hdrIn)
// gives the same bits as a separate output.
TEST(Bloom, KeepsAlphaAndWorksInPlace) {
    const Image<Rgba16f> hdr = hashImage(40, 30);
    Image<Rgba16f> out(40, 30);
    BloomScratch scratch;
    bloom({}, hdr.view(), scratch, out.view());
    Image<Rgba16f> inPlace = hdr;
    BloomScratch scratch2;
    bloom({}, std::as_const(inPlace).view(), scratch2, inPlace.view());
    bool anyChanged = false;
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) {
            EXPECT_EQ(out(x, y).a, hdr(x, y).a) << "pixel (" << x << ", " << y << ")";
            EXPECT_EQ(inPlace(x, y), out(x, y)) << "pixel (" << x << ", " << y << ")";
            anyChanged = anyChanged || !(out(x, y) == hdr(x, y));
        }
    EXPECT_TRUE(anyChanged);
}

// docs/architecture.md §7 metamorphic: 1 thread and 4 threads give the same bits, at every level.
TEST(Bloom, OneAndFourThreadsBitIdentical) {
    const Image<Rgba16f> hdr = hashImage(131, 77);
    Image<Rgba16f> out1(131, 77), out4(131, 77);
    BloomScratch s1, s4;
    tbb::task_arena(1).execute([&] { bloom({}, hdr.view(), s1, out1.view()); });
    tbb::task_arena(4).execute([&] { bloom({}, hdr.view(), s4, out4.view()); });
    EXPECT_EQ(out1.pixels, out4.pixels);
    EXPECT_EQ(s1.bloom.pixels, s4.bloom.pixels);
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(s1.down[k].pixels, s4.down[k].pixels) << "L" << (k + 1);
        EXPECT_EQ(s1.up[k].pixels, s4.up[k].pixels) << "U" << (k + 1);
    }
}

// The frame runs the chain as its passes, one step each (bloomBrightStep … bloomUpsampleStep);
// bloom() is the same steps. Each step reads the levels of docs/algorithms.md §3.2: written out here
// with the filters themselves, the levels are bit for bit the steps'.
TEST(Bloom, StepsAreTheChainOfTheFilters) {
    const Image<Rgba16f> hdr = hashImage(67, 41);
    const float offset = bloomOffset(0.4f);
    // By hand: L0 = bright, L_k = Down(L_{k−1}), U4 = L4, U_k = Up(U_{k+1}) + L_k, bloom = Up(U1).
    Image<Rgba16f> bright(67, 41);
    bloomBrightPass(0.9f, hdr.view(), bright.view());
    std::array<Image<Rgba16f>, kBloomLevels> down, up;
    const Image<Rgba16f>* above = &bright;
    for (int k = 0; k < kBloomLevels; ++k) {
        down[k] = Image<Rgba16f>(bloomLevelSize(above->width), bloomLevelSize(above->height));
        kawaseDown(above->view(), offset, down[k].view());
        above = &down[k];
    }
    up[3] = down[3];
    for (int k = 2; k >= 0; --k) {
        up[k] = Image<Rgba16f>(down[k].width, down[k].height);
        kawaseUpAdd(std::as_const(up[k + 1]).view(), offset, std::as_const(down[k]).view(), up[k].view());
    }
    Image<Rgba16f> glow(67, 41);
    kawaseUp(std::as_const(up[0]).view(), offset, glow.view());

    // The steps, in the frame's pass order, on an empty scratch and on one already sized.
    BloomScratch s;
    for (int run = 0; run < 2; ++run) {
        bloomBrightStep(0.9f, hdr.view(), s);
        for (int k = 1; k <= kBloomLevels; ++k) bloomDownStep(k, offset, s);
        for (int k = kBloomLevels; k >= 1; --k) bloomUpStep(k, offset, s);
        bloomUpsampleStep(offset, 67, 41, s);
        EXPECT_EQ(s.bright.pixels, bright.pixels);
        for (int k = 0; k < kBloomLevels; ++k) {
            EXPECT_EQ(s.down[k].pixels, down[k].pixels) << "L" << (k + 1);
            EXPECT_EQ(s.up[k].pixels, up[k].pixels) << "U" << (k + 1);
        }
        EXPECT_EQ(s.bloom.pixels, glow.pixels);
    }
    // bloom() is the steps, then the composite.
    BloomScratch fresh;
    Image<Rgba16f> out(67, 41), expected(67, 41);
    bloom({}, hdr.view(), fresh, out.view());
    bloomComposite(BloomParams{}.intensity, hdr.view(), std::as_const(glow).view(), expected.view());
    EXPECT_EQ(out.pixels, expected.pixels);
}

// docs/algorithms.md §3.1 tap by tap, for the row-cached filters: one bilinear CLAMP_TO_EDGE fetch
// (§7.5) per tap, per channel, in the shader's order, each a plain float32 expression.
struct TapFetch {
    const Image<Rgba16f>& src;
    float hx, hy;
    std::array<float, 4> at(float u, float v) const {
        const float x = (u * static_cast<float>(src.width)) - 0.5f, y = (v * static_cast<float>(src.height)) - 0.5f;
        const float fx = std::floor(x), fy = std::floor(y);
        const float a = x - fx, b = y - fy;
        const int i = static_cast<int>(fx), j = static_cast<int>(fy);
        const int x0 = std::clamp(i, 0, src.width - 1), x1 = std::clamp(i + 1, 0, src.width - 1);
        const int y0 = std::clamp(j, 0, src.height - 1), y1 = std::clamp(j + 1, 0, src.height - 1);
        std::array<float, 4> out{};
        for (int c = 0; c < 4; ++c) {
            const auto t = [&](int tx, int ty) { return channel(src(tx, ty), c); };
            const float top = (t(x0, y0) * (1.0f - a)) + (t(x1, y0) * a);
            const float bottom = (t(x0, y1) * (1.0f - a)) + (t(x1, y1) * a);
            out[c] = (top * (1.0f - b)) + (bottom * b);
        }
        return out;
    }
    static float channel(const Rgba16f& p, int c) { return (c == 0 ? p.r : c == 1 ? p.g : c == 2 ? p.b : p.a).toFloat(); }
};

// §3.1 Down and Up of pixel (x, y) of a dst of size w × h, tap by tap.
Rgba16f downByTaps(const TapFetch& f, int x, int y, int w, int h) {
    const float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(w), v = (static_cast<float>(y) + 0.5f) / static_cast<float>(h);
    const std::array<std::array<float, 4>, 5> t = {f.at(u + 0.0f, v + 0.0f), f.at(u + (-f.hx), v + (-f.hy)), f.at(u + f.hx, v + f.hy),
                                                   f.at(u + f.hx, v + (-f.hy)), f.at(u + (-f.hx), v + f.hy)};
    std::array<float, 4> r{};
    for (int c = 0; c < 4; ++c) r[c] = (((((t[0][c] * 4.0f) + t[1][c]) + t[2][c]) + t[3][c]) + t[4][c]) / 8.0f;
    return rgba(r[0], r[1], r[2], r[3]);
}

Rgba16f upByTaps(const TapFetch& f, int x, int y, int w, int h) {
    const float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(w), v = (static_cast<float>(y) + 0.5f) / static_cast<float>(h);
    const float hx2 = 2.0f * f.hx, hy2 = 2.0f * f.hy;
    const std::array<std::array<float, 4>, 8> t = {
        f.at(u + (-hx2), v + 0.0f),     f.at(u + hx2, v + 0.0f),     f.at(u + 0.0f, v + hy2),         f.at(u + 0.0f, v + (-hy2)),
        f.at(u + (-f.hx), v + f.hy),    f.at(u + f.hx, v + f.hy),    f.at(u + f.hx, v + (-f.hy)),     f.at(u + (-f.hx), v + (-f.hy))};
    std::array<float, 4> r{};
    for (int c = 0; c < 4; ++c) {
        const float axis = ((t[0][c] + t[1][c]) + t[2][c]) + t[3][c];
        const float diagonal = ((t[4][c] + t[5][c]) + t[6][c]) + t[7][c];
        r[c] = (axis + (2.0f * diagonal)) / 12.0f;
    }
    return rgba(r[0], r[1], r[2], r[3]);
}

// post/bloom.cpp caches each source row's horizontal mixes across destination rows, in strips of
// columns: Down and Up give the bits of §3.1 evaluated tap by tap, at the default offset and at
// offset 13, whose taps span more source rows than the cache holds (rows computed again).
TEST(Bloom, RowCachedFiltersMatchTapByTap) {
    const Image<Rgba16f> src = hashImage(301, 45);  // Down and Up both span several column strips
    for (float offset : {bloomOffset(0.4f), bloomOffset(6.0f)}) {
        const TapFetch fetch{src, offset * (0.5f / 301.0f), offset * (0.5f / 45.0f)};
        Image<Rgba16f> down(150, 22), up(602, 90);
        kawaseDown(src.view(), offset, down.view());
        kawaseUp(src.view(), offset, up.view());
        for (int y = 0; y < down.height; ++y)
            for (int x = 0; x < down.width; ++x)
                ASSERT_EQ(down(x, y), downByTaps(fetch, x, y, down.width, down.height)) << "down, offset " << offset << ", (" << x << ", " << y << ")";
        for (int y = 0; y < up.height; ++y)
            for (int x = 0; x < up.width; ++x)
                ASSERT_EQ(up(x, y), upByTaps(fetch, x, y, up.width, up.height)) << "up, offset " << offset << ", (" << x << ", " << y << ")";
    }
}

}  // namespace
}  // namespace ohref::post
