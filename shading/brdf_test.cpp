#include "shading/brdf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace ohref::shading {
namespace {

// docs/algorithms.md §5 quotes 7 decimals: allow half a unit of the last quoted place plus float32
// round-off (~1e-6 relative, the spec's float32-vs-float64 agreement).
float quoted(float value) {
    return 5e-8f + 1e-6f * std::fabs(value);
}

// A float64 port of §5 "Recommended", written from the formulas (not from brdf.cpp), fed with
// the same float inputs, to check every value to 1e-6 relative beyond the quoted digits.
struct Reference {
    double D, G, F[3], spec[3], diffuse[3], specular[3];
};

Reference referenceCookTorrance(const BrdfInputs& in) {
    auto dot = [](glm::dvec3 a, glm::dvec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; };
    const glm::dvec3 N(in.N), V(in.V), L(in.L);
    glm::dvec3 H = V + L;
    H /= std::sqrt(dot(H, H));
    const double nv = std::max(dot(N, V), 0.0), nl = std::max(dot(N, L), 0.0);
    const double nh = std::max(dot(N, H), 0.0), hv = std::max(dot(H, V), 0.0);
    const double r = in.roughness, a2 = r * r * r * r, pi = 3.14159265358979323846;
    const double denom = nh * nh * (a2 - 1.0) + 1.0;
    const double k = (r + 1.0) * (r + 1.0) / 8.0;
    Reference out{};
    out.D = a2 / (pi * denom * denom);
    out.G = (nv / (nv * (1.0 - k) + k)) * (nl / (nl * (1.0 - k) + k));
    for (int c = 0; c < 3; ++c) {
        const double F0 = in.F0[c];
        out.F[c] = F0 + (1.0 - F0) * std::pow(1.0 - hv, 5.0);
        out.spec[c] = out.D * out.G * out.F[c] / (4.0 * nv * nl + 1e-4);
        const double kD = (1.0 - out.F[c]) * (1.0 - in.metallic);
        out.diffuse[c] = kD * in.albedo[c] / pi * in.radiance[c] * nl;
        out.specular[c] = out.spec[c] * in.radiance[c] * nl;
    }
    return out;
}

void expectRelative(float actual, double expected, double rel, const char* what) {
    EXPECT_NEAR(actual, expected, rel * std::fabs(expected)) << what;
}

// docs/algorithms.md §5 test configuration 1: n = +Z, v = (0, 0.6, 0.8), l = (0.6, 0, 0.8).
BrdfInputs configuration1(float roughness, float metallic) {
    BrdfInputs in;
    in.N = {0.0f, 0.0f, 1.0f};
    in.V = {0.0f, 0.6f, 0.8f};
    in.L = {0.6f, 0.0f, 0.8f};
    in.albedo = {0.8f, 0.6f, 0.4f};
    in.metallic = metallic;
    in.roughness = roughness;
    in.F0 = baseReflectivity(in.albedo, metallic);
    in.radiance = glm::vec3(1.0f);
    return in;
}

// The half vector and its cosines of configuration 1, as §5 quotes them.
TEST(Brdf, Configuration1HalfVector) {
    const BrdfInputs in = configuration1(0.5f, 0.0f);
    const glm::vec3 H = glm::normalize(in.V + in.L);
    EXPECT_NEAR(H.x, 0.3312946f, quoted(0.3312946f));
    EXPECT_NEAR(H.y, 0.3312946f, quoted(0.3312946f));
    EXPECT_NEAR(H.z, 0.8834522f, quoted(0.8834522f));
    EXPECT_NEAR(glm::dot(H, in.V), 0.9055385f, quoted(0.9055385f));
}

// §5 configuration 1, roughness 0.5, dielectric: D, G, F, spec, Lo.
TEST(Brdf, Configuration1Rough05Dielectric) {
    const BrdfInputs in = configuration1(0.5f, 0.0f);
    EXPECT_NEAR(distributionGGX(0.8834522f, 0.5f), 0.2763837f, quoted(0.2763837f));
    EXPECT_NEAR(geometrySmith(0.8f, 0.8f, 0.5f), 0.8729288f, quoted(0.8729288f));
    const glm::vec3 F = fresnelSchlick(0.9055385f, in.F0);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(F[c], 0.0400072f, quoted(0.0400072f)) << "channel " << c;

    const BrdfResult r = cookTorrance(in);
    const float nl = 0.8f;
    const glm::vec3 lo = r.diffuse + r.specular;
    const float expectedLo[3] = {0.1985843f, 0.1496923f, 0.1008003f};
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(r.specular[c], 0.0037703f * nl, quoted(0.0037703f) * nl) << "channel " << c;
        EXPECT_NEAR(lo[c], expectedLo[c], quoted(expectedLo[c])) << "channel " << c;
    }
}

