// Posing the real assets of ../shared/assets (assets/README.md) as glTF 2.0 says: weights that do
// not sum to one, rotation keys that are not unit, flat normals after skinning. Every test is
// skipped, saying so, when the assets are absent. The synthetic cases: pose_test.cpp,
// skinning_test.cpp.
#include "ref/pose/cpu_phase.h"
#include "ref/pose/pose.h"
#include "ref/pose/skinning.h"
#include "ref/scene/gltf_loader.h"

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

namespace ohref::ref {
namespace {

const std::string kAssets = OHREF_SHARED_DIR "/assets";

#define SKIP_WITHOUT_ASSETS()                                                                      \
    do {                                                                                           \
        if (!std::filesystem::exists(kAssets)) GTEST_SKIP() << "needs ../shared/assets: no " << kAssets; \
    } while (0)

PoseDesc clipAt(const std::string& clip, float time) {
    PoseDesc pose;
    pose.time = time;
    pose.clips = {ClipDesc{clip}};
    pose.clipsGiven = true;
    return pose;
}

struct HullCheck {
    int outside = 0;      // skinned vertices outside the box of their joints' rigid images
    float maxOutside = 0.0f;  // metres beyond that box
};

// With weights that sum to one, a skinned position Σ wᵢ·Jᵢp (wᵢ ≥ 0) is a convex combination of
// the four rigid images Jᵢp, so it lies in their bounding box. Computed here from the palette and
// the file's joints, independently of skinning.cpp's sums.
HullCheck checkConvexHull(const Scene& scene, const PoseFrame& pose, const PosedScene& posed) {
    HullCheck c;
    for (const PosedMesh& pm : posed.meshes) {
        const Node& node = scene.nodes[pm.node];
        if (node.skin < 0) continue;
        const glm::mat4* palette = pose.joints.data() + paletteOffset(scene, node.skin);
        for (const PosedPrimitive& pp : pm.primitives) {
            const Primitive& prim = scene.meshes[pm.mesh].primitives[pp.primitive];
            for (std::size_t v = 0; v < prim.positions.size(); ++v) {
                glm::vec3 lo(1e30f), hi(-1e30f);
                for (int i = 0; i < 4; ++i) {
                    if (prim.weights[v][i] == 0.0f) continue;
                    const glm::vec3 q(palette[prim.joints[v][i]] * glm::vec4(prim.positions[v], 1.0f));
                    lo = glm::min(lo, q);
                    hi = glm::max(hi, q);
                }
                const glm::vec3 p = pp.positions[v];
                const glm::vec3 beyond = glm::max(lo - p, p - hi);
                const float d = std::max({beyond.x, beyond.y, beyond.z});
                if (d > 1e-4f) {  // float sums of four terms: far below 0.1 mm
                    ++c.outside;
                    c.maxOutside = std::max(c.maxOutside, d);
                }
            }
        }
    }
    return c;
}

float maxDistance(const PosedScene& a, const PosedScene& b) {
    float d = 0.0f;
    for (std::size_t m = 0; m < a.meshes.size(); ++m)
        for (std::size_t p = 0; p < a.meshes[m].primitives.size(); ++p)
            for (std::size_t v = 0; v < a.meshes[m].primitives[p].positions.size(); ++v)
                d = std::max(d, glm::length(a.meshes[m].primitives[p].positions[v] - b.meshes[m].primitives[p].positions[v]));
    return d;
}

// RobotExpressive's hands weigh up to 1.755 (assets/README.md): as stored, skinned vertices leave
// their joints' hull by metres; normalised at load (the default), none does.
TEST(PoseAssets, RobotExpressiveWeightsAreNormalisedAtLoad) {
    SKIP_WITHOUT_ASSETS();
    const std::string path = kAssets + "/RobotExpressive/RobotExpressive.glb";
    const LoadResult normalised = loadGltf(path);
    const LoadResult raw = loadGltf(path, GltfLoadOptions{false});
    int off = 0, offAfter = 0;
    for (std::size_t m = 0; m < raw.scene.meshes.size(); ++m)
        for (std::size_t p = 0; p < raw.scene.meshes[m].primitives.size(); ++p)
            for (std::size_t v = 0; v < raw.scene.meshes[m].primitives[p].weights.size(); ++v) {
                const glm::vec4 w = raw.scene.meshes[m].primitives[p].weights[v];
                const glm::vec4 n = normalised.scene.meshes[m].primitives[p].weights[v];
                off += std::fabs(((w.x + w.y) + w.z) + w.w - 1.0f) > 1e-3f;
                offAfter += std::fabs(((n.x + n.y) + n.z) + n.w - 1.0f) > 1e-6f;
            }
    EXPECT_GT(off, 700);  // the hands: 752 of 1108 vertices of their primitives
    EXPECT_EQ(offAfter, 0);
    int warned = 0;
    for (const std::string& w : normalised.warnings) warned += w.find("normalised to w / sum") != std::string::npos;
    EXPECT_GE(warned, 1);

    const PoseDesc idle = clipAt("Idle", 1.0f);
    const PoseFrame pose = evaluatePose(normalised.scene, idle, "test");
    const PosedScene a = skinScene(normalised.scene, pose, MorphOrder::AfterSkinning);
    const PosedScene b = skinScene(raw.scene, evaluatePose(raw.scene, idle, "test"), MorphOrder::AfterSkinning);
    const HullCheck inside = checkConvexHull(normalised.scene, pose, a);
    const HullCheck outside = checkConvexHull(raw.scene, pose, b);
    std::printf("  RobotExpressive Idle 1 s: as stored %d vertices up to %.3f m outside their joints' hull; "
                "normalised %d (max %.6f m); largest move %.3f m\n",
                outside.outside, outside.maxOutside, inside.outside, inside.maxOutside, maxDistance(a, b));
    EXPECT_EQ(inside.outside, 0);
    EXPECT_GT(outside.outside, 0);
    EXPECT_GT(outside.maxOutside, 0.5f);
}

}  // namespace
}  // namespace ohref::ref
