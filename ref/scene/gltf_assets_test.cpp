// The glTF loader on the real assets of ../shared/assets (assets/README.md): counts, FACS
// targets, flat normals, generated tangents and texture transforms of known files. Every test
// is skipped when the assets are absent. The synthetic cases: gltf_loader_test.cpp.
#include "ref/scene/gltf_loader.h"

#include "ref/io/error.h"
#include "tests/support/input_error.h"
#include "ref/scene/facs.h"

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

using testutil::contains;
template <class F>
std::string errorOf(F&& f) {
    return testutil::inputErrorOf(f);
}

const std::string kAssets = OHREF_SHARED_DIR "/assets";

#define SKIP_WITHOUT_ASSETS()                                                              \
    do {                                                                                   \
        if (!std::filesystem::exists(kAssets)) GTEST_SKIP() << "no assets at " << kAssets; \
    } while (0)

std::size_t vertexCount(const Scene& s) {
    std::size_t n = 0;
    for (const Mesh& m : s.meshes)
        for (const Primitive& p : m.primitives) n += p.positions.size();
    return n;
}

// assets/README.md: 4 meshes, 13 nodes, head mesh 2 with 52 ARKit targets (_L/_R names).
TEST(GltfLoaderAssets, FacecapDecodedHas52FacsTargets) {
    SKIP_WITHOUT_ASSETS();
    const LoadResult r = loadGltf(kAssets + "/facecap_arkit52/facecap_decoded.glb");
    EXPECT_EQ(r.scene.nodes.size(), 13u);
    ASSERT_EQ(r.scene.meshes.size(), 4u);
    EXPECT_EQ(vertexCount(r.scene), 4368u);
    const Mesh& head = r.scene.meshes[2];
    ASSERT_EQ(head.targetFacs.size(), 52u);
    std::vector<int> sorted = head.targetFacs;
    std::sort(sorted.begin(), sorted.end());
    for (int k = 0; k < 52; ++k) EXPECT_EQ(sorted[k], k);
    EXPECT_EQ(head.targetFacs[13], facsIndex("eyeBlinkLeft"));  // "eyeBlink_L"
    EXPECT_EQ(r.scene.animations.size(), 4u);
    EXPECT_EQ(r.scene.textures.size(), 1u);
    EXPECT_EQ(r.scene.textures[0].image.width, 1024);
    EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
}

// The original (meshopt-compressed, quantized, a KTX2 base colour) loads like its decoded copy
// (ref/pose/pose_assets_test.cpp compares the poses); its KTX2 image loads without texels, and
// whatever shades it says why and what to use instead.
TEST(GltfLoaderAssets, FacecapOriginalLoadsItsKtx2ImageUndecoded) {
    SKIP_WITHOUT_ASSETS();
    const std::string path = kAssets + "/facecap_arkit52/facecap.glb";
    const LoadResult r = loadGltf(path);
    EXPECT_EQ(r.scene.nodes.size(), 13u);
    ASSERT_EQ(r.scene.meshes.size(), 4u);
    EXPECT_EQ(vertexCount(r.scene), 4368u);
    EXPECT_EQ(r.scene.meshes[2].targetFacs.size(), 52u);
    ASSERT_EQ(r.scene.textures.size(), 1u);
    EXPECT_EQ(r.scene.textures[0].image.width, 0);
    EXPECT_EQ(r.scene.materials.at(0).baseColorTexture.texture, 0);  // KHR_texture_basisu's source
    EXPECT_TRUE(r.scene.materials[0].baseColorTexture.hasTransform);
    const std::string msg = errorOf([&] { requireDecoded(r.scene.textures[0]); });
    EXPECT_EQ(msg, path + ": image 0 (\"\"): supercompressionScheme 1 (BasisLZ): Basis Universal data; ohref has no "
                          "Basis Universal transcoder: transcode it to BC7/BC5 KTX2 offline, e.g. with `basisu -unpack` "
                          "or KTX-Software's `ktx transcode`");
    EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
}

