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

// SimpleSkin's rotation keys are written to three decimals (0.707, 0.707): not unit. glTF 2.0
// §3.11 (animations) asks for unit rotations; sampling normalises every rotation it returns, so
// the pose equals that of the same file with its keys normalised up front (in double here).
TEST(PoseAssets, SimpleSkinRotationKeysAreNormalisedWhenSampled) {
    SKIP_WITHOUT_ASSETS();
    const LoadResult r = loadGltf(kAssets + "/SimpleSkin/SimpleSkin.gltf");
    Scene unit = r.scene;
    for (Animation& a : unit.animations)
        for (std::size_t s = 0; s < a.samplers.size(); ++s) {
            bool rotation = false;
            for (const AnimationChannel& ch : a.channels) rotation |= ch.sampler == static_cast<int>(s) && ch.path == AnimPath::Rotation;
            if (!rotation) continue;
            std::vector<float>& out = a.samplers[s].output;
            for (std::size_t k = 0; k + 3 < out.size(); k += 4) {
                const double len = std::sqrt(double(out[k]) * out[k] + double(out[k + 1]) * out[k + 1] +
                                             double(out[k + 2]) * out[k + 2] + double(out[k + 3]) * out[k + 3]);
                for (int c = 0; c < 4; ++c) out[k + c] = static_cast<float>(out[k + c] / len);
            }
        }
    float worst = 0.0f, worstLen = 0.0f;
    for (float t : {0.25f, 0.75f, 1.25f, 1.75f, 2.1f, 2.6f, 3.3f, 4.6f, 5.5f}) {
        const PoseDesc pose = clipAt("#0", t);
        const PosedScene a = skinScene(r.scene, evaluatePose(r.scene, pose, "test"), MorphOrder::AfterSkinning);
        const PosedScene b = skinScene(unit, evaluatePose(unit, pose, "test"), MorphOrder::AfterSkinning);
        const float d = maxDistance(a, b);
        std::printf("  SimpleSkin t = %.2f: %.3g m from the pose of the normalised keys\n", t, d);
        worst = std::max(worst, d);
        const AnimationSampler& sampler = r.scene.animations[0].samplers[0];
        float q[4];
        sampleAnimation(sampler, t, true, q);
        worstLen = std::max(worstLen, std::fabs(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0f));
    }
    EXPECT_LT(worst, 1e-6f);     // the model is 1 unit tall: float rounding of the two normalisations
    EXPECT_LT(worstLen, 1e-6f);  // every sample unit
}

// The Fox has no NORMAL: glTF §3.7.2.1 asks for flat normals, so after posing every triangle's
// three normals are its posed face normal, worked out here in double from the posed positions.
TEST(PoseAssets, FoxNormalsAreThePosedFacesNormals) {
    SKIP_WITHOUT_ASSETS();
    const LoadResult r = loadGltf(kAssets + "/Fox/Fox.glb");
    ASSERT_TRUE(r.scene.meshes[0].primitives[0].flatNormals);
    for (float t : {0.4f, 1.0f, 2.3f}) {
        const PosedScene posed = skinScene(r.scene, evaluatePose(r.scene, clipAt("Survey", t), "test"), MorphOrder::AfterSkinning);
        double worst = 0.0;
        int triangles = 0, notFlat = 0;
        for (const PosedMesh& pm : posed.meshes)
            for (const PosedPrimitive& pp : pm.primitives)
                for (std::size_t v = 0; v + 2 < pp.positions.size(); v += 3) {
                    const glm::dvec3 p0(pp.positions[v]), p1(pp.positions[v + 1]), p2(pp.positions[v + 2]);
                    const glm::dvec3 n = glm::cross(p1 - p0, p2 - p0);
                    if (glm::length(n) < 1e-6) continue;  // a sliver: its normal is not defined well
                    const glm::dvec3 face = n / glm::length(n);
                    ++triangles;
                    notFlat += pp.normals[v] != pp.normals[v + 1] || pp.normals[v] != pp.normals[v + 2];
                    for (int k = 0; k < 3; ++k) {
                        const double c = std::clamp(glm::dot(face, glm::dvec3(pp.normals[v + k])), -1.0, 1.0);
                        worst = std::max(worst, std::acos(c));
                    }
                }
        std::printf("  Fox Survey %.1f s: %d triangles, largest angle between a vertex normal and its posed face: %.3g°\n",
                    t, triangles, worst * 180.0 / 3.14159265358979);
        EXPECT_GT(triangles, 500);
        EXPECT_EQ(notFlat, 0);  // one normal per triangle, bit for bit
        // Radians. The float cross product of a thin triangle's edges loses relative precision
        // (about 1e-7·|e1||e2| / |e1 × e2|): the Fox's thinnest give 5e-4 (0.03°); the bind-pose
        // normals skinned per vertex, as before, were up to 74° off.
        EXPECT_LT(worst, 1e-3);
    }
}

