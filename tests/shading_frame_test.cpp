// tests/shading_frame_test.cpp: whole frames with every input of the forward pass (docs/pipeline.md
// steps 3 and 4): a white furnace, a real textured head, and thread-count invariance with
// shadows and image-based light.
#include "raster/quad.h"
#include "ref/scene/builtin/builtin_human.h"
#include "ref/scene/builtin/builtin_studio.h"
#include "ref/frame/frame.h"
#include "ref/scene/gltf_loader.h"
#include "ref/frame/ibl_cache.h"
#include "ref/scene/job.h"
#include "tests/support/test_scene_util.h"
#include "shading/ibl.h"
#include "shading/texture.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>

namespace ohref::ref {
namespace {

// Run outside ctest (which sets OHREF_CACHE_DIR to the build's Testing folder), these tests and
// the `ohref` processes they start keep the IBL cache in the temporary folder, not ~/.cache.
const bool kCacheInTemp = [] {
    ::setenv("OHREF_CACHE_DIR", (::testing::TempDir() + "ohref-ibl-cache").c_str(), /*overwrite=*/0);
    return true;
}();

// A constant white environment, its IBL from the shared cache.
std::shared_ptr<const shading::IblMaps> whiteIbl() {
    return iblForEnvironment("test:white", EnvironmentImage(64, 32, raster::Rgb32f{1.0f, 1.0f, 1.0f})).maps;
}

Job darkJob(int w, int h) {
    Job job = defaultJob();
    job.width = w;
    job.height = h;
    job.lighting.key.intensity = 0.0f;
    job.lighting.fill.intensity = 0.0f;
    job.lighting.rim.intensity = 0.0f;
    job.pose.clipsGiven = true;  // rest pose
    return job;
}

// A UV sphere of radius r at c, outward normals, counter-clockwise from outside.
Primitive sphere(glm::vec3 c, float r, int rings, int segments) {
    Primitive p;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segments; ++j) {
            const float theta = 3.14159265f * i / rings, phi = 2.0f * 3.14159265f * j / segments;
            const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            p.positions.push_back(c + r * n);
            p.normals.push_back(n);
            p.tangents.push_back(glm::vec4(-std::sin(phi), 0.0f, std::cos(phi), 1.0f));
            p.uv0.push_back({static_cast<float>(j) / segments, static_cast<float>(i) / rings});
        }
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const std::uint32_t a = i * (segments + 1) + j, b = a + segments + 1;
            p.indices.insert(p.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
        }
    return p;
}

// White furnace (docs/architecture.md §6): a white, rough (1), dielectric sphere in a uniform white
// environment with the direct lights off. The split sum predicts, with irradiance 0.997211 (the
// Riemann bias of docs/algorithms.md §4.4), F = fresnelSchlickRoughness(n·v, 0.04, 1) = 0.04 and the
// LUT's (A, B) at (n·v, 1): L = 0.96·0.997211 + (0.04·A + B). Tolerance 4e-3: fp16 storage of the
// maps (RTZ, ≤ 1e-3 near 1) and the LUT's bilinear lookup against the integrator.
TEST(ShadingFrame, WhiteFurnaceMatchesTheSplitSum) {
    Scene scene;
    const int node = testing::addMeshNode(scene, "ball", sphere({0, 1.55f, 0}, 0.12f, 48, 96));
    Material white;
    white.baseColorFactor = glm::vec4(1.0f);
    white.metallicFactor = 0.0f;
    white.roughnessFactor = 1.0f;
    scene.materials.push_back(white);
    scene.meshes[scene.nodes[node].mesh].primitives[0].material = 0;
    const Job job = darkJob(96, 96);
    const auto ibl = whiteIbl();
    const Frame frame = renderFrame(scene, job, ibl.get());
    const FrameBuffers& fb = frame.buffers;
    int checked = 0;
    for (int y = 0; y < job.height; y += 3)
        for (int x = 0; x < job.width; x += 3) {
            const std::uint32_t id = fb.visibility.triangleAt(x, y);
            if (id == raster::kNoTriangle) continue;
            // n·v from the sphere: the surface point and normal under this pixel.
            const raster::TriangleSetup& t = fb.draws.triangles[id];
            const glm::vec3 b = raster::sourceBarycentrics(t, x, y);
            const Primitive& prim = scene.meshes[0].primitives[0];
            const std::uint32_t* idx = &prim.indices[3 * t.source];
            const glm::vec3 p = prim.positions[idx[0]] * b.x + prim.positions[idx[1]] * b.y + prim.positions[idx[2]] * b.z;
            const glm::vec3 n = glm::normalize(p - glm::vec3(0, 1.55f, 0));
            const float NdotV = std::max(glm::dot(n, glm::normalize(job.camera.position - p)), 0.0f);
            if (NdotV < 0.2f) continue;  // grazing pixels: interpolated normals differ from the sphere's
            const glm::vec2 ab = shading::integrateBrdf(NdotV, 1.0f);
            const float expected = 0.96f * 0.997211f + (0.04f * ab.x + ab.y);
            EXPECT_NEAR(fb.hdrColor(x, y).r.toFloat(), expected, 4e-3f) << "pixel (" << x << ", " << y << "), n·v " << NdotV;
            EXPECT_EQ(fb.hdrColor(x, y).r, fb.hdrColor(x, y).b) << "a white furnace stays grey";
            ++checked;
        }
    EXPECT_GT(checked, 200);
}

// docs/architecture.md §7 with every pass of the forward pass on: shadow map, textures, IBL.
TEST(ShadingFrame, ShadowsTexturesAndIblGiveTheSameBitsForAnyThreadCount) {
    const Scene scene = builtinHuman();
    Job job = defaultJob();
    job.width = 256;
    job.height = 144;
    job.pose.time = 1.5f;
    const auto ibl = iblForEnvironment("builtin:studio", builtinStudio()).maps;
    Frame one, many;
    tbb::task_arena(1).execute([&] { one = renderFrame(scene, job, ibl.get()); });
    tbb::task_arena(7).execute([&] { many = renderFrame(scene, job, ibl.get()); });
    EXPECT_EQ(one.buffers.shadowMap.depth, many.buffers.shadowMap.depth);
    EXPECT_EQ(std::memcmp(one.buffers.hdrColor.pixels.data(), many.buffers.hdrColor.pixels.data(),
                          one.buffers.hdrColor.pixels.size() * sizeof(raster::Rgba16f)),
              0);
    EXPECT_EQ(std::memcmp(one.buffers.sssAccum.pixels.data(), many.buffers.sssAccum.pixels.data(),
                          one.buffers.sssAccum.pixels.size() * sizeof(raster::Rgb16f)),
              0);
    EXPECT_EQ(one.buffers.viewDepth.pixels, many.buffers.viewDepth.pixels);
    // The shadow pass ran at the high preset's size, and the skin mask marks the face.
    EXPECT_EQ(one.buffers.shadowMap.size, 2048);
    EXPECT_EQ(one.buffers.skinMask(128, 60), 1);
    EXPECT_EQ(one.buffers.skinMask(2, 2), 0);
    EXPECT_GT(one.buffers.viewDepth(128, 60), 0.5f);
    EXPECT_LT(one.buffers.viewDepth(128, 60), 1.0f);
}

// Pearson correlation of two equally long series.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
    ma /= a.size();
    mb /= b.size();
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb);
}

