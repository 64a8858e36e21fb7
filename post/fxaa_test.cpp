#include "post/fxaa.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <functional>
#include <initializer_list>

namespace ohref::post {
namespace {

using raster::Image;
using raster::Rgba32f;
using raster::Rgba8;

struct Rgb {
    float r, g, b;
};

// docs/algorithms.md §1.5 defines its images in GL rows (j = 0 at the bottom). An ohref image keeps
// row 0 at the top, so GL row j is image row H − 1 − j. Alpha holds the §9.1 luma, quantized to
// 8 bits as the tonemap pass stores it.
Image<Rgba8> fromGlRows(int w, int h, const std::function<Rgb(int, int)>& colourAt) {
    Image<Rgba8> img(w, h);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const Rgb c = colourAt(i, j);
            const float luma = ((c.r * 0.299f) + (c.g * 0.587f)) + (c.b * 0.114f);
            img(i, h - 1 - j) = {raster::toUnorm8(c.r), raster::toUnorm8(c.g), raster::toUnorm8(c.b),
                                 raster::toUnorm8(luma)};
        }
    return img;
}

// §1.5 image A (32×16): white where (j + 0.5) < 6 + (i + 0.5)/8, else black.
Image<Rgba8> imageA() {
    return fromGlRows(32, 16, [](int i, int j) {
        const bool white = (j + 0.5) < 6.0 + (i + 0.5) / 8.0;
        return white ? Rgb{1, 1, 1} : Rgb{0, 0, 0};
    });
}

// §1.5 image B (9×9): a 1-pixel white vertical line at i = 4.
Image<Rgba8> imageB() {
    return fromGlRows(9, 9, [](int i, int) { return i == 4 ? Rgb{1, 1, 1} : Rgb{0, 0, 0}; });
}

// §1.5 image C (9×9): red where i + j < 8, else blue.
Image<Rgba8> imageC() {
    return fromGlRows(9, 9, [](int i, int j) { return i + j < 8 ? Rgb{1, 0, 0} : Rgb{0, 0, 1}; });
}

FxaaParams withPreset(FxaaPreset preset) {
    FxaaParams p;
    p.preset = preset;
    return p;
}

// The §1.5 pixel (i, j) in GL rows, through the one-pixel entry point.
Rgba32f pixelGl(const FxaaParams& p, const Image<Rgba8>& img, int i, int j, FxaaTrace* trace = nullptr) {
    return fxaaPixel(p, img.view(), i, img.height - 1 - j, trace);
}

Image<Rgba8> runPass(const FxaaParams& p, const Image<Rgba8>& in) {
    Image<Rgba8> out(in.width, in.height);
    fxaa(p, in.view(), out.view());
    return out;
}

// §1.5 values are float64 ports; float32 agrees to about 1e-6 (§0). Image A's and B's lumas are
// 0 and 1 exactly and their sizes powers of two or 9, so 2e-6 covers the float32 rounding.
constexpr float kTol = 2e-6f;

constexpr FxaaPreset kPresets[] = {FxaaPreset::P15, FxaaPreset::P29};

// §1.5 image A at (4, 6): a horizontal span, the S pair, the N end 1 texel away and the P end 8.5:
// offset 0.5 − 1/9.5 across the edge; the same for both presets.
TEST(Fxaa, ImageAEdgePixelFollowsTheNearerEnd) {
    const Image<Rgba8> img = imageA();
    for (FxaaPreset preset : kPresets) {
        FxaaTrace t;
        const Rgba32f c = pixelGl(withPreset(preset), img, 4, 6, &t);
        EXPECT_FALSE(t.earlyExit);
        EXPECT_TRUE(t.horzSpan);
        EXPECT_FALSE(t.pairN);
        EXPECT_TRUE(t.goodSpan);
        EXPECT_EQ(t.dstNTexels, 1.0f);
        EXPECT_EQ(t.dstPTexels, 8.5f);
        EXPECT_NEAR(t.pixelOffset, 0.394737f, kTol);
        EXPECT_NEAR(c.r, 0.605263f, kTol) << "preset " << static_cast<int>(preset);
        EXPECT_EQ(c.r, c.g);
        EXPECT_EQ(c.r, c.b);
    }
}

// §1.5 image A at (3, 5): subpixel only (subpixC = 1/4, subpixH = 0.018311); the search runs off
// the left border, to ΣP = 26.5 texels for preset 15 and 30.5 for preset 29.
TEST(Fxaa, ImageASearchRunsOffTheBorderToSumOfSteps) {
    const Image<Rgba8> img = imageA();
    for (FxaaPreset preset : kPresets) {
        FxaaTrace t;
        const Rgba32f c = pixelGl(withPreset(preset), img, 3, 5, &t);
        EXPECT_FALSE(t.earlyExit);
        EXPECT_NEAR(t.subpixC, 0.25f, kTol);
        EXPECT_NEAR(t.subpixH, 0.018311f, kTol);
        EXPECT_EQ(t.dstNTexels, preset == FxaaPreset::P15 ? 26.5f : 30.5f);
        EXPECT_EQ(t.pixelOffsetSubpix, t.subpixH);
        EXPECT_NEAR(c.r, 0.981689f, kTol) << "preset " << static_cast<int>(preset);
    }
}

// §1.5 image A at (16, 7): subpixC = 1/3, subpixH = 0.050412, output 0.949588; (12, 6) exits early.
TEST(Fxaa, ImageASubpixAndEarlyExit) {
    const Image<Rgba8> img = imageA();
    for (FxaaPreset preset : kPresets) {
        FxaaTrace t;
        const Rgba32f c = pixelGl(withPreset(preset), img, 16, 7, &t);
        EXPECT_NEAR(t.subpixC, 1.0f / 3.0f, kTol);
        EXPECT_NEAR(t.subpixH, 0.050412f, kTol);
        EXPECT_NEAR(c.r, 0.949588f, kTol) << "preset " << static_cast<int>(preset);

        const Rgba32f e = pixelGl(withPreset(preset), img, 12, 6, &t);
        EXPECT_TRUE(t.earlyExit);
        EXPECT_EQ(e.r, 1.0f);
        EXPECT_EQ(e.a, 1.0f);
    }
}

// §1.5 image B: the line pixel (4, 4) is a vertical span blended 0.411523 towards a neighbour
// (0.588477), its neighbours (3, 4) and (5, 4) get 0.050412 of it.
TEST(Fxaa, ImageBOnePixelLine) {
    const Image<Rgba8> img = imageB();
    for (FxaaPreset preset : kPresets) {
        const FxaaParams p = withPreset(preset);
        FxaaTrace t;
        const Rgba32f c = pixelGl(p, img, 4, 4, &t);
        EXPECT_FALSE(t.horzSpan);
        EXPECT_NEAR(t.subpixC, 2.0f / 3.0f, kTol);
        EXPECT_NEAR(t.subpixH, 0.411523f, kTol);
        EXPECT_NEAR(c.r, 0.588477f, kTol) << "preset " << static_cast<int>(preset);
        EXPECT_NEAR(pixelGl(p, img, 3, 4).r, 0.050412f, kTol);
        EXPECT_NEAR(pixelGl(p, img, 5, 4).r, 0.050412f, kTol);
    }
}

// §1.5 image C with luma in alpha (§9.1): the red/blue diagonal is filtered, subpixH = 0.106121
// (subpixC = 5/12 does not depend on the two lumas, so the 8-bit luma gives the same values up to
// float rounding). Here edgeHorz = edgeVert exactly: horzSpan's ≥ picks the horizontal span.
TEST(Fxaa, ImageCAlphaLumaFiltersTheRedBlueEdge) {
    const Image<Rgba8> img = imageC();
    for (FxaaPreset preset : kPresets) {
        const FxaaParams p = withPreset(preset);
        FxaaTrace t;
        const Rgba32f a = pixelGl(p, img, 3, 4, &t);
        EXPECT_TRUE(t.horzSpan);
        EXPECT_NEAR(t.subpixH, 0.106121f, 1e-5f);
        EXPECT_NEAR(a.r, 0.893879f, 1e-5f);
        EXPECT_EQ(a.g, 0.0f);
        EXPECT_NEAR(a.b, 0.106121f, 1e-5f);
        const Rgba32f b = pixelGl(p, img, 4, 4);
        EXPECT_NEAR(b.r, 0.106121f, 1e-5f);
        EXPECT_EQ(b.g, 0.0f);
        EXPECT_NEAR(b.b, 0.893879f, 1e-5f);

        // The stored pixels: unorm8 of those values; alpha keeps the input luma.
        const Image<Rgba8> out = runPass(p, img);
        EXPECT_EQ(out(3, 8 - 4), (Rgba8{228, 0, 27, img(3, 8 - 4).a}));
        EXPECT_EQ(out(4, 8 - 4), (Rgba8{27, 0, 228, img(4, 8 - 4).a}));
    }
}

// §1.5 image C with green as luma: both colours have green 0, every pixel exits early (range 0),
// and the output is the input, bit for bit.
TEST(Fxaa, ImageCGreenLumaLeavesTheImageUnchanged) {
    const Image<Rgba8> img = imageC();
    for (FxaaPreset preset : kPresets) {
        FxaaParams p = withPreset(preset);
        p.lumaFromGreen = true;
        const Image<Rgba8> out = runPass(p, img);
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x) {
                FxaaTrace t;
                fxaaPixel(p, img.view(), x, y, &t);
                EXPECT_TRUE(t.earlyExit) << "pixel (" << x << ", " << y << ")";
                EXPECT_EQ(out(x, y), img(x, y)) << "pixel (" << x << ", " << y << ")";
            }
    }
}