TEST(GltfLoaderAssets, BrunetteSkinnedWithArkitTargets) {
    SKIP_WITHOUT_ASSETS();
    const LoadResult r = loadGltf(kAssets + "/rpm_brunette_arkit52/brunette-t.glb");
    ASSERT_EQ(r.scene.skins.size(), 1u);
    EXPECT_EQ(r.scene.skins[0].joints.size(), 67u);
    EXPECT_EQ(r.scene.meshes.size(), 10u);
    EXPECT_EQ(r.scene.materials.size(), 9u);
    EXPECT_EQ(r.scene.textures.size(), 17u);
    EXPECT_EQ(vertexCount(r.scene), 8026u);
    int skinnedNodes = 0, facsMeshes = 0;
    for (const Node& n : r.scene.nodes) skinnedNodes += n.mesh >= 0 && n.skin >= 0;
    for (const Mesh& m : r.scene.meshes) {
        if (m.targetFacs.size() != 67) continue;
        ++facsMeshes;
        EXPECT_EQ(std::count(m.targetFacs.begin(), m.targetFacs.end(), -1), 15) << m.name;  // the visemes
    }
    EXPECT_GE(skinnedNodes, 2);
    for (const std::string& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
    EXPECT_EQ(facsMeshes, 4);
}

struct AssetCounts {
    const char* path;
    std::size_t nodes, meshes, skins, joints0, animations, materials, images;
};

// Counts read independently from each file's JSON (python json.load), assets/README.md agrees.
TEST(GltfLoaderAssets, SampleModelsLoadWithKnownCounts) {
    SKIP_WITHOUT_ASSETS();
    const AssetCounts kCounts[] = {
        {"CesiumMan/CesiumMan.glb", 22, 1, 1, 19, 1, 1, 1},
        {"Fox/Fox.glb", 26, 1, 1, 24, 3, 1, 1},
        {"RobotExpressive/RobotExpressive.glb", 74, 14, 2, 43, 14, 3, 0},
        {"SimpleSkin/SimpleSkin.gltf", 3, 1, 1, 2, 1, 0, 0},
        {"LeePerrySmith_head/LeePerrySmith.glb", 3, 1, 0, 0, 0, 1, 0},
        {"DamagedHelmet/DamagedHelmet.glb", 1, 1, 0, 0, 0, 1, 5},
        {"NormalTangentTest/NormalTangentTest.glb", 2, 1, 0, 0, 0, 1, 3},
        {"morph_conformance/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf", 1, 1, 0, 0, 1, 1, 0},
        {"morph_conformance/AnimatedMorphSphere/glTF/AnimatedMorphSphere.gltf", 1, 1, 0, 0, 1, 1, 0},
        {"morph_conformance/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf", 2, 1, 0, 0, 0, 2, 1},
        {"morph_conformance/MorphStressTest/glTF/MorphStressTest.gltf", 1, 1, 0, 0, 3, 2, 3},
        {"morph_conformance/SimpleMorph/glTF/SimpleMorph.gltf", 1, 1, 0, 0, 1, 0, 0},
    };
    for (const AssetCounts& c : kCounts) {
        SCOPED_TRACE(c.path);
        LoadResult r;
        try {
            r = loadGltf(kAssets + "/" + c.path);
        } catch (const InputError& e) {
            ADD_FAILURE() << e.what();
            continue;
        }
        EXPECT_EQ(r.scene.nodes.size(), c.nodes);
        EXPECT_EQ(r.scene.meshes.size(), c.meshes);
        EXPECT_EQ(r.scene.materials.size(), c.materials);
        EXPECT_EQ(r.scene.textures.size(), c.images);
        EXPECT_EQ(r.scene.skins.size(), c.skins);
        if (c.skins) {
            EXPECT_EQ(r.scene.skins[0].joints.size(), c.joints0);
        }
        EXPECT_EQ(r.scene.animations.size(), c.animations);
        for (const std::string& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
    }
}

// Fox has no NORMAL: flat normals, so 576 triangles become 1,728 un-indexed vertices.
TEST(GltfLoaderAssets, FoxGetsFlatNormals) {
    SKIP_WITHOUT_ASSETS();
    const LoadResult r = loadGltf(kAssets + "/Fox/Fox.glb");
    const Primitive& p = r.scene.meshes[0].primitives[0];
    EXPECT_TRUE(p.flatNormals);
    EXPECT_EQ(p.indices.size(), 1728u);
    EXPECT_EQ(p.positions.size(), 1728u);
    const glm::vec3 cross = glm::cross(p.positions[1] - p.positions[0], p.positions[2] - p.positions[0]);
    const glm::vec3 face = cross / glm::length(cross);
    EXPECT_EQ(p.normals[0], face);
}

// Files without TANGENT get generated ones (ref/scene/tangents.h): unit, perpendicular to N, w = ±1.
TEST(GltfLoaderAssets, GeneratedTangentsAreUnitAndPerpendicular) {
    SKIP_WITHOUT_ASSETS();
    for (const char* name : {"NormalTangentTest/NormalTangentTest.glb", "LeePerrySmith_head/LeePerrySmith.glb"}) {
        SCOPED_TRACE(name);
        const LoadResult r = loadGltf(kAssets + "/" + name);
        int bad = 0;
        for (const Mesh& m : r.scene.meshes)
            for (const Primitive& p : m.primitives)
                for (std::size_t v = 0; v < p.positions.size(); ++v) {
                    const glm::vec3 t(p.tangents[v]);
                    // Tolerance: float normalisation and one Gram-Schmidt step, a few ulps.
                    bad += std::fabs(glm::length(t) - 1.0f) > 1e-5f || std::fabs(glm::dot(t, p.normals[v])) > 1e-4f ||
                           std::fabs(p.tangents[v].w) != 1.0f;
                }
        EXPECT_EQ(bad, 0);
    }
}

// KHR_texture_transform is implemented (docs/scene.md "Extensions"): TextureTransformTest loads
// without a warning, and each textureInfo carries the sample's transform as float.
TEST(GltfLoaderAssets, TextureTransformTestLoadsItsTransforms) {
    SKIP_WITHOUT_ASSETS();
    const std::string path = kAssets + "/TextureTransformTest/TextureTransformTest.gltf";
    const LoadResult r = loadGltf(path);
    ASSERT_EQ(r.scene.materials.size(), 9u);
    for (const std::string& w : r.warnings) EXPECT_FALSE(contains(w, "KHR_texture_transform")) << w;
    const auto tex = [&](int m) { return r.scene.materials[static_cast<std::size_t>(m)].baseColorTexture; };
    EXPECT_EQ(r.scene.materials[0].name, "Offset U");
    EXPECT_TRUE(tex(0).hasTransform);
    EXPECT_EQ(tex(0).offset, glm::vec2(0.5f, 0.0f));
    EXPECT_EQ(tex(0).transformScale, glm::vec2(1.0f));
    EXPECT_EQ(tex(0).rotation, 0.0f);
    EXPECT_EQ(tex(2).offset, glm::vec2(0.5f, 0.5f));  // "Offset UV"
    EXPECT_EQ(tex(3).rotation, static_cast<float>(0.39269908169872414));  // "Rotation": 22.5°
    EXPECT_EQ(tex(3).offset, glm::vec2(0.0f));
    EXPECT_EQ(tex(4).transformScale, glm::vec2(1.5f, 1.5f));  // "Scale"
    EXPECT_EQ(tex(5).offset, glm::vec2(-0.2f, -0.1f));  // "All"
    EXPECT_EQ(tex(5).rotation, 0.3f);
    EXPECT_EQ(tex(5).transformScale, glm::vec2(1.5f, 1.5f));
    EXPECT_EQ(tex(5).texCoord, 0);
    EXPECT_EQ(tex(5).texCoordFallback, -1);
    EXPECT_EQ(r.scene.materials[6].name, "Correct");
    EXPECT_FALSE(tex(6).hasTransform);
}

}  // namespace
}  // namespace ohref::ref