// §5 configuration 1, roughness 0.5, metal: F = albedo-tinted, no diffuse (kD = 0).
TEST(Brdf, Configuration1Rough05Metal) {
    const BrdfInputs in = configuration1(0.5f, 1.0f);
    const float expectedF[3] = {0.8000015f, 0.6000030f, 0.4000045f};
    const float expectedSpec[3] = {0.0753920f, 0.0565442f, 0.0376963f};
    const float expectedLo[3] = {0.0603136f, 0.0452353f, 0.0301571f};
    const glm::vec3 F = fresnelSchlick(0.9055385f, in.F0);
    const BrdfResult r = cookTorrance(in);
    const float nl = 0.8f;
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(F[c], expectedF[c], quoted(expectedF[c])) << "channel " << c;
        EXPECT_NEAR(r.specular[c], expectedSpec[c] * nl, quoted(expectedSpec[c]) * nl) << "channel " << c;
        EXPECT_EQ(r.diffuse[c], 0.0f) << "channel " << c;
        EXPECT_NEAR(r.diffuse[c] + r.specular[c], expectedLo[c], quoted(expectedLo[c])) << "channel " << c;
    }
}

// §5 configuration 1, roughness 0.25, dielectric: the sharper lobe.
TEST(Brdf, Configuration1Rough025Dielectric) {
    const BrdfInputs in = configuration1(0.25f, 0.0f);
    EXPECT_NEAR(distributionGGX(0.8834522f, 0.25f), 0.0251022f, quoted(0.0251022f));
    EXPECT_NEAR(geometrySmith(0.8f, 0.8f, 0.25f), 0.9090575f, quoted(0.9090575f));
    const BrdfResult r = cookTorrance(in);
    const float expectedLo[3] = {0.1958534f, 0.1469614f, 0.0980693f};
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(r.specular[c], 0.0003566f * 0.8f, quoted(0.0003566f) * 0.8f) << "channel " << c;
        EXPECT_NEAR(r.diffuse[c] + r.specular[c], expectedLo[c], quoted(expectedLo[c])) << "channel " << c;
    }
}

// §5 test configuration 2 (grazing view): v = (0, 0.96, 0.28), l = (−0.6, 0, 0.8), r = 0.3.
TEST(Brdf, Configuration2GrazingView) {
    BrdfInputs in;
    in.V = {0.0f, 0.96f, 0.28f};
    in.L = {-0.6f, 0.0f, 0.8f};
    in.roughness = 0.3f;
    in.metallic = 0.0f;
    in.F0 = glm::vec3(0.04f);
    const glm::vec3 H = glm::normalize(in.V + in.L);
    const float NdotH = glm::dot(in.N, H), HdotV = glm::dot(H, in.V);
    EXPECT_NEAR(NdotH, 0.6902685f, quoted(0.6902685f));
    EXPECT_NEAR(HdotV, 0.7823043f, quoted(0.7823043f));
    EXPECT_NEAR(distributionGGX(NdotH, 0.3f), 0.0092699f, quoted(0.0092699f));
    EXPECT_NEAR(geometrySmith(0.28f, 0.8f, 0.3f), 0.6154925f, quoted(0.6154925f));
    EXPECT_NEAR(fresnelSchlick(HdotV, in.F0).r, 0.0404694f, quoted(0.0404694f));
    // spec is the BRDF value; cookTorrance's specular includes radiance (1) · n·l (0.8).
    EXPECT_NEAR(cookTorrance(in).specular.r / 0.8f, 0.0002577f, quoted(0.0002577f));
}

