#include "post/sss.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace ohref::post {
namespace {

using raster::Half;
using raster::Image;
using raster::Rgb16f;
using raster::Rgba16f;

// A value printed with 6 significant digits: half a unit of its last place, plus float32
// round-off of the kernel (docs/algorithms.md: float32 agrees to about 1e-6).
float printed6(float value) {
    const float magnitude = std::fabs(value);
    if (magnitude == 0.0f) return 5e-6f;
    const float lastPlace = std::pow(10.0f, std::floor(std::log10(magnitude)) - 5.0f);
    return 0.5f * lastPlace + 2e-6f * magnitude;
}

void expectKernel(const std::vector<glm::vec4>& kernel, const std::vector<glm::vec4>& expected) {
    ASSERT_EQ(kernel.size(), expected.size());
    for (std::size_t i = 0; i < kernel.size(); ++i)
        for (int c = 0; c < 4; ++c)
            EXPECT_NEAR(kernel[i][c], expected[i][c], printed6(expected[i][c])) << "tap " << i << ", channel " << c;
}

// docs/algorithms.md §2.2 table: the 17-tap kernel for the defaults, every printed digit.
TEST(SssKernel, SeventeenTapsMatchAlgorithms22Table) {
    const std::vector<glm::vec4> expected = {
        {0.536343f, 0.624624f, 0.748867f, 0.0f},         {0.00317394f, 0.000134823f, 3.77269e-05f, -2.0f},
        {0.0100386f, 0.000914679f, 0.000275702f, -1.53125f}, {0.0144609f, 0.00317269f, 0.00106399f, -1.125f},
        {0.0216301f, 0.00794618f, 0.00376991f, -0.78125f},   {0.0347317f, 0.0151085f, 0.00871983f, -0.5f},
        {0.0571056f, 0.0287432f, 0.0172844f, -0.28125f},     {0.0582416f, 0.0659959f, 0.0411329f, -0.125f},
        {0.0324462f, 0.0656718f, 0.0532821f, -0.03125f},     {0.0324462f, 0.0656718f, 0.0532821f, 0.03125f},
        {0.0582416f, 0.0659959f, 0.0411329f, 0.125f},        {0.0571056f, 0.0287432f, 0.0172844f, 0.28125f},
        {0.0347317f, 0.0151085f, 0.00871983f, 0.5f},         {0.0216301f, 0.00794618f, 0.00376991f, 0.78125f},
        {0.0144609f, 0.00317269f, 0.00106399f, 1.125f},      {0.0100386f, 0.000914679f, 0.000275702f, 1.53125f},
        {0.00317394f, 0.000134823f, 3.77269e-05f, 2.0f}};
    expectKernel(sssKernel(17), expected);
}

// docs/algorithms.md §2.2 quotes the 25- and 11-tap centres; the full tables are the shipped presets
// SSSS_QUALITY 2 and 0 of SeparableSSS.h, which §2.2 says the port reproduces.
TEST(SssKernel, TwentyFiveTapsMatchShippedPreset) {
    const std::vector<glm::vec4> half = {
        {0.530605f, 0.613514f, 0.739601f, 0.0f},
        {0.000973794f, 1.11862e-005f, 9.43437e-007f, -3.0f},
        {0.00333804f, 7.85443e-005f, 1.2945e-005f, -2.52083f},
        {0.00500364f, 0.00020094f, 5.28848e-005f, -2.08333f},
        {0.00700976f, 0.00049366f, 0.000151938f, -1.6875f},
        {0.0094389f, 0.00139119f, 0.000416598f, -1.33333f},
        {0.0128496f, 0.00356329f, 0.00132016f, -1.02083f},
        {0.017924f, 0.00711691f, 0.00347194f, -0.75f},
        {0.0263642f, 0.0119715f, 0.00684598f, -0.520833f},
        {0.0410172f, 0.0199899f, 0.0118481f, -0.333333f},
        {0.0493588f, 0.0367726f, 0.0219485f, -0.1875f},
        {0.0402784f, 0.0657244f, 0.04631f, -0.0833333f},
        {0.0211412f, 0.0459286f, 0.0378196f, -0.0208333f}};
    // The preset is symmetric: taps 13…24 mirror taps 12…1.
    std::vector<glm::vec4> expected = half;
    for (int i = 12; i >= 1; --i) expected.push_back({glm::vec3(half[i]), -half[i].a});
    expectKernel(sssKernel(25), expected);
}

TEST(SssKernel, ElevenTapsMatchShippedPreset) {
    const std::vector<glm::vec4> expected = {
        {0.560479f, 0.669086f, 0.784728f, 0.0f},       {0.00471691f, 0.000184771f, 5.07566e-005f, -2.0f},
        {0.0192831f, 0.00282018f, 0.00084214f, -1.28f}, {0.03639f, 0.0130999f, 0.00643685f, -0.72f},
        {0.0821904f, 0.0358608f, 0.0209261f, -0.32f},   {0.0771802f, 0.113491f, 0.0793803f, -0.08f},
        {0.0771802f, 0.113491f, 0.0793803f, 0.08f},     {0.0821904f, 0.0358608f, 0.0209261f, 0.32f},
        {0.03639f, 0.0130999f, 0.00643685f, 0.72f},     {0.0192831f, 0.00282018f, 0.00084214f, 1.28f},
        {0.00471691f, 0.000184771f, 5.07565e-005f, 2.0f}};
    expectKernel(sssKernel(11), expected);
}

// docs/algorithms.md §2.2 step 8: "each column sums to 1.000000" for any tap count and strength.
TEST(SssKernel, EachChannelSumsToOne) {
    for (int taps : {11, 17, 25}) {
        for (glm::vec3 strength : {kSssDefaultKernelStrength, glm::vec3(1.0f), glm::vec3(0.0f, 0.5f, 0.9f)}) {
            glm::dvec3 sum(0.0);
            for (const glm::vec4& k : sssKernel(taps, kSssDefaultFalloff, strength)) sum += glm::dvec3(glm::vec3(k));
            // float32 weights, ~25 roundings of values ≤ 1.
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], 1.0, 1e-6) << taps << " taps, channel " << c;
        }
    }
}

