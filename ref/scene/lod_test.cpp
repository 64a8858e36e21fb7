// ref/scene/lod_test.cpp: MSFT_lod groups read by the loader and selected per character
// (ref/scene/lod.h), on a small glTF made in code: a group node with two lower levels.
#include "ref/scene/lod.h"

#include "ref/io/error.h"
#include "ref/scene/gltf_export.h"
#include "ref/scene/gltf_loader.h"
#include "tests/support/gltf_test_util.h"
#include "tests/support/input_error.h"

#include <gtest/gtest.h>

namespace ohref::ref {
namespace {

using testutil::GltfBuilder;
using testutil::TempDir;

// Node 0 "group" (mesh 0, child node 3 "detail" with mesh 0) holds MSFT_lod ids [1, 2]: node 1
// "lod1" (mesh 0 moved to x = 2) and node 2 "lod2" (mesh 0 at x = 4), both outside the hierarchy.
GltfBuilder lodGltf() {
    GltfBuilder b = testutil::triangle();
    b.json["nodes"] = {{{"name", "group"}, {"mesh", 0}, {"children", {3}}, {"extensions", {{"MSFT_lod", {{"ids", {1, 2}}}}}}},
                       {{"name", "lod1"}, {"mesh", 0}, {"translation", {2, 0, 0}}},
                       {{"name", "lod2"}, {"mesh", 0}, {"translation", {4, 0, 0}}},
                       {{"name", "detail"}, {"mesh", 0}, {"translation", {0, 1, 0}}}};
    b.json["extensionsUsed"] = {"MSFT_lod"};
    return b;
}

TEST(Lod, LoaderReadsTheLevels) {
    const TempDir dir;
    const LoadResult loaded = loadGltf(lodGltf().writeGltf(dir));
    EXPECT_TRUE(loaded.warnings.empty()) << loaded.warnings.front();
    EXPECT_EQ(loaded.scene.nodes[0].lodLevels, (std::vector<int>{1, 2}));
    EXPECT_EQ(lodGroupCount(loaded.scene), 1);
}

TEST(Lod, LevelZeroDropsTheLowerLevels) {
    const TempDir dir;
    Scene scene = loadGltf(lodGltf().writeGltf(dir)).scene;
    selectLod(scene, 0);
    EXPECT_EQ(scene.nodes[0].mesh, 0);
    EXPECT_EQ(scene.nodes[3].mesh, 0);
    EXPECT_EQ(scene.nodes[1].mesh, -1);
    EXPECT_EQ(scene.nodes[2].mesh, -1);
    EXPECT_EQ(scene.nodes[0].lodGroup, 0);
    EXPECT_EQ(scene.nodes[3].lodGroup, 0);
    EXPECT_EQ(lodGroupCount(scene), 0);
    EXPECT_EQ(scene.roots, (std::vector<int>{0}));
}

TEST(Lod, LevelOneStandsInTheGroupsPlace) {
    const TempDir dir;
    Scene scene = loadGltf(lodGltf().writeGltf(dir)).scene;
    selectLod(scene, 1);
    EXPECT_EQ(scene.nodes[0].mesh, -1);
    EXPECT_EQ(scene.nodes[3].mesh, -1);  // the group's subtree is level 0
    EXPECT_EQ(scene.nodes[1].mesh, 0);
    EXPECT_EQ(scene.nodes[2].mesh, -1);
    EXPECT_EQ(scene.nodes[1].lodGroup, 0);
    EXPECT_EQ(scene.roots, (std::vector<int>{0, 1}));
}

TEST(Lod, LevelPastTheLastDrawsTheLast) {
    const TempDir dir;
    Scene scene = loadGltf(lodGltf().writeGltf(dir)).scene;
    selectLod(scene, 9);
    EXPECT_EQ(scene.nodes[2].mesh, 0);
    EXPECT_EQ(scene.nodes[1].mesh, -1);
    EXPECT_EQ(scene.nodes[0].mesh, -1);
}

TEST(Lod, ALevelUnderAParentIsPlacedUnderTheGroupsParent) {
    GltfBuilder b = lodGltf();
    b.json["nodes"].push_back({{"name", "holder"}, {"children", {0}}, {"translation", {0, 0, 5}}});
    b.json["scenes"] = {{{"nodes", {4}}}};
    const TempDir dir;
    Scene scene = loadGltf(b.writeGltf(dir)).scene;
    selectLod(scene, 2);
    EXPECT_EQ(scene.nodes[2].parent, 4);
    EXPECT_EQ(scene.nodes[4].children, (std::vector<int>{0, 2}));
}

// The export writes the drawn level only, each of its mesh nodes with extras.lodGroup, which the
// loader reads back: a backend reading the GLB culls the group as ohref does.
TEST(Lod, ExportKeepsTheDrawnLevelAndItsGroup) {
    const TempDir dir;
    Scene scene = loadGltf(lodGltf().writeGltf(dir)).scene;
    selectLod(scene, 1);
    const std::string glb = dir.file("lod1.glb");
    exportGlb(scene, glb);
    const Scene back = loadGltf(glb).scene;
    std::string difference;
    EXPECT_TRUE(sameGeometry(scene, back, &difference)) << difference;
    EXPECT_EQ(back.nodes[1].lodGroup, 0);
    EXPECT_EQ(back.nodes[1].mesh, 0);
    EXPECT_EQ(back.nodes[0].mesh, -1);
    EXPECT_EQ(back.nodes[0].lodGroup, -1);
    EXPECT_EQ(lodGroupCount(back), 0);
}

TEST(Lod, BadLevelsAreRefused) {
    const TempDir dir;
    const auto error = [&](const nlohmann::json& ids, const std::string& expected) {
        GltfBuilder b = lodGltf();
        b.json["nodes"][0]["extensions"]["MSFT_lod"]["ids"] = ids;
        const std::string path = b.writeGltf(dir);
        const std::string message = testutil::inputErrorOf([&] { loadGltf(path); });
        EXPECT_NE(message.find(expected), std::string::npos) << message;
    };
    error({1, 9}, "node 0: extensions.MSFT_lod.ids[1]");
    error({0}, "node 0: extensions.MSFT_lod.ids[0]: names the node itself");
    error({3}, "node 3 is a child of node 0 (a level of detail must be outside every hierarchy)");
    error({1, 1}, "node 1 is already a level of node 0");
    error("x", "node 0 (\"group\"): extensions.MSFT_lod.ids: expected an array of node indices");
    GltfBuilder b = testutil::triangle();
    b.json["nodes"][0]["extras"] = {{"lodGroup", 7}};
    const std::string path = b.writeGltf(dir, "group.gltf");
    EXPECT_NE(testutil::inputErrorOf([&] { loadGltf(path); }).find("node 0 (\"root\"): extras.lodGroup: expected a node index"),
              std::string::npos);
}

}  // namespace
}  // namespace ohref::ref
