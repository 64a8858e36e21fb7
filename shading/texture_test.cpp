#include "shading/texture.h"

#include "shading/color.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace ohref::shading {
namespace {

using raster::Image;
using raster::Rgba32f;
using raster::Rgba8;

constexpr std::array<WrapMode, 3> kWraps = {WrapMode::Repeat, WrapMode::ClampToEdge, WrapMode::MirroredRepeat};
constexpr std::array<MinFilter, 6> kMinFilters = {MinFilter::Nearest,
                                                  MinFilter::Linear,
                                                  MinFilter::NearestMipmapNearest,
                                                  MinFilter::LinearMipmapNearest,
                                                  MinFilter::NearestMipmapLinear,
                                                  MinFilter::LinearMipmapLinear};

// A W×1 float texture with the given texel values in r (g = b = a = r), full chain.
Texture2D rowTexture(const std::vector<float>& values) {
    Image<Rgba32f> img(static_cast<int>(values.size()), 1, Rgba32f{});
    for (std::size_t i = 0; i < values.size(); ++i)
        img(static_cast<int>(i), 0) = Rgba32f{values[i], values[i], values[i], values[i]};
    return makeTexture(std::move(img));
}

// A hand-made chain of size² down to 1×1 whose level l is the constant l: the sampled value
// says which levels were read and how they were blended.
Texture2D levelIndexTexture(int size) {
    Texture2D tex;
    for (int l = 0, s = size; s >= 1; ++l, s /= 2) {
        const float v = static_cast<float>(l);
        tex.levels.emplace_back(s, s, Rgba32f{v, v, v, v});
        tex.sizes.emplace_back(static_cast<float>(s), static_cast<float>(s));
    }
    return tex;
}

SamplerState sampler(WrapMode wrap, bool magLinear, MinFilter minFilter) {
    return SamplerState{wrap, wrap, magLinear, minFilter};
}

// docs/algorithms.md §7.6 test values, decoded per texel by makeTexture with the exact table; alpha
// and linear textures are byte / 255.
TEST(Texture, SrgbDecodeMatchesAlgorithmsValues) {
    const std::array<std::uint8_t, 5> bytes = {10, 64, 128, 188, 255};
    const std::array<float, 5> expected = {0.0030353f, 0.0512695f, 0.2158605f, 0.5028865f, 1.0f};
    Image<Rgba8> img(5, 1, Rgba8{});
    for (int i = 0; i < 5; ++i) img(i, 0) = Rgba8{bytes[i], bytes[i], bytes[i], bytes[i]};
    const Texture2D srgb = makeTexture(img, true);
    const Texture2D linear = makeTexture(img, false);
    for (int i = 0; i < 5; ++i) {
        const Rgba32f t = srgb.levels[0](i, 0);
        // Tolerance: §7.6 quotes 7 decimals.
        EXPECT_NEAR(t.r, expected[i], 1e-7f) << "byte " << int(bytes[i]);
        EXPECT_EQ(t.r, srgb8ToLinear(bytes[i])) << "byte " << int(bytes[i]);
        EXPECT_EQ(t.g, t.r);
        EXPECT_EQ(t.b, t.r);
        EXPECT_EQ(t.a, bytes[i] / 255.0f) << "alpha is linear";
        EXPECT_EQ(linear.levels[0](i, 0),
                  (Rgba32f{bytes[i] / 255.0f, bytes[i] / 255.0f, bytes[i] / 255.0f, bytes[i] / 255.0f}));
    }
}

// docs/algorithms.md §7.5: W_l = max(1, floor(W / 2^l)), down to 1×1: 5×3, 2×1, 1×1.
TEST(Texture, MipSizesOfFiveByThree) {
    const Texture2D tex = makeTexture(Image<Rgba8>(5, 3, Rgba8{}), false);
    ASSERT_EQ(tex.levels.size(), 3u);
    const std::array<std::array<int, 2>, 3> sizes = {{{5, 3}, {2, 1}, {1, 1}}};
    for (int l = 0; l < 3; ++l) {
        EXPECT_EQ(tex.levels[l].width, sizes[l][0]) << "level " << l;
        EXPECT_EQ(tex.levels[l].height, sizes[l][1]) << "level " << l;
        EXPECT_EQ(tex.sizes[l], glm::vec2(sizes[l][0], sizes[l][1])) << "level " << l;
    }
    EXPECT_EQ(tex.maxLevel(), 2);
}

// docs/pipeline.md §5.4, §5.2×2 box in linear space: a 2×2 checker of 0 and 1 reduces to its mean.
TEST(Texture, BoxFilterOfCheckerIsMean) {
    Image<Rgba8> img(2, 2, Rgba8{});
    img(0, 0) = img(1, 1) = Rgba8{255, 255, 255, 255};
    const Texture2D tex = makeTexture(img, false);
    ASSERT_EQ(tex.levels.size(), 2u);
    EXPECT_EQ(tex.levels[1](0, 0), (Rgba32f{0.5f, 0.5f, 0.5f, 0.5f}));
}

// The box runs in linear space: an sRGB checker of 0 and 188 gives the mean of the decoded
// values, not the decode of the mean byte.
TEST(Texture, BoxFilterAveragesDecodedSrgb) {
    Image<Rgba8> img(2, 2, Rgba8{});
    img(0, 0) = img(1, 1) = Rgba8{188, 188, 188, 255};
    const Texture2D tex = makeTexture(img, true);
    const float d = srgb8ToLinear(188);
    EXPECT_EQ(tex.levels[1](0, 0).r, (((d + 0.0f) + 0.0f) + d) * 0.25f);
}

// texture.h odd-size rule: the block at (2x, 2y), clamped to the source. For 3×1 [0, 1, 1] the
// 1×1 level is (0 + 1 + 0 + 1)/4 = 0.5 (the last column is dropped; a 3-wide mean would be 2/3).
TEST(Texture, OddSizeDropsTrailingColumn) {
    const Texture2D tex = rowTexture({0.0f, 1.0f, 1.0f});
    ASSERT_EQ(tex.levels.size(), 2u);
    EXPECT_EQ(tex.levels[1](0, 0).r, 0.5f);
}

// Property: a constant texture samples to the constant at every LOD, filter, wrap mode and UV
// (in and outside [0, 1]). Tolerance: the bilinear weights and the blend sum to 1 only within
// a few float roundings.
TEST(Texture, ConstantTextureSamplesToConstant) {
    const Texture2D tex = makeTexture(Image<Rgba8>(13, 7, Rgba8{200, 100, 50, 25}), true);
    const glm::vec4 c(srgb8ToLinear(200), srgb8ToLinear(100), srgb8ToLinear(50), 25 / 255.0f);
    for (WrapMode wrap : kWraps)
        for (MinFilter minFilter : kMinFilters)
            for (bool magLinear : {false, true})
                for (float lod : {-3.0f, -0.5f, 0.0f, 0.25f, 0.5f, 0.75f, 1.0f, 1.5f, 2.9f, 3.0f, 100.0f})
                    for (glm::vec2 uv : {glm::vec2(0.5f), glm::vec2(0.0f), glm::vec2(1.0f), glm::vec2(-0.37f, 1.71f),
                                         glm::vec2(0.013f, 0.987f)}) {
                        const glm::vec4 s = sampleLod(tex, sampler(wrap, magLinear, minFilter), uv, lod);
                        for (int k = 0; k < 4; ++k)
                            EXPECT_NEAR(s[k], c[k], 1e-6f)
                                << "wrap " << int(wrap) << " min " << int(minFilter) << " mag " << magLinear << " lod "
                                << lod << " uv (" << uv.x << ", " << uv.y << ") channel " << k;
                    }
}

// docs/algorithms.md §7.5 bilinear at the borders of a 4×1 texture [0, 0.25, 0.5, 1]: x = 4u − 0.5,
// blending texels i0 and i0 + 1 after wrap. All values are exact in binary.
TEST(Texture, BilinearAtBordersPerWrapMode) {
    const Texture2D tex = rowTexture({0.0f, 0.25f, 0.5f, 1.0f});
    struct Case {
        float u;
        float repeat, clamp, mirrored;
    };
    const std::array<Case, 6> cases = {{
        {0.375f, 0.25f, 0.25f, 0.25f},      // x = 1: texel 1 exactly
        {0.0625f, 0.25f, 0.0f, 0.0f},       // x = −0.25: texels −1, 0 with α = 0.75
        {-0.0625f, 0.75f, 0.0f, 0.0f},      // x = −0.75: texels −1, 0 with α = 0.25
        {-0.1875f, 0.875f, 0.0f, 0.0625f},  // x = −1.25: texels −2 (mirror → 1), −1 (→ 0)
        {0.9375f, 0.75f, 1.0f, 1.0f},       // x = 3.25: texels 3, 4 with α = 0.25
        {1.1875f, 0.0625f, 1.0f, 0.875f},   // x = 4.25: texels 4 (mirror → 3), 5 (→ 2)
    }};
    for (const Case& c : cases) {
        const glm::vec2 uv(c.u, 0.5f);
        EXPECT_EQ(sampleBilinear(tex, 0, WrapMode::Repeat, WrapMode::Repeat, uv).r, c.repeat) << "u " << c.u;
        EXPECT_EQ(sampleBilinear(tex, 0, WrapMode::ClampToEdge, WrapMode::ClampToEdge, uv).r, c.clamp) << "u " << c.u;
        EXPECT_EQ(sampleBilinear(tex, 0, WrapMode::MirroredRepeat, WrapMode::MirroredRepeat, uv).r, c.mirrored)
            << "u " << c.u;
        // Magnification with a LINEAR mag filter is the same bilinear lookup at level 0.
        EXPECT_EQ(sampleLod(tex, sampler(WrapMode::Repeat, true, MinFilter::LinearMipmapLinear), uv, -1.0f).r, c.repeat)
            << "u " << c.u;
    }
}

// Bilinear in v reads rows downwards from v = 0 (glTF: row 0 is the top, no flip).
TEST(Texture, RowZeroIsVZero) {
    Image<Rgba32f> img(1, 2, Rgba32f{});
    img(0, 1) = Rgba32f{1.0f, 1.0f, 1.0f, 1.0f};
    const Texture2D tex = makeTexture(std::move(img));
    EXPECT_EQ(sampleNearest(tex, 0, WrapMode::ClampToEdge, WrapMode::ClampToEdge, {0.5f, 0.25f}).r, 0.0f);
    EXPECT_EQ(sampleNearest(tex, 0, WrapMode::ClampToEdge, WrapMode::ClampToEdge, {0.5f, 0.75f}).r, 1.0f);
    // v = 0.5: y = 1 − 0.5 = 0.5 between rows 0 and 1.
    EXPECT_EQ(sampleBilinear(tex, 0, WrapMode::ClampToEdge, WrapMode::ClampToEdge, {0.5f, 0.5f}).r, 0.5f);
}

// docs/algorithms.md §7.5 NEAREST: i = floor(4u), then wrap.
TEST(Texture, NearestPerWrapMode) {
    const Texture2D tex = rowTexture({0.0f, 0.25f, 0.5f, 1.0f});
    struct Case {
        float u;
        float repeat, clamp, mirrored;
    };
    const std::array<Case, 5> cases = {{
        {0.49f, 0.25f, 0.25f, 0.25f},  // floor(1.96) = 1
        {0.5f, 0.5f, 0.5f, 0.5f},      // floor(2) = 2
        {1.0f, 0.0f, 1.0f, 1.0f},      // 4: repeat → 0, clamp → 3, mirror → 3
        {-0.01f, 1.0f, 0.0f, 0.0f},    // −1: repeat → 3, clamp → 0, mirror → 0
        {1.3f, 0.25f, 1.0f, 0.5f},     // 5: repeat → 1, clamp → 3, mirror → 2
    }};
    for (const Case& c : cases) {
        const glm::vec2 uv(c.u, 0.5f);
        for (WrapMode wrap : kWraps) {
            const float want = wrap == WrapMode::Repeat        ? c.repeat
                               : wrap == WrapMode::ClampToEdge ? c.clamp
                                                               : c.mirrored;
            EXPECT_EQ(sampleNearest(tex, 0, wrap, wrap, uv).r, want) << "u " << c.u << " wrap " << int(wrap);
            // NEAREST mag below λ = 0 and NEAREST min above it both read level 0 this way.
            EXPECT_EQ(sampleLod(tex, sampler(wrap, false, MinFilter::LinearMipmapLinear), uv, -2.0f).r, want);
            EXPECT_EQ(sampleLod(tex, sampler(wrap, true, MinFilter::Nearest), uv, 1.0f).r, want);
        }
    }
}

// GL ES 3.0 table 3.20 on integers, including negative and far-away indices.
TEST(Texture, WrapTexelTable) {
    EXPECT_EQ(wrapTexel(-1, 4, WrapMode::Repeat), 3);
    EXPECT_EQ(wrapTexel(-9, 4, WrapMode::Repeat), 3);
    EXPECT_EQ(wrapTexel(9, 4, WrapMode::Repeat), 1);
    EXPECT_EQ(wrapTexel(-5, 4, WrapMode::ClampToEdge), 0);
    EXPECT_EQ(wrapTexel(7, 4, WrapMode::ClampToEdge), 3);
    const std::array<int, 12> mirrored = {0, 1, 2, 3, 3, 2, 1, 0, 0, 1, 2, 3};  // i = 0..11
    for (int i = 0; i < 12; ++i) EXPECT_EQ(wrapTexel(i, 4, WrapMode::MirroredRepeat), mirrored[i]) << "i " << i;
    EXPECT_EQ(wrapTexel(-1, 4, WrapMode::MirroredRepeat), 0);
    EXPECT_EQ(wrapTexel(-4, 4, WrapMode::MirroredRepeat), 3);
    EXPECT_EQ(wrapTexel(-5, 4, WrapMode::MirroredRepeat), 3);
    EXPECT_EQ(wrapTexel(3, 1, WrapMode::MirroredRepeat), 0);
}

// docs/algorithms.md §7.5 trilinear: at λ = 1.5 the result is the mean of the bilinear samples of
// levels 1 and 2 (0.5·a + 0.5·b rounds like (a + b)/2: exact comparison).
TEST(Texture, TrilinearAtOneAndAHalfIsMeanOfLevels) {
    Image<Rgba8> img(8, 8, Rgba8{});
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            img(x, y) = Rgba8{static_cast<std::uint8_t>(x * 30), static_cast<std::uint8_t>(y * 30),
                              static_cast<std::uint8_t>((x * y) % 7 * 35), 255};
    const Texture2D tex = makeTexture(img, true);
    const SamplerState s = sampler(WrapMode::Repeat, true, MinFilter::LinearMipmapLinear);
    for (glm::vec2 uv : {glm::vec2(0.3f, 0.6f), glm::vec2(0.9f, 0.1f), glm::vec2(0.55f, 0.45f)}) {
        const glm::vec4 a = sampleBilinear(tex, 1, WrapMode::Repeat, WrapMode::Repeat, uv);
        const glm::vec4 b = sampleBilinear(tex, 2, WrapMode::Repeat, WrapMode::Repeat, uv);
        ASSERT_NE(a, b) << "the levels must differ for the test to mean something";
        EXPECT_EQ(sampleLod(tex, s, uv, 1.5f), (a + b) * 0.5f) << "uv (" << uv.x << ", " << uv.y << ")";
    }
}

// docs/algorithms.md §7.4: a plane seen at an angle, 4 texels per pixel across and 1 down:
// ρ = max(4, 1) = 4, λ = 2, and trilinear reads level 2 only.
TEST(Texture, LodFromDerivativesOfPlaneAtAnAngle) {
    const Texture2D tex = levelIndexTexture(16);
    const glm::vec2 dx(4.0f / 16.0f, 0.0f), dy(0.0f, 1.0f / 16.0f);
    EXPECT_EQ(textureLod(tex, dx, dy), 2.0f);
    EXPECT_EQ(textureLod(tex, dy, dx), 2.0f) << "ρ is the max over x and y";
    EXPECT_EQ(sampleGrad(tex, sampler(WrapMode::Repeat, true, MinFilter::LinearMipmapLinear), {0.3f, 0.7f}, dx, dy).r,
              2.0f);
    // |(3, 4)| = 5 texels: λ = log2(5) = 2.32, trilinear blends levels 2 and 3 by 0.32.
    const float lambda = textureLod(tex, {3.0f / 16.0f, 4.0f / 16.0f}, dy);
    EXPECT_NEAR(lambda, 2.3219281f, 1e-6f);
    EXPECT_NEAR(sampleGrad(tex, sampler(WrapMode::Repeat, true, MinFilter::LinearMipmapLinear), {0.3f, 0.7f},
                           {3.0f / 16.0f, 4.0f / 16.0f}, dy)
                    .r,
                2.3219281f, 1e-6f);
}

// docs/algorithms.md §7.4: λ ≤ 0 is magnification and reads level 0 only, with the mag filter.
TEST(Texture, MagnificationUsesLevelZero) {
    const Texture2D tex = levelIndexTexture(16);
    for (MinFilter minFilter : kMinFilters)
        for (bool magLinear : {false, true}) {
            const SamplerState s = sampler(WrapMode::Repeat, magLinear, minFilter);
            EXPECT_EQ(sampleLod(tex, s, {0.4f, 0.6f}, -1.5f).r, 0.0f);
            EXPECT_EQ(sampleLod(tex, s, {0.4f, 0.6f}, 0.0f).r, 0.0f);
            // Half a texel per pixel: λ = −1.
            EXPECT_EQ(sampleGrad(tex, s, {0.4f, 0.6f}, {0.5f / 16.0f, 0.0f}, {0.0f, 0.5f / 16.0f}).r, 0.0f);
            // Zero derivatives: λ = −inf, still level 0.
            EXPECT_EQ(sampleGrad(tex, s, {0.4f, 0.6f}, glm::vec2(0.0f), glm::vec2(0.0f)).r, 0.0f);
        }
}

// GL ES 3.0 §3.8.11: with a LINEAR mag filter and a NEAREST_MIPMAP_* min filter, c = 0.5, so
// λ = 0.25 is still magnification (level 0 only); with LINEAR_MIPMAP_LINEAR, c = 0 and λ = 0.25
// blends a quarter of level 1 in.
TEST(Texture, MagnificationSwitchOverPoint) {
    const Texture2D tex = levelIndexTexture(16);
    EXPECT_EQ(sampleLod(tex, sampler(WrapMode::Repeat, true, MinFilter::NearestMipmapLinear), {0.5f, 0.5f}, 0.25f).r,
              0.0f);
    EXPECT_EQ(sampleLod(tex, sampler(WrapMode::Repeat, false, MinFilter::NearestMipmapLinear), {0.5f, 0.5f}, 0.25f).r,
              0.25f);
    EXPECT_EQ(sampleLod(tex, sampler(WrapMode::Repeat, true, MinFilter::LinearMipmapLinear), {0.5f, 0.5f}, 0.25f).r,
              0.25f);
}

// Mipmap-nearest level = ceil(λ + 0.5) − 1 (GL ES 3.0 §3.8.10): nearest, ties to the lower
// level, clamped to the last level (16² has levels 0..4).
TEST(Texture, MipmapNearestRoundsToNearestLevel) {
    const Texture2D tex = levelIndexTexture(16);
    const SamplerState s = sampler(WrapMode::Repeat, false, MinFilter::LinearMipmapNearest);
    const std::array<std::array<float, 2>, 9> cases = {{{0.4f, 0.0f},
                                                        {0.5f, 0.0f},
                                                        {0.6f, 1.0f},
                                                        {1.49f, 1.0f},
                                                        {1.5f, 1.0f},
                                                        {1.51f, 2.0f},
                                                        {3.9f, 4.0f},
                                                        {4.6f, 4.0f},
                                                        {1000.0f, 4.0f}}};
    for (const auto& [lambda, level] : cases)
        EXPECT_EQ(sampleLod(tex, s, {0.5f, 0.5f}, lambda).r, level) << "λ " << lambda;
    // Trilinear clamps λ to the last level.
    EXPECT_EQ(sampleLod(tex, sampler(WrapMode::Repeat, true, MinFilter::LinearMipmapLinear), {0.5f, 0.5f}, 7.3f).r,
              4.0f);
}

// Metamorphic (docs/architecture.md §7): building the chain on 1 thread and on all threads gives the same bits.
TEST(Texture, MipChainIndependentOfThreadCount) {
    Image<Rgba8> img(157, 93, Rgba8{});
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            img(x, y) = Rgba8{static_cast<std::uint8_t>(x * 7 + y), static_cast<std::uint8_t>(x ^ y),
                              static_cast<std::uint8_t>(x * y), static_cast<std::uint8_t>(255 - x)};
    Texture2D one;
    tbb::task_arena(1).execute([&] { one = makeTexture(img, true); });
    const Texture2D many = makeTexture(img, true);
    ASSERT_EQ(one.levels.size(), many.levels.size());
    for (std::size_t l = 0; l < one.levels.size(); ++l)
        EXPECT_TRUE(one.levels[l].pixels == many.levels[l].pixels) << "level " << l;
}

// makeTexture refuses an empty image rather than building a chain with no level.
TEST(Texture, EmptyImageThrows) {
    EXPECT_THROW(makeTexture(Image<Rgba8>(), true), std::invalid_argument);
}

// KHR_texture_transform, TextureTransformTest's offsets: UV (0,0)–(0.5,0.5) moved by (0.5, 0),
// (0, 0.5), (0.5, 0.5). Exact: only additions of exact binary values.
TEST(TextureTransform, OffsetsOfTheSampleModel) {
    EXPECT_EQ(applyTextureTransform({0.0f, 0.0f}, {0.5f, 0.5f}, 0.0f, glm::vec2(1.0f)), glm::vec2(0.5f, 0.5f));
    EXPECT_EQ(applyTextureTransform({0.5f, 0.5f}, {0.5f, 0.5f}, 0.0f, glm::vec2(1.0f)), glm::vec2(1.0f, 1.0f));
    EXPECT_EQ(applyTextureTransform({0.25f, 0.5f}, {0.5f, 0.0f}, 0.0f, glm::vec2(1.0f)), glm::vec2(0.75f, 0.5f));
    EXPECT_EQ(applyTextureTransform({0.25f, 0.5f}, {0.0f, 0.5f}, 0.0f, glm::vec2(1.0f)), glm::vec2(0.25f, 1.0f));
    EXPECT_EQ(applyTextureTransform({1.0f, 1.0f}, glm::vec2(0.0f), 0.0f, glm::vec2(1.5f)), glm::vec2(1.5f, 1.5f));
}

// The rotation convention: UVs turn counter-clockwise in the v-down UV space, u' = cos·u + sin·v,
// v' = −sin·u + cos·v. The extension's own example (offset (0, 1), rotation π/2, scale 0.5)
// "utilizes only the lower left quadrant": the unit square maps onto [0, 0.5] × [0.5, 1].
// Tolerance: cos(float(π/2)) = −4.4e−8.
TEST(TextureTransform, RotationConventionOfTheExtensionExample) {
    const float halfPi = 1.57079632679f;
    const std::array<std::array<glm::vec2, 2>, 4> corners = {{{glm::vec2(0.0f, 0.0f), glm::vec2(0.0f, 1.0f)},
                                                              {glm::vec2(1.0f, 0.0f), glm::vec2(0.0f, 0.5f)},
                                                              {glm::vec2(0.0f, 1.0f), glm::vec2(0.5f, 1.0f)},
                                                              {glm::vec2(1.0f, 1.0f), glm::vec2(0.5f, 0.5f)}}};
    for (const auto& [uv, want] : corners) {
        const glm::vec2 got = applyTextureTransform(uv, {0.0f, 1.0f}, halfPi, glm::vec2(0.5f));
        EXPECT_NEAR(got.x, want.x, 1e-7f) << "uv (" << uv.x << ", " << uv.y << ")";
        EXPECT_NEAR(got.y, want.y, 1e-7f) << "uv (" << uv.x << ", " << uv.y << ")";
    }
    // TextureTransformTest "Rotation": 22.5°, (1, 0) → (cos, −sin) = (0.9238795, −0.3826834).
    const glm::vec2 r = applyTextureTransform({1.0f, 0.0f}, glm::vec2(0.0f), 0.39269908169872414f, glm::vec2(1.0f));
    EXPECT_NEAR(r.x, 0.9238795f, 1e-7f);
    EXPECT_NEAR(r.y, -0.3826834f, 1e-7f);
}

// TextureTransformTest "All": offset (−0.2, −0.1), rotation 0.3, scale 1.5 at UV (0.5, 0.5):
// S → (0.75, 0.75), R → (0.9382142, 0.4948622), T → (0.7381425, 0.3948622) (double reference).
// Tolerance: a few float ulps of the products.
TEST(TextureTransform, AllOfTheSampleModel) {
    const glm::vec2 got = applyTextureTransform({0.5f, 0.5f}, {-0.2f, -0.1f}, 0.3f, glm::vec2(1.5f));
    EXPECT_NEAR(got.x, 0.7381425f, 3e-7f);
    EXPECT_NEAR(got.y, 0.3948622f, 3e-7f);
    // The precomputed form gives the same bits.
    EXPECT_EQ(applyTextureTransform(makeTextureTransform({-0.2f, -0.1f}, 0.3f, glm::vec2(1.5f)), {0.5f, 0.5f}), got);
}

// The bottom-left-origin example (offset (0, 1), scale (1, −1)) flips v: (u, v) → (u, 1 − v).
TEST(TextureTransform, FlipExample) {
    EXPECT_EQ(applyTextureTransform({0.25f, 0.25f}, {0.0f, 1.0f}, 0.0f, {1.0f, -1.0f}), glm::vec2(0.25f, 0.75f));
}

// Derivatives take the linear part only: the offset drops out, scale and rotation stay.
TEST(TextureTransform, DerivativesIgnoreOffset) {
    EXPECT_EQ(applyTextureTransformToDerivative({1.0f, 0.5f}, 0.0f, {2.0f, 3.0f}), glm::vec2(2.0f, 1.5f));
    const TextureTransform t = makeTextureTransform({0.7f, -3.0f}, 0.3f, {1.5f, 0.5f});
    const glm::vec2 a(0.1f, 0.2f), d(0.01f, -0.03f);
    EXPECT_EQ(applyTextureTransformToDerivative(t, d),
              applyTextureTransformToDerivative(makeTextureTransform(glm::vec2(0.0f), 0.3f, {1.5f, 0.5f}), d));
    // Consistency with the affine map: T(a + d) − T(a) ≈ linear(d). Tolerance: cancellation in
    // the difference of values near 1.
    const glm::vec2 diff = applyTextureTransform(t, a + d) - applyTextureTransform(t, a);
    const glm::vec2 lin = applyTextureTransformToDerivative(t, d);
    EXPECT_NEAR(diff.x, lin.x, 1e-6f);
    EXPECT_NEAR(diff.y, lin.y, 1e-6f);
}

}  // namespace
}  // namespace ohref::shading