// docs/algorithms.md §2.2: red gets the widest blur, blue the narrowest (smallest centre weight in red).
TEST(SssKernel, RedIsWidestBlueNarrowest) {
    const std::vector<glm::vec4> k = sssKernel(25);
    EXPECT_LT(k[0].r, k[0].g);
    EXPECT_LT(k[0].g, k[0].b);
    EXPECT_GT(k[1].r, k[1].g);
    EXPECT_GT(k[1].g, k[1].b);
}

// docs/algorithms.md §2.3 test values (FOVY 20°, sssWidth 0.012).
TEST(SssStep, MatchesAlgorithms23Values) {
    const float d2pw = sssDistanceToProjectionWindow(20.0f);
    EXPECT_NEAR(d2pw, 5.671282f, 5e-7f + 1e-6f * 5.671282f);
    EXPECT_NEAR(sssFinalStep(0.012f, d2pw, 1.0f), 0.0226851f, 5e-8f + 1e-6f * 0.0226851f);
    EXPECT_NEAR(2.0f * sssFinalStep(0.012f, d2pw, 1.0f), 0.0453703f, 5e-8f + 1e-6f * 0.0453703f);
    EXPECT_NEAR(sssFinalStep(0.012f, d2pw, 2.5f), 0.0090741f, 5e-8f + 1e-6f * 0.0090741f);
    EXPECT_NEAR(sssFinalStep(0.012f, d2pw, 1.0f, 0.5f), 0.0113426f, 5e-8f + 1e-6f * 0.0113426f);
}

// docs/algorithms.md §9.7: step_px = width·(d2pw/depthM)·H/3, the UV step times the height.
TEST(SssStep, PixelStepIsUvStepTimesHeight) {
    const float d2pw = sssDistanceToProjectionWindow(20.0f);
    EXPECT_EQ(sssStepPx(0.012f, d2pw, 1.0f, 1080), sssFinalStep(0.012f, d2pw, 1.0f) * 1080.0f);
    EXPECT_NEAR(sssStepPx(0.012f, d2pw, 1.0f, 1080), 0.0226851 * 1080.0, 1e-3);
    EXPECT_NEAR(sssStepPx(0.012f, d2pw, 2.5f, 1080), 0.0090741 * 1080.0, 1e-3);
    // A 45° camera: d2pw = 1/tan(22.5°) = 2.41421356.
    const float d2pw45 = sssDistanceToProjectionWindow(45.0f);
    EXPECT_NEAR(d2pw45, 2.41421356f, 3e-6f);
    EXPECT_NEAR(sssStepPx(0.012f, d2pw45, 0.5f, 720), 0.012 * (2.41421356 / 0.5) * 720.0 / 3.0, 1e-4);
}