// A real textured head (../shared/assets) in a white furnace with the direct lights off: each
// face pixel is k·albedo + s with k = 0.96·0.997211 and s the white specular term (which varies
// only slowly with n·v), albedo the sRGB-decoded base-colour texture at the pixel's UV. So the
// rendered luminance follows the texture's, pixel by pixel: their correlation is high, and it
// collapses for the texture read upside down (checked here too, so the test can tell).
TEST(ShadingFrame, RealHeadShowsItsBaseColourTexture) {
    const std::string path = std::string(OHREF_SHARED_DIR) + "/assets/facecap_arkit52/facecap_decoded.glb";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "../shared/assets is absent: " << path;
    const LoadResult loaded = loadGltf(path);
    const Scene& scene = loaded.scene;
    // Frame the one visible mesh (the face; the file's units are large).
    Job job = darkJob(200, 200);
    job.scene = path;
    const Frame probe = renderFrame(scene, job, nullptr);
    Aabb box;
    for (const PosedMesh& m : probe.cpu.posed.meshes)
        if (scene.meshes[m.mesh].primitives[0].material >= 0) box.extend(m.worldBounds);
    const glm::vec3 c = 0.5f * (box.min + box.max);
    const float r = 0.5f * glm::length(box.max - box.min);
    job.camera.target = c;
    job.camera.position = c + glm::vec3(0, 0, 2.2f * r);
    job.camera.near = 0.1f * r;
    job.camera.far = 5.0f * r;
    const auto ibl = whiteIbl();
    const Frame frame = renderFrame(scene, job, ibl.get());
    const FrameBuffers& fb = frame.buffers;
    const shading::Texture2D tex = shading::makeTexture(scene.textures[0].image, true);
    shading::SamplerState sampler;
    sampler.minFilter = shading::MinFilter::Linear;
    std::vector<double> rendered, expected, flipped;
    for (int y = 0; y < job.height; ++y)
        for (int x = 0; x < job.width; ++x) {
            const std::uint32_t id = fb.visibility.triangleAt(x, y);
            if (id == raster::kNoTriangle) continue;
            const raster::TriangleSetup& t = fb.draws.triangles[id];
            const std::uint32_t d = fb.draws.drawOf(t.source);
            const PosedMesh& pm = frame.cpu.posed.meshes[frame.drawSources[d].posedMesh];
            const Primitive& prim = scene.meshes[pm.mesh].primitives[frame.drawSources[d].primitive];
            if (prim.material < 0 || !scene.materials[prim.material].baseColorTexture.valid()) continue;
            const glm::vec3 b = raster::sourceBarycentrics(t, x, y);
            const std::uint32_t* idx = &prim.indices[3 * (t.source - fb.draws.drawBase[d])];
            const glm::vec2 uv = prim.uv0[idx[0]] * b.x + prim.uv0[idx[1]] * b.y + prim.uv0[idx[2]] * b.z;
            const auto luma = [](glm::vec4 v) { return 0.2126 * v.r + 0.7152 * v.g + 0.0722 * v.b; };
            const raster::Rgba16f& px = fb.hdrColor(x, y);
            rendered.push_back(luma({px.r.toFloat(), px.g.toFloat(), px.b.toFloat(), 1.0f}));
            expected.push_back(luma(shading::sampleLod(tex, sampler, uv, 1.0f)));
            flipped.push_back(luma(shading::sampleLod(tex, sampler, glm::vec2(uv.x, 1.0f - uv.y), 1.0f)));
        }
    ASSERT_GT(rendered.size(), 3000u);
    const double right = correlation(rendered, expected), wrong = correlation(rendered, flipped);
    std::printf("face pixels %zu, correlation %.4f (upside down %.4f)\n", rendered.size(), right, wrong);
    EXPECT_GT(right, 0.9) << "rendered luminance against the texture's, " << rendered.size() << " pixels";
    EXPECT_LT(wrong, right - 0.3) << "the check cannot tell an upside-down texture (" << wrong << " vs " << right << ")";
}

}  // namespace
}  // namespace ohref::ref