// Every §5 configuration against the float64 port (fed the same float inputs). Tolerance 2e-6
// relative for D and what contains it: D's denominator (n·h)²(α² − 1) + 1 cancels (0.27 from
// −0.73 and 1 at r = 0.5), which amplifies the float error of n·h about 5×; the measured error is
// 1.2e-6. F, G and the diffuse part stay within 1e-6.
TEST(Brdf, MatchesFloat64Port) {
    const BrdfInputs configs[] = {configuration1(0.5f, 0.0f), configuration1(0.5f, 1.0f),
                                  configuration1(0.25f, 0.0f), [] {
                                      BrdfInputs in;
                                      in.V = {0.0f, 0.96f, 0.28f};
                                      in.L = {-0.6f, 0.0f, 0.8f};
                                      in.albedo = {0.8f, 0.6f, 0.4f};
                                      in.roughness = 0.3f;
                                      in.metallic = 0.0f;
                                      in.F0 = glm::vec3(0.04f);
                                      return in;
                                  }()};
    for (const BrdfInputs& in : configs) {
        SCOPED_TRACE(::testing::Message() << "roughness " << in.roughness << " metallic " << in.metallic
                                          << " V.y " << in.V.y);
        const Reference ref = referenceCookTorrance(in);
        const glm::vec3 H = glm::normalize(in.V + in.L);
        const float nv = glm::max(glm::dot(in.N, in.V), 0.0f), nl = glm::max(glm::dot(in.N, in.L), 0.0f);
        expectRelative(distributionGGX(glm::dot(in.N, H), in.roughness), ref.D, 2e-6, "D");
        expectRelative(geometrySmith(nv, nl, in.roughness), ref.G, 1e-6, "G");
        const glm::vec3 F = fresnelSchlick(glm::dot(H, in.V), in.F0);
        const BrdfResult r = cookTorrance(in);
        for (int c = 0; c < 3; ++c) {
            expectRelative(F[c], ref.F[c], 1e-6, "F");
            expectRelative(r.specular[c], ref.specular[c], 2e-6, "specular");
            if (in.metallic < 1.0f) expectRelative(r.diffuse[c], ref.diffuse[c], 1e-6, "diffuse");
        }
    }
}

// docs/algorithms.md §4.5 tests of fresnelSchlickRoughness with F0 = 0.04.
TEST(Brdf, FresnelSchlickRoughnessMatchesAlgorithms45) {
    const glm::vec3 F0(0.04f);
    EXPECT_NEAR(fresnelSchlickRoughness(0.5f, F0, 0.5f).r, 0.054375f, quoted(0.054375f));
    EXPECT_NEAR(fresnelSchlickRoughness(0.1f, F0, 0.9f).g, 0.0754294f, quoted(0.0754294f));
    EXPECT_NEAR(fresnelSchlickRoughness(0.9f, F0, 0.1f).b, 0.0400086f, quoted(0.0400086f));
}

// fresnelSchlickRoughness takes max(1 − r, F0): a metal F0 above 1 − r keeps F = F0 at any angle.
TEST(Brdf, FresnelSchlickRoughnessKeepsHighF0) {
    const glm::vec3 F0(0.9f, 0.5f, 0.2f);
    const glm::vec3 F = fresnelSchlickRoughness(0.0f, F0, 0.5f);
    EXPECT_EQ(F.r, 0.9f);          // max(0.5, 0.9) − 0.9 = 0
    EXPECT_EQ(F.g, 0.5f);          // max(0.5, 0.5) − 0.5 = 0
    EXPECT_NEAR(F.b, 0.5f, 1e-7f); // 0.2 + (0.5 − 0.2)·1
}