// docs/algorithms.md §2.3 follow-surface test values for |Δdepth| = 0.001 / 0.01 / 0.05.
TEST(SssStep, FollowSurfaceMatchesAlgorithms23Values) {
    const float d2pw = sssDistanceToProjectionWindow(20.0f);
    EXPECT_NEAR(sssFollowSurface(d2pw, 0.012f, 1.0f, 1.001f), 0.020417f, 1e-6f);
    EXPECT_NEAR(sssFollowSurface(d2pw, 0.012f, 1.0f, 1.01f), 0.204166f, 2e-6f);
    EXPECT_EQ(sssFollowSurface(d2pw, 0.012f, 1.0f, 1.05f), 1.0f);
    EXPECT_EQ(sssFollowSurface(d2pw, 0.012f, 1.0f, 1.0f), 0.0f);
}

Rgb16f rgb(float r, float g, float b) {
    return {Half::fromFloat(r), Half::fromFloat(g), Half::fromFloat(b)};
}

// A test scene: colour, skin mask and view depth of one size.
struct Scene {
    Image<Rgb16f> accum;
    Image<std::uint8_t> skin;
    Image<float> depth;
    Scene(int w, int h) : accum(w, h, Rgb16f{}), skin(w, h, 0), depth(w, h, 0.0f) {}
};

Image<Rgb16f> blur(const SssParams& params, const Scene& s) {
    SssScratch scratch;
    Image<Rgb16f> out(s.accum.width, s.accum.height, Rgb16f{});
    sssBlur(params, s.accum.view(), s.skin.view(), s.depth.view(), scratch, out.view());
    return out;
}

// Two fp16 ulps at [0.5, 1): each pass's store rounds toward zero, so a weighted sum one float ulp
// below the constant stores one half below it, once in the temp RT and once in SSS_BLURRED.
constexpr float kTwoHalfUlpsAtHalf = 2.0f / 2048.0f;

// One fp16 ulp of a normal half value v.
float halfUlp(float v) {
    int exponent = 0;
    std::frexp(v, &exponent);
    return std::ldexp(1.0f, exponent - 11);
}

// Property (docs/algorithms.md §2.2 weights sum to 1, §9.7 only skin read): a constant skin disc inside
// a non-skin, black, nearer surround stays constant after both passes, to one fp16 ulp per pass.
TEST(SssBlur, ConstantSkinStaysConstant) {
    constexpr int kSize = 24;
    Scene s(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const bool disc = (x - 12) * (x - 12) + (y - 12) * (y - 12) < 64;
            s.skin(x, y) = disc ? 1 : 0;
            s.accum(x, y) = disc ? rgb(0.75f, 0.5f, 0.625f) : Rgb16f{};
            s.depth(x, y) = disc ? 1.0f : 0.3f;
        }
    for (int taps : {17, 25}) {
        SssParams params;
        params.taps = taps;
        params.widthMetres = 0.025f;  // a wide blur: taps reach past the disc's edge
        const Image<Rgb16f> out = blur(params, s);
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                const Rgb16f in = s.accum(x, y), o = out(x, y);
                if (!s.skin(x, y)) {
                    EXPECT_EQ(o, in) << "non-skin pixel (" << x << ", " << y << ") is a copy";
                    continue;
                }
                EXPECT_NEAR(o.r.toFloat(), 0.75f, kTwoHalfUlpsAtHalf) << "pixel (" << x << ", " << y << ")";
                EXPECT_NEAR(o.g.toFloat(), 0.5f, kTwoHalfUlpsAtHalf) << "pixel (" << x << ", " << y << ")";
                EXPECT_NEAR(o.b.toFloat(), 0.625f, kTwoHalfUlpsAtHalf) << "pixel (" << x << ", " << y << ")";
            }
    }
}

