// tests/degenerate_test.cpp: degenerate but legal input renders without a NaN or an infinity in
// any buffer of the frame: zero-area and needle triangles, vertices behind the camera,
// all-zero normals, zero-length tangents under a normal map, roughness 0 and 1 (metallic 0 and 1),
// a black and an all-infinite environment, skin weights that sum to 0. Every case renders at high
// with DoF on, so every pass runs.
#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "tests/support/test_scene_util.h"
#include "shading/ibl.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace ohref::ref {
namespace {

using testing::addMeshNode;
using testing::triangle;

const glm::vec3 kCentre{0.0f, 1.55f, 0.0f};  // where the default camera looks

Job smallJob() {
    Job job = defaultJob();
    job.width = 48;
    job.height = 27;
    job.dof.enabled = true;
    job.dof.focalDistance = 0.3f;
    job.dof.focalRange = 0.05f;
    job.pose.clipsGiven = true;  // the rest pose: these scenes have no animation
    return job;
}

// Counts the non-finite values of every buffer the frame holds, per buffer.
std::string nonFinite(const Frame& frame, const Job& job) {
    std::string bad;
    for (const BufferDesc& b : frameBufferDescs(job)) {
        const std::span<const std::byte> bytes = frameBufferBytes(frame, b.name);
        std::size_t count = 0;
        if (b.format == BufferFormat::Rgba16f || b.format == BufferFormat::Rgb16f) {
            for (std::size_t i = 0; i + 1 < bytes.size(); i += 2) {
                std::uint16_t h;
                std::memcpy(&h, bytes.data() + i, 2);
                count += (h & 0x7C00u) == 0x7C00u ? 1 : 0;  // exponent all ones: INF or NaN
            }
        } else if (b.format == BufferFormat::R32f) {
            for (std::size_t i = 0; i + 3 < bytes.size(); i += 4) {
                float f;
                std::memcpy(&f, bytes.data() + i, 4);
                count += std::isfinite(f) ? 0 : 1;
            }
        }
        if (count) bad += b.name + ": " + std::to_string(count) + " non-finite values; ";
    }
    return bad;
}

// A skin material (so SSS runs on it) of the given roughness and metallic.
int addMaterial(Scene& scene, float roughness, float metallic, bool sss = true) {
    Material m;
    m.roughnessFactor = roughness;
    m.metallicFactor = metallic;
    m.baseColorFactor = {0.8f, 0.6f, 0.5f, 1.0f};
    m.sss = sss;
    scene.materials.push_back(m);
    return static_cast<int>(scene.materials.size()) - 1;
}

// A lit backdrop behind the case, so the frame has ordinary pixels around the odd ones.
Scene withBackdrop() {
    Scene scene;
    Primitive back = triangle(kCentre + glm::vec3(0.0f, 0.0f, -0.3f), 0.6f);
    back.material = addMaterial(scene, 0.5f, 0.0f, false);
    addMeshNode(scene, "backdrop", back);
    return scene;
}

shading::IblMaps smallIbl(float value) {
    raster::Image<raster::Rgb32f> equirect(16, 8);
    for (auto& p : equirect.pixels) p = {value, value, value};
    shading::IblSizes sizes;
    sizes.environment = 16;
    sizes.irradiance = 4;
    sizes.prefiltered = 8;
    sizes.prefilteredLevels = 4;
    sizes.brdfLut = 16;
    sizes.sampleCount = 16;
    return shading::buildIbl(equirect, sizes);
}

void expectFinite(const Scene& scene, const char* what, const shading::IblMaps* ibl = nullptr) {
    const Job job = smallJob();
    const Frame frame = renderFrame(scene, job, ibl);
    EXPECT_TRUE(frame.ran("dof") && frame.ran("sss") && frame.ran("bloom"));
    EXPECT_EQ(nonFinite(frame, job), "") << what;
}

TEST(Degenerate, ZeroAreaAndNeedleTriangles) {
    Scene scene = withBackdrop();
    Primitive point = triangle(kCentre, 0.1f);
    point.positions = {kCentre, kCentre, kCentre};
    point.material = addMaterial(scene, 0.5f, 0.0f);
    addMeshNode(scene, "point", point);
    Primitive line = triangle(kCentre, 0.1f);
    line.positions = {kCentre, kCentre + glm::vec3(0.1f, 0.0f, 0.0f), kCentre + glm::vec3(0.2f, 0.0f, 0.0f)};
    line.material = point.material;
    addMeshNode(scene, "collinear", line);
    Primitive needle = triangle(kCentre, 0.1f);
    needle.positions = {kCentre + glm::vec3(-0.2f, 0.01f, 0.05f), kCentre + glm::vec3(0.2f, 0.01f, 0.05f),
                        kCentre + glm::vec3(0.2f, 0.01f + 1e-6f, 0.05f)};
    needle.material = point.material;
    addMeshNode(scene, "needle", needle);
    expectFinite(scene, "zero-area and needle triangles");
}

TEST(Degenerate, VerticesBehindTheCamera) {
    Scene scene = withBackdrop();
    Primitive p = triangle(kCentre, 0.1f);
    p.positions = {kCentre + glm::vec3(-0.1f, -0.05f, 0.0f), kCentre + glm::vec3(0.1f, -0.05f, 0.0f),
                   glm::vec3(0.0f, 1.6f, 3.0f)};  // behind the camera at z = 0.75
    p.material = addMaterial(scene, 0.5f, 0.0f);
    addMeshNode(scene, "crossing", p);
    Primitive behind = triangle(glm::vec3(0.0f, 1.6f, 2.0f), 0.2f);  // wholly behind
    behind.material = p.material;
    addMeshNode(scene, "behind", behind);
    expectFinite(scene, "vertices behind the camera");
}

TEST(Degenerate, ZeroNormalsAndZeroTangentsUnderANormalMap) {
    Scene scene = withBackdrop();
    Texture flat;
    flat.image = raster::Image<raster::Rgba8>(2, 2);
    for (auto& t : flat.image.pixels) t = {128, 128, 255, 255};
    scene.textures.push_back(flat);
    Primitive p = triangle(kCentre, 0.15f);
    p.normals.assign(3, glm::vec3(0.0f));
    p.tangents.assign(3, glm::vec4(0.0f));
    p.material = addMaterial(scene, 0.5f, 0.0f);
    scene.materials[p.material].normalTexture.texture = 0;
    addMeshNode(scene, "zero normals", p);
    expectFinite(scene, "all-zero normals and tangents");
}

TEST(Degenerate, RoughnessZeroAndOne) {
    for (float roughness : {0.0f, 1.0f})
        for (float metallic : {0.0f, 1.0f}) {
            Scene scene = withBackdrop();
            Primitive p = triangle(kCentre, 0.15f);
            p.material = addMaterial(scene, roughness, metallic);
            addMeshNode(scene, "surface", p);
            const shading::IblMaps ibl = smallIbl(1.0f);
            expectFinite(scene, ("roughness " + std::to_string(roughness) + " metallic " + std::to_string(metallic)).c_str(), &ibl);
        }
}

TEST(Degenerate, BlackAndInfiniteEnvironments) {
    Scene scene = withBackdrop();
    Primitive p = triangle(kCentre, 0.15f);
    p.material = addMaterial(scene, 0.3f, 0.0f);
    addMeshNode(scene, "surface", p);
    Primitive metal = triangle(kCentre + glm::vec3(0.1f, 0.0f, 0.05f), 0.1f);
    metal.material = addMaterial(scene, 0.0f, 1.0f);
    addMeshNode(scene, "metal", metal);
    for (float value : {0.0f, std::numeric_limits<float>::infinity()}) {
        const shading::IblMaps ibl = smallIbl(value);
        expectFinite(scene, value == 0.0f ? "a black environment" : "an all-infinite environment", &ibl);
    }
}

TEST(Degenerate, SkinWeightsThatSumToZero) {
    Scene scene = withBackdrop();
    Primitive p = triangle(kCentre, 0.15f);
    p.joints.assign(3, glm::uvec4(0));
    p.weights.assign(3, glm::vec4(0.0f));
    p.material = addMaterial(scene, 0.5f, 0.0f);
    const int joint = testing::addNode(scene, "joint");
    const int node = addMeshNode(scene, "skinned", p);
    Skin skin;
    skin.joints = {joint};
    skin.inverseBind = {glm::mat4(1.0f)};
    scene.skins.push_back(skin);
    scene.nodes[node].skin = 0;
    expectFinite(scene, "weights that sum to 0");
}

}  // namespace
}  // namespace ohref::ref