// Schlick's ends: F(cos 1) = F0 exactly and F(cos 0) = 1; cosθ outside [0, 1] is clamped.
TEST(Brdf, FresnelSchlickEnds) {
    const glm::vec3 F0(0.04f, 0.5f, 1.0f);
    EXPECT_EQ(fresnelSchlick(1.0f, F0), F0);
    EXPECT_EQ(fresnelSchlick(1.5f, F0), F0);
    EXPECT_EQ(fresnelSchlick(0.0f, F0), glm::vec3(1.0f));
    EXPECT_EQ(fresnelSchlick(-0.5f, F0), glm::vec3(1.0f));
}

// GGX at roughness 1 is the constant 1/π (α² = 1), the value §4.3 uses ("D = 1/π").
TEST(Brdf, DistributionGGXRoughness1IsOneOverPi) {
    for (float nh : {0.0f, 0.3f, 0.7f, 1.0f}) EXPECT_FLOAT_EQ(distributionGGX(nh, 1.0f), 1.0f / kPi) << nh;
}

// G1 is 1 at x = 1 for any k, and the §4.2 IBL remap k = r²/2 plugs in unchanged.
TEST(Brdf, GeometrySchlickGGXTakesK) {
    EXPECT_EQ(geometrySchlickGGX(1.0f, 0.28125f), 1.0f);
    // NdotV 0.5, r 0.5, k = 0.125: 0.5/(0.5·0.875 + 0.125) = 0.5/0.5625 = 0.8888889.
    EXPECT_NEAR(geometrySchlickGGX(0.5f, 0.125f), 0.88888889f, 1e-7f);
    // geometrySmith is G1(l)·G1(v) with k = (r + 1)²/8: r = 0.5 gives k = 0.28125.
    EXPECT_EQ(geometrySmith(0.6f, 0.8f, 0.5f), geometrySchlickGGX(0.8f, 0.28125f) * geometrySchlickGGX(0.6f, 0.28125f));
}

// π is the float nearest to π, the same float the shaders' 3.14159265359 gives.
TEST(Brdf, PiConstant) {
    EXPECT_EQ(kPi, 3.14159265359f);
    EXPECT_EQ(kPi, static_cast<float>(3.14159265358979323846));
}

// F0 = mix(0.04, albedo, metallic): dielectric 0.04, metal the albedo, half way the mean.
TEST(Brdf, BaseReflectivityIsGlslMix) {
    const glm::vec3 albedo(0.8f, 0.6f, 0.4f);
    EXPECT_EQ(baseReflectivity(albedo, 0.0f), glm::vec3(0.04f));
    EXPECT_EQ(baseReflectivity(albedo, 1.0f), albedo);
    EXPECT_NEAR(baseReflectivity(albedo, 0.5f).r, 0.42f, 1e-7f);
}

// A light below the horizon (n·l ≤ 0) contributes nothing, and no NaN comes out of the
// 1e-4 guard when n·v = 0 too.
TEST(Brdf, BackLightAndGrazingAreZeroAndFinite) {
    BrdfInputs in = configuration1(0.5f, 0.0f);
    in.L = {0.6f, 0.0f, -0.8f};
    BrdfResult r = cookTorrance(in);
    EXPECT_EQ(r.diffuse, glm::vec3(0.0f));
    EXPECT_EQ(r.specular, glm::vec3(0.0f));
    in.V = {0.0f, 1.0f, 0.0f};
    in.L = {1.0f, 0.0f, 0.0f};
    r = cookTorrance(in);
    EXPECT_EQ(r.diffuse, glm::vec3(0.0f));
    EXPECT_EQ(r.specular, glm::vec3(0.0f));
}

// Radiance scales both parts linearly per channel (a shadow term of 0.5 halves them exactly:
// multiplying by a power of two is exact).
TEST(Brdf, RadianceScalesBothParts) {
    BrdfInputs in = configuration1(0.5f, 0.0f);
    const BrdfResult full = cookTorrance(in);
    in.radiance = glm::vec3(0.5f, 1.0f, 0.25f);
    const BrdfResult scaled = cookTorrance(in);
    EXPECT_EQ(scaled.diffuse, full.diffuse * glm::vec3(0.5f, 1.0f, 0.25f));
    EXPECT_EQ(scaled.specular, full.specular * glm::vec3(0.5f, 1.0f, 0.25f));
}

}  // namespace
}  // namespace ohref::shading