// §1.5 image A through the pass: the stored codes are unorm8 of the §1.5 values, alpha is the
// input's (lumaM passed through, §1.1).
TEST(Fxaa, ImageAPassStoresUnorm8OfTheShaderValues) {
    const Image<Rgba8> img = imageA();
    for (FxaaPreset preset : kPresets) {
        const Image<Rgba8> out = runPass(withPreset(preset), img);
        auto gl = [&](int i, int j) { return out(i, img.height - 1 - j); };
        EXPECT_EQ(gl(4, 6), (Rgba8{154, 154, 154, 255}));   // 0.605263
        EXPECT_EQ(gl(3, 5), (Rgba8{250, 250, 250, 255}));   // 0.981689
        EXPECT_EQ(gl(16, 7), (Rgba8{242, 242, 242, 255}));  // 0.949588
        EXPECT_EQ(gl(12, 6), (Rgba8{255, 255, 255, 255}));  // early exit
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x)
                EXPECT_EQ(out(x, y).a, img(x, y).a) << "pixel (" << x << ", " << y << ")";
    }
}

// Early exit (§1.3 step 2): a constant image has range 0, so it comes back bit for bit.
TEST(Fxaa, ConstantImageIsUnchanged) {
    for (const Rgba8 colour : {Rgba8{0, 0, 0, 0}, Rgba8{255, 255, 255, 255}, Rgba8{13, 200, 77, 140},
                               Rgba8{255, 0, 128, 1}}) {
        const Image<Rgba8> img(13, 7, colour);
        for (FxaaPreset preset : kPresets)
            for (bool green : {false, true}) {
                FxaaParams p = withPreset(preset);
                p.lumaFromGreen = green;
                const Image<Rgba8> out = runPass(p, img);
                for (int y = 0; y < img.height; ++y)
                    for (int x = 0; x < img.width; ++x)
                        ASSERT_EQ(out(x, y), colour) << "pixel (" << x << ", " << y << ")";
            }
    }
}