// Skin profile (docs/algorithms.md §2.2: red widest, blue narrowest): one bright skin pixel on
// black skin keeps less of itself and spreads further in red than in blue.
TEST(SssBlur, BrightPixelSpreadsMoreInRedThanBlue) {
    constexpr int kSize = 33;
    Scene s(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            s.skin(x, y) = 1;
            s.depth(x, y) = 1.0f;
        }
    s.accum(16, 16) = rgb(1.0f, 1.0f, 1.0f);
    SssParams params;
    params.taps = 25;
    const Image<Rgb16f> out = blur(params, s);  // step 0.0226851·33 ≈ 0.75 px, reach ≈ 2.2 px
    EXPECT_LT(out(16, 16).r.toFloat(), out(16, 16).b.toFloat());
    double spreadR = 0.0, spreadB = 0.0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const double r2 = (x - 16) * (x - 16) + (y - 16) * (y - 16);
            spreadR += r2 * out(x, y).r.toFloat();
            spreadB += r2 * out(x, y).b.toFloat();
        }
    EXPECT_GT(spreadR, 2.0 * spreadB);
    EXPECT_GT(out(18, 16).r.toFloat(), out(18, 16).b.toFloat());
    EXPECT_GT(out(16, 18).r.toFloat(), out(16, 18).b.toFloat());
}

// Isotropy (docs/algorithms.md §9.7: one pixel step for both directions): on a square all-skin image
// the blur of a bright pixel is symmetric under transposition, to one fp16 ulp (the temp RT's
// store rounds the horizontal sums, which the transposed pixel takes in the other order).
TEST(SssBlur, IsotropicStepGivesTransposeSymmetry) {
    constexpr int kSize = 21;
    Scene s(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            s.skin(x, y) = 1;
            s.depth(x, y) = 0.8f;
        }
    s.accum(10, 10) = rgb(4.0f, 2.0f, 1.0f);
    const Image<Rgb16f> out = blur(SssParams{}, s);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x)
            for (float (*channel)(const Rgb16f&) : {+[](const Rgb16f& p) { return p.r.toFloat(); },
                                                    +[](const Rgb16f& p) { return p.g.toFloat(); },
                                                    +[](const Rgb16f& p) { return p.b.toFloat(); }}) {
                const float a = channel(out(x, y)), b = channel(out(y, x));
                EXPECT_NEAR(a, b, halfUlp(std::fmax(a, b)) + 1e-7f) << "pixel (" << x << ", " << y << ")";
            }
}

// Follow surface (docs/algorithms.md §2.3): across a depth step of 1 m, skin far behind barely bleeds
// into the near skin, far less than with follow-surface off.
TEST(SssBlur, FollowSurfaceStopsBleedAcrossDepthStep) {
    constexpr int kSize = 32;
    Scene s(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            s.skin(x, y) = 1;
            s.depth(x, y) = x < 16 ? 1.0f : 2.0f;
            s.accum(x, y) = x < 16 ? rgb(0.25f, 0.25f, 0.25f) : rgb(1.0f, 1.0f, 1.0f);
        }
    SssParams on;
    on.widthMetres = 0.025f;
    SssParams off = on;
    off.followSurface = false;
    const Image<Rgb16f> withFollow = blur(on, s), without = blur(off, s);
    const float bleedOn = withFollow(15, 16).r.toFloat() - 0.25f;
    const float bleedOff = without(15, 16).r.toFloat() - 0.25f;
    EXPECT_GT(bleedOff, 0.05f);
    EXPECT_LT(bleedOn, 0.1f * bleedOff);
}

// docs/algorithms.md §9.7 "only skin pixels are read" (post/sss.h: per texel of the bilinear
// footprint): changing the colour and depth of non-skin pixels changes no skin pixel's result.
TEST(SssBlur, NonSkinPixelsAreNeverRead) {
    constexpr int kSize = 20;
    Scene a(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            a.skin(x, y) = (x / 3 + y / 2) % 3 != 0;
            a.depth(x, y) = 1.0f + 0.003f * static_cast<float>(x);
            a.accum(x, y) = rgb(0.1f * static_cast<float>(x % 5), 0.2f, 0.05f * static_cast<float>(y % 7));
        }
    Scene b(kSize, kSize);
    b.skin = a.skin;
    b.depth = a.depth;
    b.accum = a.accum;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x)
            if (!b.skin(x, y)) {
                b.accum(x, y) = rgb(100.0f, 50.0f, 25.0f);
                b.depth(x, y) = 0.0f;
            }
    SssParams params;
    params.widthMetres = 0.025f;
    const Image<Rgb16f> outA = blur(params, a), outB = blur(params, b);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x)
            if (a.skin(x, y)) {
                EXPECT_EQ(outA(x, y), outB(x, y)) << "skin pixel (" << x << ", " << y << ")";
            }
}

