// shading/forward_test.cpp: the forward pass's vector form (shading/forward_chunk.h) against its
// scalar form, forwardPassReference, byte for byte, on every Highway target this build compiled,
// under both depth storages and a non-default fp16 store, for each PCF kernel, with and without
// the IBL, on a synthetic surface whose every material input varies per pixel.
#include "raster/simd_targets.h"  // before Highway: the same target list as the pass

#include "raster/draw.h"
#include "raster/formats.h"
#include "raster/rasterizer.h"
#include "shading/forward.h"
#include "shading/ibl.h"
#include "shading/shadow.h"
#include "shading/texture.h"

#include <gtest/gtest.h>
#include <hwy/highway.h>
#include <hwy/targets.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace ohref::shading {
namespace {

constexpr int kWidth = 96, kHeight = 72;

// A wavy sheet facing the camera (+Z), split in two draws: a textured double-sided skin draw and
// a plain one, plus an occluder above it that only the shadow map sees.
struct Sheet {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec4> tangents;
    std::vector<glm::vec2> uv0;
    std::vector<std::uint32_t> left, right;
    std::vector<glm::vec3> occluder{{-0.3f, -0.2f, 0.6f}, {0.1f, 0.3f, 0.6f}, {0.2f, -0.3f, 0.6f}};
    std::vector<std::uint32_t> occluderIndices{0, 1, 2};

    Sheet() {
        constexpr int n = 12;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const float u = static_cast<float>(i) / n, v = static_cast<float>(j) / n;
                const float z = 0.15f * std::sin(7.0f * u) * std::cos(5.0f * v);
                positions.emplace_back(2.0f * u - 1.0f, 2.0f * v - 1.0f, z);
                normals.push_back(glm::normalize(glm::vec3(-0.5f * std::cos(7.0f * u), 0.4f * std::sin(5.0f * v), 1.0f)));
                tangents.emplace_back(glm::normalize(glm::vec3(1.0f, 0.1f * v, 0.2f * u)), (i + j) % 3 == 0 ? -1.0f : 1.0f);
                uv0.emplace_back(3.0f * u, 2.0f * v);
            }
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const std::uint32_t a = j * (n + 1) + i, b = a + 1, c = a + (n + 1), d = c + 1;
                std::vector<std::uint32_t>& out = i < n / 2 ? left : right;
                // Every fifth quad wound the other way: the back faces of the double-sided draw.
                if ((i + 2 * j) % 5 == 0) out.insert(out.end(), {a, c, b, b, c, d});
                else out.insert(out.end(), {a, b, c, b, d, c});
            }
    }
};

raster::Image<raster::Rgba8> pattern(int size, int seed) {
    raster::Image<raster::Rgba8> img(size, size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
            img(x, y) = {static_cast<std::uint8_t>((x * 37 + y * 11 + seed * 53) & 255),
                         static_cast<std::uint8_t>((x * 5 + y * 29 + seed * 17) & 255),
                         static_cast<std::uint8_t>((x * 13 + y * 7 + seed * 91) & 255),
                         static_cast<std::uint8_t>(255 - ((x + y + seed) & 63))};
    return img;
}

struct Outputs {
    raster::Image<raster::Rgba16f> hdr{kWidth, kHeight};
    raster::Image<raster::Rgb16f> sss{kWidth, kHeight};
    raster::Image<std::uint8_t> skin{kWidth, kHeight};
    raster::Image<float> depth{kWidth, kHeight};
    ForwardOutputs views() { return {hdr.view(), sss.view(), skin.view(), depth.view()}; }
};

template <class T>
bool sameBytes(const raster::Image<T>& a, const raster::Image<T>& b) {
    return std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(T)) == 0;
}