namespace ohref::shading {
namespace {

raster::Image<raster::Rgba32f> flatLevel(int w, int h, float v) {
    return raster::Image<raster::Rgba32f>(w, h, raster::Rgba32f{v, v, v, 1.0f});
}

// A file's own levels, fewer than the full chain: GL with TEXTURE_MAX_LEVEL = levels − 1 clamps
// the level of detail to the last level, for every mipmap filter.
TEST(TextureFromLevels, FewerLevelsClampTheLodToTheLastOne) {
    std::vector<raster::Image<raster::Rgba32f>> levels;
    levels.push_back(flatLevel(8, 4, 0.25f));
    levels.push_back(flatLevel(4, 2, 0.5f));  // 2 of the 4 levels of 8×4
    const Texture2D tex = makeTextureFromLevels(std::move(levels));
    ASSERT_EQ(tex.maxLevel(), 1);
    EXPECT_EQ(tex.sizes[1], glm::vec2(4.0f, 2.0f));
    for (MinFilter f : {MinFilter::LinearMipmapLinear, MinFilter::NearestMipmapNearest, MinFilter::LinearMipmapNearest,
                        MinFilter::NearestMipmapLinear}) {
        SamplerState s;
        s.minFilter = f;
        EXPECT_EQ(sampleLod(tex, s, {0.3f, 0.6f}, 6.0f).r, 0.5f) << static_cast<int>(f);
        // Derivatives of 64 texels of level 0 (λ = 6) through sampleGrad too.
        EXPECT_EQ(sampleGrad(tex, s, {0.3f, 0.6f}, {8.0f, 0.0f}, {0.0f, 0.0f}).r, 0.5f) << static_cast<int>(f);
    }
    SamplerState s;
    // λ = 0.5 between the two levels: mix(0.25, 0.5, 0.5).
    EXPECT_EQ(sampleLod(tex, s, {0.3f, 0.6f}, 0.5f).r, 0.375f);
}

TEST(TextureFromLevels, LevelSizesMustFollowTheChain) {
    std::vector<raster::Image<raster::Rgba32f>> levels;
    levels.push_back(flatLevel(8, 4, 0.0f));
    levels.push_back(flatLevel(4, 4, 0.0f));
    EXPECT_THROW((void)makeTextureFromLevels(levels), std::invalid_argument);
    levels[1] = flatLevel(4, 2, 0.0f);
    for (int i = 0; i < 3; ++i) levels.push_back(flatLevel(1, 1, 0.0f));  // 5 levels, the chain has 4
    EXPECT_THROW((void)makeTextureFromLevels(levels), std::invalid_argument);
    EXPECT_THROW((void)makeTextureFromLevels({}), std::invalid_argument);
}

// makeTexture is decodeTexels then the box chain: the same level 0 bits.
TEST(TextureFromLevels, DecodeTexelsIsMakeTexturesLevel0) {
    raster::Image<raster::Rgba8> img(3, 2);
    for (std::size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = {static_cast<std::uint8_t>(40 * i), static_cast<std::uint8_t>(255 - 30 * i), 7, 128};
    for (bool srgb : {false, true}) {
        const raster::Image<raster::Rgba32f> d = decodeTexels(img, srgb);
        const Texture2D t = makeTexture(img, srgb);
        for (std::size_t i = 0; i < img.pixels.size(); ++i) {
            EXPECT_EQ(d.pixels[i].r, t.levels[0].pixels[i].r);
            EXPECT_EQ(d.pixels[i].g, t.levels[0].pixels[i].g);
            EXPECT_EQ(d.pixels[i].a, 128.0f / 255.0f);
        }
    }
}

}  // namespace
}  // namespace ohref::shading