// post/sss.h: sssBlurred may be SSS_ACCUM's own buffer (the vertical pass reads only the scratch).
TEST(SssBlur, InPlaceEqualsSeparateOutput) {
    constexpr int kSize = 16;
    Scene s(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            s.skin(x, y) = (x + 2 * y) % 5 != 0;
            s.depth(x, y) = 0.6f;
            s.accum(x, y) = rgb(0.03f * static_cast<float>(x), 0.04f * static_cast<float>(y), 0.5f);
        }
    const Image<Rgb16f> separate = blur(SssParams{}, s);
    Image<Rgb16f> inPlace = s.accum;
    SssScratch scratch;
    const Image<Rgb16f>& input = inPlace;
    const Scene& cs = s;
    sssBlur(SssParams{}, input.view(), cs.skin.view(), cs.depth.view(), scratch, inPlace.view());
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) EXPECT_EQ(inPlace(x, y), separate(x, y)) << "pixel (" << x << ", " << y << ")";
}

// Determinism (docs/architecture.md §7): one thread and many give the same bits.
TEST(SssBlur, ThreadCountDoesNotChangeBits) {
    constexpr int kW = 40, kH = 37;
    Scene s(kW, kH);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            s.skin(x, y) = (x * 7 + y * 3) % 11 != 0;
            s.depth(x, y) = 0.5f + 0.01f * static_cast<float>(x + y);
            s.accum(x, y) = rgb(0.01f * static_cast<float>(x), 0.02f * static_cast<float>(y), 0.3f);
        }
    const Image<Rgb16f> many = blur(SssParams{}, s);
    Image<Rgb16f> one;
    {
        tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
        one = blur(SssParams{}, s);
    }
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) EXPECT_EQ(one(x, y), many(x, y)) << "pixel (" << x << ", " << y << ")";
}

struct CompositeScene {
    Image<Rgba16f> hdr;
    Image<Rgb16f> accum, blurred;
    Image<std::uint8_t> skin;
    CompositeScene() : hdr(8, 8), accum(8, 8), blurred(8, 8), skin(8, 8, 0) {
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                const float fx = static_cast<float>(x), fy = static_cast<float>(y);
                hdr(x, y) = {Half::fromFloat(0.1f * fx + 0.3f), Half::fromFloat(0.2f * fy + 0.1f),
                             Half::fromFloat(0.7f), Half::fromFloat(0.25f * fx)};
                accum(x, y) = rgb(0.05f * fx, 0.03f * fy, 0.2f);
                blurred(x, y) = rgb(0.04f * fx + 0.01f, 0.035f * fy, 0.15f);
                skin(x, y) = (x + y) % 3 != 0;
            }
    }
    Image<Rgba16f> run(float strength) const {
        SssParams params;
        params.strength = strength;
        Image<Rgba16f> out(8, 8);
        sssComposite(params, hdr.view(), accum.view(), blurred.view(), skin.view(), out.view());
        return out;
    }
};

// docs/pipeline.md §5.5: non-skin pixels leave the composite bit for bit; skin alpha is kept.
TEST(SssComposite, NonSkinPixelsUntouched) {
    const CompositeScene s;
    const Image<Rgba16f> out = s.run(0.6f);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            if (!s.skin(x, y)) {
                EXPECT_EQ(out(x, y), s.hdr(x, y)) << "pixel (" << x << ", " << y << ")";
            } else {
                EXPECT_EQ(out(x, y).a, s.hdr(x, y).a) << "pixel (" << x << ", " << y << ")";
            }
        }
}

// docs/pipeline.md §5.5: strength 0 gives HDR_COLOR back bit for bit.
TEST(SssComposite, StrengthZeroIsIdentity) {
    const CompositeScene s;
    const Image<Rgba16f> out = s.run(0.0f);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) EXPECT_EQ(out(x, y), s.hdr(x, y)) << "pixel (" << x << ", " << y << ")";
}

// docs/pipeline.md §5.5: on skin, rgb = hdr + strength·(blurred − accum), one RGBA16F store.
TEST(SssComposite, SkinPixelsMixTowardsBlurred) {
    const CompositeScene s;
    const float strength = 0.6f;
    const Image<Rgba16f> out = s.run(strength);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            if (!s.skin(x, y)) continue;
            const float want =
                s.hdr(x, y).r.toFloat() + strength * (s.blurred(x, y).r.toFloat() - s.accum(x, y).r.toFloat());
            EXPECT_EQ(out(x, y).r, Half::fromFloat(want)) << "pixel (" << x << ", " << y << ")";
        }
}

}  // namespace
}  // namespace ohref::post