// With edgeThresholdMin = 0 (the header's advice for green luma) a black neighbourhood passes the
// early exit with range 0; subpixC = 0·∞ = NaN saturates to 0, and the pixel is unchanged.
TEST(Fxaa, ZeroRangeWithZeroThresholdMinIsUnchanged) {
    const Image<Rgba8> img(8, 8, Rgba8{0, 0, 0, 0});
    for (FxaaPreset preset : kPresets) {
        FxaaParams p = withPreset(preset);
        p.edgeThresholdMin = 0.0f;
        FxaaTrace t;
        const Rgba32f c = fxaaPixel(p, img.view(), 3, 3, &t);
        EXPECT_FALSE(t.earlyExit);
        EXPECT_EQ(t.subpixC, 0.0f);
        EXPECT_EQ(c.r, 0.0f);
        const Image<Rgba8> out = runPass(p, img);
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x)
                ASSERT_EQ(out(x, y), (Rgba8{0, 0, 0, 0})) << "pixel (" << x << ", " << y << ")";
    }
}

// Metamorphic: a near-vertical staircase edge (image A transposed, 16×32) mirrored left-right
// gives the mirrored output. The span is vertical, so mirroring swaps the N/S pair only, and the
// edge has no pixel with |gradientN| = |gradientS| where pairN's ≥ would break the symmetry.
TEST(Fxaa, MirroredVerticalEdgeGivesMirroredOutput) {
    const int w = 16, h = 32;
    auto edge = [](int i, int j) { return (i + 0.5) < 6.0 + (j + 0.5) / 8.0; };
    const Image<Rgba8> left = fromGlRows(w, h, [&](int i, int j) { return edge(i, j) ? Rgb{1, 1, 1} : Rgb{0, 0, 0}; });
    const Image<Rgba8> right =
        fromGlRows(w, h, [&](int i, int j) { return edge(w - 1 - i, j) ? Rgb{1, 1, 1} : Rgb{0, 0, 0}; });
    for (FxaaPreset preset : kPresets) {
        const Image<Rgba8> outL = runPass(withPreset(preset), left);
        const Image<Rgba8> outR = runPass(withPreset(preset), right);
        int changed = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                EXPECT_EQ(outL(x, y), outR(w - 1 - x, y)) << "pixel (" << x << ", " << y << ")";
                changed += outL(x, y) != left(x, y);
            }
        EXPECT_GT(changed, 0);  // the edge was filtered, not left alone
    }
}

