// ohref's posed vertices of the shared morph-target assets against values worked out from the files
// alone by tools/pose-check/morph_reference.py (json + struct, double precision, every target with
// its weight: mesh.weights in the rest pose, LINEAR weights channels, a job's weights by target
// name), which printed the table below. Skipped, saying so, when ../shared/assets is absent.
#include "ref/pose/pose.h"
#include "ref/pose/skinning.h"
#include "ref/scene/gltf_loader.h"

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <string>

namespace ohref::ref {
namespace {

const std::string kAssets = OHREF_SHARED_DIR "/assets";

struct Expected {
    const char* asset;
    int node, primitive;
    int clip;  // -1: the rest pose
    float time;
    const char* jobWeights;  // "name=weight ..." as a job's pose.morphWeights
    glm::vec3 bind, posed;
};

const Expected kExpected[] = {
    // weights 0.5, 0.5
    {"morph_conformance/SimpleMorph/glTF/SimpleMorph.gltf", 0, 0, -1, 0.0f, "", {0.5f, 0.5f, 0.0f}, {0.5f, 1.5f, 0.0f}},
    {"morph_conformance/SimpleMorph/glTF/SimpleMorph.gltf", 0, 0, -1, 0.0f, "", {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}},
    {"morph_conformance/SimpleMorph/glTF/SimpleMorph.gltf", 0, 0, -1, 0.0f, "", {1.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}},
    // weights 0.5, 1
    {"morph_conformance/SimpleMorph/glTF/SimpleMorph.gltf", 0, 0, 0, 1.5f, "", {0.5f, 0.5f, 0.0f}, {1.0f, 2.0f, 0.0f}},
    {"morph_conformance/SimpleMorph/glTF/SimpleMorph.gltf", 0, 0, 0, 1.5f, "", {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}},
    {"morph_conformance/SimpleMorph/glTF/SimpleMorph.gltf", 0, 0, 0, 1.5f, "", {1.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}},
    // weights 0.683594, 0
    {"morph_conformance/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf", 0, 0, 0, 1.0f, "", {0.0100000007f, -0.00999999791f, 0.00999999978f}, {-0.999999894f, -0.999999905f, -0.294215766f}},
    {"morph_conformance/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf", 0, 0, 0, 1.0f, "", {-0.00999999978f, -0.00999999978f, 0.00999999978f}, {0.999999801f, -0.999999905f, -0.29421558f}},
    {"morph_conformance/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf", 0, 0, 0, 1.0f, "", {0.0100000035f, -0.00999999605f, -0.00999999978f}, {-1.00000017f, 0.999999874f, -0.294216411f}},
    // weights 0.180556, 0.819444
    {"morph_conformance/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf", 0, 0, 0, 2.9f, "", {0.0100000035f, -0.00999999605f, -0.00999999978f}, {-1.00000017f, 0.999999838f, -0.971781295f}},
    {"morph_conformance/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf", 0, 0, 0, 2.9f, "", {-0.00999999326f, -0.0100000054f, -0.00999999978f}, {0.999999149f, 0.999999838f, -0.971780331f}},
    {"morph_conformance/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf", 0, 0, 0, 2.9f, "", {0.0100000007f, -0.00999999791f, 0.00999999978f}, {-0.999999894f, -0.999999854f, 0.658162438f}},
    // weights 0.5
    {"morph_conformance/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf", 1, 0, -1, 0.0f, "", {-0.25f, 0.0f, 0.25f}, {-0.25f, 0.100000001f, 0.25f}},
    {"morph_conformance/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf", 1, 0, -1, 0.0f, "", {-0.25f, 0.0f, 0.0f}, {-0.25f, 0.100000001f, 0.0f}},
    {"morph_conformance/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf", 1, 0, -1, 0.0f, "", {-0.25f, 0.0f, -0.25f}, {-0.25f, 0.100000001f, -0.25f}},
    // weights 0.5
    {"morph_conformance/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf", 1, 1, -1, 0.0f, "", {0.0f, 0.0f, 0.0f}, {0.0f, 0.100000001f, 0.0f}},
    {"morph_conformance/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf", 1, 1, -1, 0.0f, "", {0.0f, 0.0f, -0.25f}, {0.0f, 0.100000001f, -0.25f}},
    {"morph_conformance/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf", 1, 1, -1, 0.0f, "", {0.25f, 0.0f, 0.0f}, {0.25f, 0.100000001f, 0.0f}},
    // weights 0, 0, 0, 0.175407, 0.549926, 0.896, 0.987259, 0.740741
    {"morph_conformance/MorphStressTest/glTF/MorphStressTest.gltf", 0, 1, 1, 1.3f, "", {1.17499995f, 0.449999988f, 0.25f}, {1.22436286f, 1.43725916f, 0.25f}},
    {"morph_conformance/MorphStressTest/glTF/MorphStressTest.gltf", 0, 1, 1, 1.3f, "", {1.17499995f, 0.5f, 0.200000003f}, {1.22436286f, 1.48725917f, 0.200000003f}},
    {"morph_conformance/MorphStressTest/glTF/MorphStressTest.gltf", 0, 1, 1, 1.3f, "", {1.125f, 0.449999988f, 0.200000003f}, {1.17436291f, 1.43725916f, 0.200000003f}},
    // weights 1, 0.740741, 4.55644e-09, 0, 0, 0, 0, 0
    {"morph_conformance/MorphStressTest/glTF/MorphStressTest.gltf", 0, 1, 2, 0.7f, "", {-1.82500005f, 0.449999988f, 0.25f}, {-1.7750001f, 1.44999999f, 0.25f}},
    {"morph_conformance/MorphStressTest/glTF/MorphStressTest.gltf", 0, 1, 2, 0.7f, "", {-1.82500005f, 0.5f, 0.200000003f}, {-1.7750001f, 1.5f, 0.200000003f}},
    {"morph_conformance/MorphStressTest/glTF/MorphStressTest.gltf", 0, 1, 2, 0.7f, "", {-1.875f, 0.449999988f, 0.200000003f}, {-1.82500005f, 1.44999999f, 0.200000003f}},
    // weights 1, 0, 0
    {"RobotExpressive/RobotExpressive.glb", 13, 0, -1, 0.0f, "Angry=1 Surprised=0 Sad=0", {4.86744367e-10f, 0.0125843901f, -0.00677069416f}, {0.220963619f, 2.87043943f, -1.19369742f}},
    {"RobotExpressive/RobotExpressive.glb", 13, 0, -1, 0.0f, "Angry=1 Surprised=0 Sad=0", {0.00528442208f, 0.010212387f, -0.00827909075f}, {0.69717272f, 2.75962004f, -0.848427404f}},
    {"RobotExpressive/RobotExpressive.glb", 13, 0, -1, 0.0f, "Angry=1 Surprised=0 Sad=0", {4.35872172e-10f, 0.0112638017f, -0.00827909075f}, {0.200392704f, 2.72758128f, -1.05455538f}},
    // weights 0, 0.25, 0.5
    {"RobotExpressive/RobotExpressive.glb", 13, 2, -1, 0.0f, "Angry=0 Surprised=0.25 Sad=0.5", {-0.00207593502f, -0.0105927223f, 0.00556956651f}, {-0.507071211f, 4.37652348f, 0.952518457f}},
    {"RobotExpressive/RobotExpressive.glb", 13, 2, -1, 0.0f, "Angry=0 Surprised=0.25 Sad=0.5", {-0.00204162113f, -0.0105473157f, 0.00409230217f}, {-0.47793721f, 4.23219561f, 0.958460703f}},
    {"RobotExpressive/RobotExpressive.glb", 13, 2, -1, 0.0f, "Angry=0 Surprised=0.25 Sad=0.5", {0.00207593502f, -0.0105927223f, 0.00556956651f}, {-0.069347289f, 4.38755789f, 1.03363593f}},
};

// The job's weights of a row: "Angry=0 Surprised=0.25 Sad=0.5".
std::vector<MorphWeightDesc> jobWeights(const std::string& text) {
    std::vector<MorphWeightDesc> out;
    std::istringstream in(text);
    for (std::string item; in >> item;) {
        const std::size_t eq = item.find('=');
        out.emplace_back(item.substr(0, eq), std::stof(item.substr(eq + 1)));
    }
    return out;
}

TEST(MorphAssets, PosedVerticesMatchTheFilesWorkedOutIndependently) {
    if (!std::filesystem::exists(kAssets)) GTEST_SKIP() << "needs ../shared/assets: no " << kAssets;
    std::map<std::string, Scene> scenes;
    for (const Expected& e : kExpected) {
        const std::string where = std::string(e.asset) + " node " + std::to_string(e.node) + " primitive " +
                                  std::to_string(e.primitive) + " clip " + std::to_string(e.clip) + " at " +
                                  std::to_string(e.time) + " s, bind (" + std::to_string(e.bind.x) + ", " +
                                  std::to_string(e.bind.y) + ", " + std::to_string(e.bind.z) + ")";
        auto it = scenes.find(e.asset);
        if (it == scenes.end()) it = scenes.emplace(e.asset, loadGltf(kAssets + "/" + e.asset).scene).first;
        const Scene& scene = it->second;
        PoseDesc desc;
        desc.clipsGiven = true;
        desc.time = e.time;
        if (e.clip >= 0) desc.clips = {ClipDesc{"#" + std::to_string(e.clip)}};
        desc.morphWeights = jobWeights(e.jobWeights);
        const PosedScene posed = skinScene(scene, evaluatePose(scene, desc, "job.json"), MorphOrder::AfterSkinning);
        const PosedPrimitive* pp = nullptr;
        for (const PosedMesh& m : posed.meshes)
            if (m.node == e.node) pp = &m.primitives.at(static_cast<std::size_t>(e.primitive));
        ASSERT_NE(pp, nullptr) << where;
        // Every vertex of that bind position (a flat primitive was un-indexed; a cube repeats its
        // corners), posed within float rounding of positions up to 100 units.
        const Primitive& prim = scene.meshes[static_cast<std::size_t>(scene.nodes[e.node].mesh)].primitives[e.primitive];
        int found = 0;
        for (std::size_t v = 0; v < prim.positions.size(); ++v) {
            if (prim.positions[v] != e.bind) continue;
            ++found;
            const float tolerance = 2e-6f * (1.0f + glm::length(e.posed)) * (e.clip >= 0 ? 4.0f : 1.0f);
            EXPECT_LE(glm::length(pp->positions[v] - e.posed), tolerance)
                << where << ": ohref (" << pp->positions[v].x << ", " << pp->positions[v].y << ", "
                << pp->positions[v].z << ")";
        }
        EXPECT_GT(found, 0) << where << ": no vertex at that bind position";
    }
}

}  // namespace
}  // namespace ohref::ref
