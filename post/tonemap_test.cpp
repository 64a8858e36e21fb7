#include "post/tonemap.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>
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
using raster::Rgba8;

// docs/algorithms.md §8.3 quotes 7 decimals: half a unit of the last place plus float32 round-off.
float quoted(float value) {
    return 5e-8f + 1e-6f * std::fabs(value);
}

// An independent float64 port of the pass for one channel value: ACES, ^(1/2.2), ×255. Returns
// the unrounded unorm8 code so a test can see how far it is from a rounding boundary.
double referenceCode(double x) {
    const double y = std::clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
    return std::pow(y, 1.0 / 2.2) * 255.0;
}

double referenceGamma(double x) {
    return referenceCode(x) / 255.0;
}

Rgba16f hdr(float r, float g, float b) {
    return {Half::fromFloat(r), Half::fromFloat(g), Half::fromFloat(b), Half::fromFloat(1.0f)};
}

// docs/algorithms.md §8.3 table: ACES(x), its ^(1/2.2), the 8-bit code, and ACES(0.6x).
TEST(Tonemap, MatchesAlgorithms83Table) {
    struct Row {
        float x, aces, gamma;
        std::uint8_t code;
        float aces06;
    };
    const Row rows[] = {{0.18f, 0.2668989f, 0.5485908f, 140, 0.1401196f},
                        {0.5f, 0.6163070f, 0.8025151f, 205, 0.4384917f},
                        {1.0f, 0.8037975f, 0.9054925f, 231, 0.6732905f},
                        {2.0f, 0.9148551f, 0.9603573f, 245, 0.8397129f},
                        {10.0f, 1.0f, 1.0f, 255, 0.9931988f}};
    for (const Row& row : rows) {
        SCOPED_TRACE(::testing::Message() << "x = " << row.x);
        const float aces = ACESFilm(glm::vec3(row.x)).g;
        EXPECT_NEAR(aces, row.aces, quoted(row.aces));
        EXPECT_NEAR(std::pow(aces, kDisplayGammaExponent), row.gamma, quoted(row.gamma));
        EXPECT_NEAR(ACESFilm(glm::vec3(0.6f * row.x)).b, row.aces06, quoted(row.aces06));
        const Rgba8 px = tonemapPixel(glm::vec3(row.x));
        EXPECT_EQ(px.r, row.code);
        EXPECT_EQ(px.g, row.code);
        EXPECT_EQ(px.b, row.code);
    }
}

// The shader's 1.0/2.2 folded in float32 is 1.0f/2.2f, one float below float(1/2.2).
TEST(Tonemap, DisplayExponentIsFloatFold) {
    EXPECT_EQ(kDisplayGammaExponent, 0.45454544f);
    EXPECT_LT(kDisplayGammaExponent, static_cast<float>(1.0 / 2.2));
}

// A hand-made 4×2 HDR image against a float64 port: every byte exact. Each expected code is
// checked to lie at least 0.01 LSB from a .5 rounding boundary (float32 is within ~3e-4 LSB of
// float64 here), so float vs double cannot legitimately round differently; no tie cases occur.
TEST(Tonemap, HandMadeImageExactBytes) {
    const glm::vec3 colours[8] = {{0.0f, 0.0f, 0.0f},   {0.18f, 0.5f, 1.0f},   {2.0f, 10.0f, 0.05f},
                                  {65504.0f, 1e3f, 20.0f}, {0.01f, 0.02f, 0.03f}, {0.7f, 0.3f, 0.1f},
                                  {1.5f, 1.5f, 1.5f},   {4.0f, 0.25f, 0.125f}};
    Image<Rgba16f> in(4, 2);
    for (int i = 0; i < 8; ++i) in(i % 4, i / 4) = hdr(colours[i].r, colours[i].g, colours[i].b);
    Image<Rgba8> out(4, 2, Rgba8{1, 2, 3, 4});
    tonemap(TonemapParams{}, std::as_const(in).view(), out.view());

    auto expectedByte = [](double code, const char* what) {
        const double frac = code - std::floor(code);
        EXPECT_GT(std::fabs(frac - 0.5), 0.01) << what << " code " << code << " is too near a tie";
        return static_cast<std::uint8_t>(std::lround(std::clamp(code, 0.0, 255.0)));
    };
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 4; ++x) {
            SCOPED_TRACE(::testing::Message() << "pixel (" << x << ", " << y << ")");
            const Rgba16f& h = in(x, y);
            const double r = h.r.toFloat(), g = h.g.toFloat(), b = h.b.toFloat();  // the stored halves
            const double luma = 0.299 * referenceGamma(r) + 0.587 * referenceGamma(g) + 0.114 * referenceGamma(b);
            const Rgba8 px = out(x, y);
            EXPECT_EQ(px.r, expectedByte(referenceCode(r), "r"));
            EXPECT_EQ(px.g, expectedByte(referenceCode(g), "g"));
            EXPECT_EQ(px.b, expectedByte(referenceCode(b), "b"));
            EXPECT_EQ(px.a, expectedByte(luma * 255.0, "luma"));
        }
    }
}

