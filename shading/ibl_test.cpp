#include "shading/ibl.h"

#include "raster/formats.h"
#include "shading/brdf.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>

namespace ohref::shading {
namespace {

// Small maps for the property tests (the sample counts stay the spec's 1024).
IblSizes smallSizes() {
    IblSizes s;
    s.environment = 32;
    s.irradiance = 4;
    s.prefiltered = 16;
    s.prefilteredLevels = 5;
    s.brdfLut = 8;
    return s;
}

// One fp16 ulp at |v| (normal range): 2^(floor(log2|v|) − 10).
float halfUlp(float v) { return std::ldexp(1.0f, static_cast<int>(std::floor(std::log2(std::fabs(v)))) - 10); }

// docs/algorithms.md §4.1: Hammersley, N = 1024, i = 0…4.
TEST(Ibl, HammersleyTestValues) {
    const glm::vec2 expected[5] = {{0.0f, 0.0f}, {1.0f / 1024, 0.5f}, {2.0f / 1024, 0.25f}, {3.0f / 1024, 0.75f},
                                   {4.0f / 1024, 0.125f}};
    for (std::uint32_t i = 0; i < 5; ++i) EXPECT_EQ(hammersley(i, 1024), expected[i]) << "i = " << i;
    // VdC is the exact bit reversal: i = 1023 → 1023/1024 · ½ + … = 0.9990234375.
    EXPECT_EQ(hammersley(1023, 1024).y, 0.9990234375f);
}

// docs/algorithms.md §4.2 IntegrateBRDF test values (float32 vs float64 ≤ 3e-7; allow 1e-6).
TEST(Ibl, IntegrateBrdfTestValues) {
    struct Case {
        float NdotV, roughness, A, B;
    };
    for (const Case& c : {Case{0.5f, 0.5f, 0.7269474f, 0.0185315f}, Case{1.0f, 0.0f, 1.0f, 0.0f},
                          Case{0.1f, 0.9f, 0.5953906f, 0.0197083f}, Case{0.5f, 0.0f, 0.96875f, 0.03125f}}) {
        const glm::vec2 ab = integrateBrdf(c.NdotV, c.roughness);
        EXPECT_NEAR(ab.x, c.A, 1e-6f) << "(" << c.NdotV << ", " << c.roughness << ")";
        EXPECT_NEAR(ab.y, c.B, 1e-6f) << "(" << c.NdotV << ", " << c.roughness << ")";
    }
}

// The stored LUT: texel (x, y) is IntegrateBRDF((x + 0.5)/W, (y + 0.5)/W) rounded to fp16, row 0 =
// roughness 0 (GL v = 0); a bilinear lookup at (0.5, 0.5) is within 1 fp16 ulp of the test value
// (spec: 0.7269467 / 0.0185316 before the fp16 store).
TEST(Ibl, BrdfLutOrientationAndLookup) {
    const raster::Image<Rg32f> lut = buildBrdfLut(512, 1024);
    for (int y : {0, 200, 511})
        for (int x : {0, 255, 511}) {
            const glm::vec2 ab = integrateBrdf((x + 0.5f) / 512.0f, (y + 0.5f) / 512.0f);
            EXPECT_EQ(lut(x, y).r, raster::Half::fromFloat(ab.x).toFloat()) << x << ", " << y;
            EXPECT_EQ(lut(x, y).g, raster::Half::fromFloat(ab.y).toFloat()) << x << ", " << y;
        }
    const glm::vec2 ab = sampleBrdfLut(lut, 0.5f, 0.5f);
    EXPECT_NEAR(ab.x, 0.7269474f, halfUlp(0.7269474f));
    EXPECT_NEAR(ab.y, 0.0185315f, halfUlp(0.0185315f));
    // CLAMP_TO_EDGE: outside [0, 1] reads the edge texels.
    EXPECT_EQ(sampleBrdfLut(lut, 1.5f, -0.5f), glm::vec2(lut(511, 0).r, lut(511, 0).g));
}

// docs/algorithms.md §4.3 sample-set test values: valid counts and Σ N·L; first mips for r = 0.25.
TEST(Ibl, PrefilterSampleSetTestValues) {
    struct Case {
        float roughness;
        std::size_t valid;
        double sumNdotL;
    };
    // r = 1: the spec counts 513, but sample i = 1 (ξ₂ = 0.5 exactly) has N·L = 2cos²θ − 1 = 0 in
    // exact arithmetic; the spec's float64 port rounds it to +2e-16 (valid), float32 in the
    // shader's order to −6e-8 (dropped). Its weight is zero either way, so Σ N·L is the same 256.5.
    EXPECT_EQ(hammersley(1, 1024).y, 0.5f);
    for (const Case& c : {Case{0.25f, 1021, 989.353494}, Case{0.5f, 964, 781.097010}, Case{1.0f, 512, 256.5}}) {
        const std::vector<PrefilterSample> set = prefilterSampleSet(c.roughness, 1024, 512);
        EXPECT_EQ(set.size(), c.valid) << "r = " << c.roughness;
        double sum = 0.0;
        for (const PrefilterSample& s : set) sum += s.NdotL;
        // float32 N·L per sample (~6e-8 each) over ~1000 samples.
        EXPECT_NEAR(sum, c.sumNdotL, 2e-4) << "r = " << c.roughness;
    }
    const std::vector<PrefilterSample> r25 = prefilterSampleSet(0.25f, 1024, 512);
    EXPECT_NEAR(r25[0].mip, 1.2925f, 1e-4f);
    EXPECT_NEAR(r25[1].mip, 2.2868f, 1e-4f);
    EXPECT_NEAR(r25[2].mip, 1.7056f, 1e-4f);
    EXPECT_NEAR(prefilterSampleSet(0.5f, 1024, 512)[0].mip, 3.2924f, 1e-4f);
    for (const PrefilterSample& s : prefilterSampleSet(1.0f, 1024, 512)) ASSERT_NEAR(s.mip, 5.2916f, 1e-4f);
}

// Roughness 0: every sample is L = N with N·L = 1 and mip 0 — why level 0 is one lookup.
TEST(Ibl, PrefilterRoughnessZeroIsTheMirrorDirection) {
    const std::vector<PrefilterSample> set = prefilterSampleSet(0.0f, 1024, 512);
    ASSERT_EQ(set.size(), 1024u);
    for (const PrefilterSample& s : set) {
        ASSERT_EQ(s.L, glm::vec3(0.0f, 0.0f, 1.0f));
        ASSERT_EQ(s.NdotL, 1.0f);
        ASSERT_EQ(s.mip, 0.0f);
    }
}

// docs/algorithms.md §4.4: 252 × 63 samples with float loop variables; π·Σ cosθ·sinθ / count = 0.997211.
TEST(Ibl, IrradianceSampleSetCountAndRiemannBias) {
    const std::vector<IrradianceSample> set = irradianceSampleSet();
    EXPECT_EQ(set.size(), 15876u);
    double sum = 0.0;
    for (const IrradianceSample& s : set) sum += s.weight;
    EXPECT_NEAR(3.14159265359 * sum / set.size(), 0.997211, 1e-6);
}

// docs/algorithms.md §4.3/§4.4: a constant environment c gives exactly c (as fp16) at every prefilter
// level and 0.997211·c in the irradiance (within one fp16 ulp, the store's rounding).
TEST(Ibl, ConstantEnvironmentFurnace) {
    const raster::Rgb32f c{0.75f, 2.5f, 0.125f};
    const raster::Image<raster::Rgb32f> eq(64, 32, c);
    const IblMaps maps = buildIbl(eq, smallSizes());
    ASSERT_EQ(maps.prefiltered.levels, 5);
    for (int f = 0; f < 6; ++f) {
        for (int l = 0; l < maps.prefiltered.levels; ++l)
            for (const raster::Rgb32f& p : maps.prefiltered.faces[f][l].pixels)
                ASSERT_EQ(p, c) << "face " << f << " level " << l;
        for (const raster::Rgb32f& p : maps.irradiance.faces[f][0].pixels) {
            EXPECT_NEAR(p.r, 0.997211f * c.r, halfUlp(c.r)) << "face " << f;
            EXPECT_NEAR(p.g, 0.997211f * c.g, halfUlp(c.g)) << "face " << f;
            EXPECT_NEAR(p.b, 0.997211f * c.b, halfUlp(c.b)) << "face " << f;
        }
    }
}

// Analytic orientation check through the whole chain: for L(d) = 1 + d.y (brighter up; row 0 of the
// equirect is up, §9.8) the cosine-weighted mean is E(N)/π = 1 + (2/3)·N.y, times the Riemann
// factor 0.997211; the mirror level (roughness 0) returns L itself. The tolerances are the blur of
// the levels read at these small sizes: the irradiance reads LOD log2(64/8) = 3, 8² texels whose
// box average of d.y at the poles is ~0.016 below the centre value; the mirror level's bilinear
// fetches of a 64² cube are within 0.005.
TEST(Ibl, LinearEnvironmentGivesAnalyticIrradiance) {
    const int W = 256, H = 128;
    raster::Image<raster::Rgb32f> eq(W, H);
    for (int y = 0; y < H; ++y) {
        const float dy = std::cos(3.14159265f * (static_cast<float>(y) + 0.5f) / static_cast<float>(H));
        for (int x = 0; x < W; ++x) eq(x, y) = {1.0f + dy, 1.0f + dy, 1.0f + dy};
    }
    IblSizes sizes = smallSizes();
    sizes.environment = 64;
    sizes.irradiance = 8;
    const IblMaps maps = buildIbl(eq, sizes);
    for (glm::vec3 N : {glm::vec3(0, 1, 0), glm::vec3(0, -1, 0), glm::vec3(1, 0, 0), glm::vec3(0, 0, -1),
                        glm::normalize(glm::vec3(0.3f, 0.8f, -0.5f))}) {
        const float expected = 0.997211f * (1.0f + (2.0f / 3.0f) * N.y);
        EXPECT_NEAR(sampleCube(maps.irradiance, N, 0.0f).x, expected, 0.025f) << N.x << " " << N.y << " " << N.z;
        EXPECT_NEAR(sampleCube(maps.prefiltered, N, 0.0f).x, 1.0f + N.y, 0.005f) << N.x << " " << N.y << " " << N.z;
    }
}

// docs/architecture.md §7: 1 thread and the default thread count give the same bits.
TEST(Ibl, OneThreadAndManyThreadsGiveTheSameBits) {
    raster::Image<raster::Rgb32f> eq(64, 32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 64; ++x)
            eq(x, y) = {static_cast<float>(x) / 8.0f, static_cast<float>(y) / 4.0f, (x * y) % 7 == 0 ? 20.0f : 0.1f};
    IblMaps one;
    tbb::task_arena(1).execute([&] { one = buildIbl(eq, smallSizes()); });
    const IblMaps many = buildIbl(eq, smallSizes());
    for (int f = 0; f < 6; ++f) {
        EXPECT_EQ(one.irradiance.faces[f][0].pixels, many.irradiance.faces[f][0].pixels);
        for (int l = 0; l < 5; ++l) EXPECT_EQ(one.prefiltered.faces[f][l].pixels, many.prefiltered.faces[f][l].pixels);
    }
    EXPECT_EQ(one.brdfLut.pixels, many.brdfLut.pixels);
}

// docs/algorithms.md §4.5 fresnelSchlickRoughness test values with F0 = 0.04.
TEST(Ibl, FresnelSchlickRoughnessTestValues) {
    EXPECT_NEAR(fresnelSchlickRoughness(0.5f, glm::vec3(0.04f), 0.5f).x, 0.054375f, 1e-7f);
    EXPECT_NEAR(fresnelSchlickRoughness(0.1f, glm::vec3(0.04f), 0.9f).x, 0.0754294f, 1e-7f);
    EXPECT_NEAR(fresnelSchlickRoughness(0.9f, glm::vec3(0.04f), 0.1f).x, 0.0400086f, 1e-7f);
}

// docs/algorithms.md §4.5 ambient test: albedo (0.8, 0.6, 0.4), N·V 0.5, r 0.5, irradiance =
// prefiltered = 1, ao = 1, LUT (0.7269474, 0.0185315); ambient = diffuse + specular.
TEST(Ibl, AmbientCombinationTestValues) {
    AmbientInputs in;
    in.NdotV = 0.5f;
    in.albedo = {0.8f, 0.6f, 0.4f};
    in.roughness = 0.5f;
    in.irradiance = glm::vec3(1.0f);
    in.prefiltered = glm::vec3(1.0f);
    in.brdf = {0.7269474f, 0.0185315f};
    const glm::vec3 dielectric[2] = {{0.8145593f, 0.6254343f, 0.4363093f}, {0.6000894f, 0.4546999f, 0.3115822f}};
    for (int m = 0; m < 2; ++m) {
        in.metallic = static_cast<float>(m);
        const AmbientIbl a = ambientCombine(in);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(a.diffuse[c] + a.specular[c], dielectric[m][c], 1e-6f) << "metallic " << m << " channel " << c;
    }
    // The metal has no diffuse part; the dielectric's is kD·albedo with kD = 1 − 0.054375.
    in.metallic = 1.0f;
    EXPECT_EQ(ambientCombine(in).diffuse, glm::vec3(0.0f));
    in.metallic = 0.0f;
    EXPECT_NEAR(ambientCombine(in).diffuse.x, (1.0f - 0.054375f) * 0.8f, 1e-6f);
}

// White furnace through the lookups: constant maps of 1 give the §4.5 value of the looked-up LUT.
TEST(Ibl, AmbientIblLooksUpTheMaps) {
    const IblMaps maps = buildIbl(raster::Image<raster::Rgb32f>(64, 32, raster::Rgb32f{1.0f, 1.0f, 1.0f}), smallSizes());
    const glm::vec3 N(0.0f, 0.0f, 1.0f), V(0.0f, std::sqrt(0.75f), 0.5f);
    const AmbientIbl a = ambientIbl(maps, N, V, glm::vec3(0.8f), 0.0f, 0.3f);
    AmbientInputs in;
    in.NdotV = glm::dot(N, V);
    in.albedo = glm::vec3(0.8f);
    in.roughness = 0.3f;
    in.irradiance = sampleCube(maps.irradiance, N, 0.0f);
    in.prefiltered = glm::vec3(1.0f);
    in.brdf = sampleBrdfLut(maps.brdfLut, in.NdotV, 0.3f);
    const AmbientIbl b = ambientCombine(in);
    EXPECT_EQ(a.diffuse, b.diffuse);
    EXPECT_EQ(a.specular, b.specular);
}

}  // namespace
}  // namespace ohref::shading