class ForwardVector : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        IblSizes sizes;
        sizes.environment = 32;
        sizes.irradiance = 8;
        sizes.prefiltered = 16;
        sizes.prefilteredLevels = 5;
        sizes.brdfLut = 32;
        sizes.sampleCount = 16;
        raster::Image<raster::Rgb32f> equirect(64, 32);
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 64; ++x)
                equirect(x, y) = {0.2f + 3.0f * static_cast<float>((x * 7 + y) % 13) / 13.0f, 0.5f + 0.01f * x, 0.1f + 0.05f * y};
        ibl_ = new IblMaps(buildIbl(equirect, sizes));
    }
    static void TearDownTestSuite() { delete ibl_; }

    // Renders the sheet with both forms under the active store rules and compares the bytes.
    void expectSameBytes(PcfKernel kernel, bool withIbl, const std::string& what) {
        const Sheet sheet;
        const Texture2D base = makeTexture(pattern(16, 1), true), orm = makeTexture(pattern(8, 2), false),
                        normal = makeTexture(pattern(16, 3), false), emissive = makeTexture(pattern(4, 4), true);
        ForwardDraw textured{sheet.positions, sheet.normals, sheet.tangents, sheet.uv0, {}, sheet.left, {}};
        SurfaceMaterial& m = textured.material;
        m.baseColorFactor = {0.9f, 0.8f, 0.7f, 1.0f};
        m.metallic = 0.6f;
        m.roughness = 0.9f;
        m.emissive = {0.3f, 0.1f, 0.0f};
        m.normalScale = 0.8f;
        m.occlusionStrength = 0.7f;
        m.baseColorTexture.texture = &base;
        m.metallicRoughnessTexture.texture = &orm;
        m.occlusionTexture.texture = &orm;
        m.normalTexture.texture = &normal;
        m.emissiveTexture.texture = &emissive;
        m.emissiveTexture.sampler.minFilter = MinFilter::NearestMipmapNearest;
        m.sss = true;
        m.doubleSided = true;
        ForwardDraw plain{sheet.positions, sheet.normals, {}, sheet.uv0, {}, sheet.right, {}};
        plain.material.baseColorFactor = {0.2f, 0.5f, 0.9f, 1.0f};
        plain.material.metallic = 0.0f;
        plain.material.roughness = 0.35f;
        const ForwardDraw draws[] = {textured, plain};

        const glm::vec3 eye(0.2f, -0.1f, 2.5f);
        const glm::mat4 view = glm::lookAt(eye, glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
        const glm::mat4 proj = glm::perspective(glm::radians(50.0f), float(kWidth) / kHeight, 0.1f, 10.0f);
        const raster::DrawCall calls[] = {{textured.positions, textured.indices, raster::CullMode::None},
                                          {plain.positions, plain.indices, raster::CullMode::Back}};
        const raster::AssembledDraws assembled = raster::assembleDraws(calls, proj * view, kWidth, kHeight);
        raster::VisibilityBuffer vis(kWidth, kHeight);
        raster::rasterizeVisibility(assembled.triangles, vis);

        const raster::DrawCall casters[] = {calls[0], calls[1], {sheet.occluder, sheet.occluderIndices, raster::CullMode::None}};
        const ShadowFit fit = fitShadow(glm::vec3(-1.0f, -1.0f, -0.3f), glm::vec3(1.0f, 1.0f, 0.7f), {0.3f, 0.2f, -1.0f});
        const ShadowMap map = renderShadowMap(casters, fit, 64);

        ForwardParams params;
        params.cameraPosWorld = eye;
        params.view = view;
        params.lights[0] = {glm::normalize(glm::vec3(-0.3f, -0.2f, 1.0f)), {3.0f, 2.9f, 2.7f}};
        params.lights[1] = {glm::normalize(glm::vec3(0.8f, 0.1f, 0.4f)), {0.5f, 0.6f, 0.9f}};
        params.lights[2] = {glm::normalize(glm::vec3(0.0f, 0.5f, -1.0f)), {1.0f, 1.0f, 1.0f}};  // behind most pixels
        params.clearColor = {0.1f, 0.2f, 0.3f, 0.0f};
        params.shadowMap = &map;
        params.shadow = {kernel, fit.viewProjection()};
        params.ibl = withIbl ? ibl_ : nullptr;

        Outputs reference;
        forwardPassReference(params, draws, assembled, vis, reference.views());
        int skinPixels = 0, covered = 0;
        for (int y = 0; y < kHeight; ++y)
            for (int x = 0; x < kWidth; ++x) {
                skinPixels += reference.skin(x, y);
                covered += vis.triangleAt(x, y) != raster::kNoTriangle;
            }
        ASSERT_GT(skinPixels, 500) << what;
        ASSERT_GT(covered - skinPixels, 500) << what;
        for (std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
            hwy::SetSupportedTargetsForTest(target);
            Outputs vector;
            forwardPass(params, draws, assembled, vis, vector.views());
            const std::string name = what + " on " + hwy::TargetName(target);
            EXPECT_TRUE(sameBytes(vector.hdr, reference.hdr)) << name;
            EXPECT_TRUE(sameBytes(vector.sss, reference.sss)) << name;
            EXPECT_TRUE(sameBytes(vector.skin, reference.skin)) << name;
            EXPECT_TRUE(sameBytes(vector.depth, reference.depth)) << name;
        }
        hwy::SetSupportedTargetsForTest(0);
    }

    static IblMaps* ibl_;
};

IblMaps* ForwardVector::ibl_ = nullptr;

TEST_F(ForwardVector, SameBytesAsTheScalarFormForEveryKernel) {
    expectSameBytes(PcfKernel::Pcf3x3, true, "3x3 with IBL");
    expectSameBytes(PcfKernel::Pcf2x2, true, "2x2 with IBL");
    expectSameBytes(PcfKernel::Hard1x1, false, "1x1 without IBL");
}

// An implementation profile's rules: fp16 stores to nearest even with INF on overflow, and float32
// depth, which the vector PCF compares as floats instead of as codes.
TEST_F(ForwardVector, SameBytesUnderAProfilesStoreAndDepthRules) {
    raster::HalfStore store;
    store.rounding = raster::HalfRounding::NearestEven;
    store.overflow = raster::HalfOverflow::Infinity;
    raster::setHalfStore(store);
    raster::setDepthStorage(raster::DepthStorage::Float32);
    expectSameBytes(PcfKernel::Pcf3x3, true, "float32 depth, RNE fp16");
    raster::setDepthStorage(raster::DepthStorage::Unorm24);
    raster::setHalfStore({});
}

// The code-space bound of the 24-bit comparison: bound − 1 is below t, bound is not.
TEST(ShadowCodeBound, IsTheExactEdgeOfTheComparison) {
    EXPECT_EQ(shadowCodeBound(std::nanf("")), 0u);
    EXPECT_EQ(shadowCodeBound(-0.5f), 0u);
    EXPECT_EQ(shadowCodeBound(0.0f), 0u);
    EXPECT_EQ(shadowCodeBound(1.0f), raster::kDepth24Max);
    EXPECT_EQ(shadowCodeBound(1.5f), raster::kDepth24Max + 1);
    for (int k = 0; k < 20000; ++k) {
        const float t = std::ldexp(static_cast<float>((k * 2654435761u) % 1000003u), -20) - 0.01f;
        const std::uint32_t b = shadowCodeBound(t);
        if (b > 0) EXPECT_TRUE(raster::fromDepth24(b - 1) < t) << t;
        if (b <= raster::kDepth24Max) EXPECT_FALSE(raster::fromDepth24(b) < t) << t;
    }
}

}  // namespace
}  // namespace ohref::shading