// §9.1: alpha is the luma of the float gamma colour, quantized once; it is not recomputed from
// the stored bytes. Along a ramp of colours some codes of the two definitions differ; every alpha
// must follow the float one (ramp points within 0.01 LSB of a tie are skipped).
TEST(Tonemap, LumaFromFloatGammaColour) {
    int disagreements = 0;
    for (int i = 1; i < 2000 && disagreements < 20; ++i) {
        const glm::vec3 c(0.001f * i, 0.0007f * i, 0.0013f * i);
        const Rgba8 px = tonemapPixel(c);
        const glm::vec3 ldr = ACESFilm(c);
        const double gr = std::pow(ldr.r, kDisplayGammaExponent), gg = std::pow(ldr.g, kDisplayGammaExponent),
                     gb = std::pow(ldr.b, kDisplayGammaExponent);
        const double fromFloat = (0.299 * gr + 0.587 * gg + 0.114 * gb) * 255.0;
        const double fromBytes = 0.299 * px.r + 0.587 * px.g + 0.114 * px.b;
        if (std::fabs(fromFloat - std::floor(fromFloat) - 0.5) < 0.01) continue;  // too near a tie
        EXPECT_EQ(px.a, std::lround(fromFloat)) << "i = " << i;
        if (std::lround(fromFloat) != std::lround(fromBytes)) ++disagreements;
    }
    EXPECT_GT(disagreements, 0) << "no colour tells the float luma from the byte luma apart";
}

// Black stays black, alpha 0 (ACES(0) = 0/0.14 = 0, pow(0, ·) = 0): the clear colour survives.
TEST(Tonemap, BlackStaysBlack) {
    const Rgba8 px = tonemapPixel(glm::vec3(0.0f));
    EXPECT_EQ(px, (Rgba8{0, 0, 0, 0}));
}

// Very bright saturates: ACES clamps at 1, and the white luma (0.299 + 0.587) + 0.114 is exactly
// 1.0f in float, so alpha is 255 too.
TEST(Tonemap, BrightSaturates) {
    for (float v : {10.0f, 100.0f, 65504.0f}) EXPECT_EQ(tonemapPixel(glm::vec3(v)), (Rgba8{255, 255, 255, 255})) << v;
}

// Non-finite and negative inputs follow the shader on a GPU: ±INF gives INF/INF = NaN, which
// clamp (minNum/maxNum) turns into 0; small negatives give a negative quotient, clamped to 0;
// large negatives give x(2.51x)/x(2.43x) → 2.51/2.43 > 1, clamped to 1. HDR_COLOR holds neither
// in a correct frame; this pins what the pass does if it does.
TEST(Tonemap, NonFiniteAndNegativeAsShader) {
    const float inf = std::numeric_limits<float>::infinity();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(ACESFilm(glm::vec3(inf, -inf, nan)), glm::vec3(0.0f));
    EXPECT_EQ(ACESFilm(glm::vec3(-0.01f)), glm::vec3(0.0f));
    EXPECT_EQ(ACESFilm(glm::vec3(-10.0f)), glm::vec3(1.0f));
    EXPECT_EQ(tonemapPixel(glm::vec3(inf)), (Rgba8{0, 0, 0, 0}));
}