// facecap.glb (EXT_meshopt_compression, KHR_mesh_quantization, KHR_texture_basisu) against
// facecap_decoded.glb, the same file decoded to float32 (assets/facecap_arkit52/CREDIT.txt).
// The original stores POSITION and the morph POSITION deltas as integers (UNSIGNED_SHORT,
// SHORT, not normalized) that float32 holds exactly, so the two bind poses are the same numbers;
// the animations store morph weights as UNSIGNED_BYTE/255 and rotations as SHORT/32767
// (QUATERNION filter), which the decoded file holds as the float32 of the same quotients. A
// decoding fault (a wrong byte, filter or normalisation) moves a vertex by at least one step of
// a stored integer: one POSITION step is the mesh nodes' scale chain, 0.00194938469 × 0.01 × 10
// = 1.949e-4 world units; one weight step (1/255) moves a vertex by its delta / 255; one rotation
// step (1/32767) by ~3e-5 × the distance to the pivot. The tolerance is half a POSITION step,
// 9.7e-5: far above float rounding (the head is ~2 units across: ~1e-7 per operation), below any
// decoding fault. Normals: the two files were decoded by different meshoptimizer versions, whose
// OCTAHEDRAL filters round differently: 18 of the 4368 normals are one 8-bit step apart in one
// component (1/127, 0.39° here); the tolerance is 1°, about two such steps.
TEST(PoseAssets, FacecapMeshoptPosesLikeItsDecodedCopy) {
    SKIP_WITHOUT_ASSETS();
    const LoadResult packed = loadGltf(kAssets + "/facecap_arkit52/facecap.glb");
    const LoadResult plain = loadGltf(kAssets + "/facecap_arkit52/facecap_decoded.glb");
    const Scene& a = packed.scene;
    const Scene& b = plain.scene;
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    for (std::size_t m = 0; m < a.meshes.size(); ++m) {
        EXPECT_EQ(a.meshes[m].targetNames, b.meshes[m].targetNames) << m;
        EXPECT_EQ(a.meshes[m].targetFacs, b.meshes[m].targetFacs) << m;
        ASSERT_EQ(a.meshes[m].primitives.size(), b.meshes[m].primitives.size());
        for (std::size_t p = 0; p < a.meshes[m].primitives.size(); ++p) {
            const Primitive& pa = a.meshes[m].primitives[p];
            const Primitive& pb = b.meshes[m].primitives[p];
            EXPECT_EQ(pa.targets.size(), pb.targets.size());
            EXPECT_EQ(pa.indices.size() / 3, pb.indices.size() / 3);
            EXPECT_EQ(pa.indices, pb.indices);
            EXPECT_EQ(pa.positions, pb.positions);  // integers, exact in float32
        }
    }
    EXPECT_EQ(a.meshes[2].primitives[0].targets.size(), 52u);
    EXPECT_EQ(a.meshes[2].primitives[0].indices.size() / 3, 5032u);
    EXPECT_EQ(a.animations.size(), 4u);
    // The KTX2 base colour loads without texels; the decoded copy's PNG has them.
    ASSERT_EQ(a.textures.size(), 1u);
    EXPECT_NE(a.textures[0].undecodable.find("Basis Universal data"), std::string::npos);
    EXPECT_TRUE(b.textures[0].undecodable.empty());

    float worst = 0.0f, worstNormal = 0.0f;
    for (std::size_t clip = 0; clip < a.animations.size(); ++clip)
        for (float t : {0.0f, 1.3f, 4.71f, 9.05f}) {
            const PoseDesc pose = clipAt("#" + std::to_string(clip), t);
            const PosedScene pa = skinScene(a, evaluatePose(a, pose, "test"), MorphOrder::AfterSkinning);
            const PosedScene pb = skinScene(b, evaluatePose(b, pose, "test"), MorphOrder::AfterSkinning);
            worst = std::max(worst, maxDistance(pa, pb));
            for (std::size_t m = 0; m < pa.meshes.size(); ++m)
                for (std::size_t p = 0; p < pa.meshes[m].primitives.size(); ++p)
                    for (std::size_t v = 0; v < pa.meshes[m].primitives[p].normals.size(); ++v) {
                        const float c = glm::dot(glm::normalize(pa.meshes[m].primitives[p].normals[v]),
                                                 glm::normalize(pb.meshes[m].primitives[p].normals[v]));
                        worstNormal = std::max(worstNormal, std::acos(std::clamp(c, -1.0f, 1.0f)));
                    }
        }
    std::printf("  facecap.glb vs facecap_decoded.glb, 4 clips x 4 times: max position difference %.3g "
                "(half a POSITION step: 9.7e-5), max normal angle %.3g deg\n",
                worst, worstNormal * 180.0 / 3.14159265358979);
    EXPECT_LT(worst, 9.7e-5f);
    EXPECT_LT(worstNormal, glm::radians(1.0f));
}

}  // namespace
}  // namespace ohref::ref