// Image B is symmetric about its line, and so is its output (the line pixel's pairN tie picks a
// side, but both sides are black).
TEST(Fxaa, SymmetricLineGivesSymmetricOutput) {
    const Image<Rgba8> img = imageB();
    for (FxaaPreset preset : kPresets) {
        const Image<Rgba8> out = runPass(withPreset(preset), img);
        for (int y = 0; y < 9; ++y)
            for (int x = 0; x < 9; ++x)
                EXPECT_EQ(out(x, y), out(8 - x, y)) << "pixel (" << x << ", " << y << ")";
    }
}

// Deterministic (docs/architecture.md §7): 1 thread and the default arena give the same bytes, and the pass
// agrees with fxaaPixel pixel for pixel, on a busy image.
TEST(Fxaa, OneThreadEqualsManyAndThePassEqualsThePixel) {
    const int w = 37, h = 45;
    const Image<Rgba8> img = fromGlRows(w, h, [](int i, int j) {
        // Unsigned products: the int ones overflowed (UB); these wrap to the bits they had.
        const unsigned k = (static_cast<unsigned>(i) * 73856093u) ^ (static_cast<unsigned>(j) * 19349663u);
        const float v = static_cast<float>((k >> 4) % 256u) / 255.0f;
        return (i / 3 + j / 5) % 2 ? Rgb{v, 0.5f, 1.0f - v} : Rgb{0.2f, v, 0.1f};
    });
    for (FxaaPreset preset : kPresets) {
        const FxaaParams p = withPreset(preset);
        const Image<Rgba8> many = runPass(p, img);
        Image<Rgba8> one;
        tbb::task_arena(1).execute([&] { one = runPass(p, img); });
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                ASSERT_EQ(one(x, y), many(x, y)) << "pixel (" << x << ", " << y << ")";
                const Rgba32f c = fxaaPixel(p, img.view(), x, y);
                const Rgba8 stored{raster::toUnorm8(c.r), raster::toUnorm8(c.g), raster::toUnorm8(c.b),
                                   raster::toUnorm8(c.a)};
                ASSERT_EQ(many(x, y), stored) << "pixel (" << x << ", " << y << ")";
            }
    }
}

// §1.2: the presets differ only in the search's reach. On a shallow staircase (slope 1/64, 128×16)
// the pixel at the start of a step, (32, 6), finds the N end 1 texel away and the P end beyond
// either reach, so dstP = ΣP: 26.5 for preset 15, 30.5 for preset 29, and the offsets
// 0.5 − 1/27.5 and 0.5 − 1/31.5 differ.
TEST(Fxaa, PresetsDifferInTheirReach) {
    const Image<Rgba8> img = fromGlRows(128, 16, [](int i, int j) {
        const bool white = (j + 0.5) < 6.0 + (i + 0.5) / 64.0;
        return white ? Rgb{1, 1, 1} : Rgb{0, 0, 0};
    });
    FxaaTrace t15, t29;
    const Rgba32f c15 = pixelGl(withPreset(FxaaPreset::P15), img, 32, 6, &t15);
    const Rgba32f c29 = pixelGl(withPreset(FxaaPreset::P29), img, 32, 6, &t29);
    EXPECT_TRUE(t15.horzSpan);
    EXPECT_EQ(t15.dstNTexels, 1.0f);
    EXPECT_EQ(t29.dstNTexels, 1.0f);
    EXPECT_EQ(t15.dstPTexels, 26.5f);
    EXPECT_EQ(t29.dstPTexels, 30.5f);
    EXPECT_TRUE(t15.goodSpan);
    EXPECT_NEAR(t15.pixelOffset, 0.5f - 1.0f / 27.5f, kTol);
    EXPECT_NEAR(t29.pixelOffset, 0.5f - 1.0f / 31.5f, kTol);
    // White blended towards the black row below in GL (S): 1 − pixelOffset.
    EXPECT_NEAR(c15.r, 0.5f + 1.0f / 27.5f, kTol);
    EXPECT_NEAR(c29.r, 0.5f + 1.0f / 31.5f, kTol);
}

}  // namespace
}  // namespace ohref::post