// Over every non-negative finite half (what RGBA16F can hold), ACES is NaN-free, in [0, 1] and
// non-decreasing, and so is the stored code.
TEST(Tonemap, EveryHalfIsFiniteAndMonotone) {
    float previous = 0.0f;
    std::uint8_t previousCode = 0;
    for (std::uint16_t bits = 0; bits <= 0x7BFF; ++bits) {
        const float x = raster::halfBitsToFloat(bits);
        const float y = ACESFilm(glm::vec3(x)).r;
        ASSERT_FALSE(std::isnan(y)) << "half 0x" << std::hex << bits;
        ASSERT_GE(y, 0.0f);
        ASSERT_LE(y, 1.0f);
        ASSERT_GE(y, previous) << "half 0x" << std::hex << bits;
        const std::uint8_t code = tonemapPixel(glm::vec3(x)).r;
        ASSERT_GE(code, previousCode) << "half 0x" << std::hex << bits;
        previous = y;
        previousCode = code;
    }
}

// The pass looks each channel up in a table of all 65536 halves: it must equal tonemapPixel on
// every half in every channel (negative, subnormal, INF and NaN halves included), with the other
// two channels taking other halves, so the luma sums the looked-up floats exactly as tonemapPixel.
TEST(Tonemap, PassEqualsThePixelFunctionForEveryHalf) {
    const int w = 256, h = 256;
    for (int rotation = 0; rotation < 3; ++rotation) {
        Image<Rgba16f> in(w, h);
        for (int i = 0; i < w * h; ++i) {
            const std::uint16_t a = static_cast<std::uint16_t>(i);
            const std::uint16_t b = static_cast<std::uint16_t>((static_cast<std::uint32_t>(i) * 40503u) >> 3);
            const std::uint16_t c = static_cast<std::uint16_t>(~static_cast<std::uint32_t>(i) * 2654435761u >> 16);
            const std::uint16_t ch[3] = {a, b, c};
            in.pixels[static_cast<std::size_t>(i)] = {raster::Half{ch[rotation % 3]}, raster::Half{ch[(rotation + 1) % 3]},
                                                      raster::Half{ch[(rotation + 2) % 3]}, raster::Half{0x3C00}};
        }
        Image<Rgba8> out(w, h);
        tonemap({}, std::as_const(in).view(), out.view());
        for (int i = 0; i < w * h; ++i) {
            const Rgba16f& p = in.pixels[static_cast<std::size_t>(i)];
            ASSERT_EQ(out.pixels[static_cast<std::size_t>(i)], tonemapPixel({p.r.toFloat(), p.g.toFloat(), p.b.toFloat()}))
                << "rotation " << rotation << ", halves 0x" << std::hex << p.r.bits << " 0x" << p.g.bits << " 0x" << p.b.bits;
        }
    }
}

// Per-pixel independence: 1 thread and 8 threads give the same bytes on an image that is not a
// multiple of the row chunk, and a strided view writes only its own pixels.
TEST(Tonemap, ThreadCountAndStrideDoNotChangeBytes) {
    const int w = 37, h = 53;
    Image<Rgba16f> in(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint32_t k = (static_cast<std::uint32_t>(y * w + x) * 2654435761u) >> 8;
            in(x, y) = hdr((k & 0xFF) / 32.0f, ((k >> 8) & 0xFF) / 64.0f, ((k >> 16) & 0xFF) / 128.0f);
        }
    Image<Rgba8> one(w, h), eight(w, h);
    // Allow 8 threads even on a machine with fewer cores, so the chunks really run concurrently.
    const tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
    tbb::task_arena(1).execute([&] { tonemap({}, std::as_const(in).view(), one.view()); });
    tbb::task_arena(8).execute([&] { tonemap({}, std::as_const(in).view(), eight.view()); });
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) ASSERT_EQ(one(x, y), eight(x, y)) << "pixel (" << x << ", " << y << ")";

    // The left 20 columns through a view with the full image's stride.
    const Rgba8 sentinel{9, 9, 9, 9};
    Image<Rgba8> wide(w, h, sentinel);
    const raster::ImageView<const Rgba16f> inLeft{in.pixels.data(), 20, h, w};
    const raster::ImageView<Rgba8> outLeft{wide.pixels.data(), 20, h, w};
    tonemap({}, inLeft, outLeft);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            ASSERT_EQ(wide(x, y), x < 20 ? one(x, y) : sentinel) << "pixel (" << x << ", " << y << ")";
}

}  // namespace
}  // namespace ohref::post
