// ref/scene/builtin/builtin_human_test.cpp: builtin:human's contract (ref/scene/builtin/builtin_human.h): mesh size and
// consistency, skeleton and weights, the 52 localised FACS targets, materials, the idle clip,
// determinism.
#include "ref/scene/builtin/builtin_human.h"

#include "ref/scene/builtin/builtin_human_bust.h"
#include "ref/scene/builtin/det_math.h"
#include "ref/scene/facs.h"
#include "ref/pose/pose.h"
#include "ref/pose/skinning.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

namespace ohref::ref {
namespace {

// ref/scene/builtin/det_math.h: the polynomial sin/cos agree with a correctly rounded libm to ~1e-16 (a
// range-reduction error grows with |x|; 1e-15 over |x| <= 100), and exactly at 0.
TEST(BuiltinHumanDetMath, SinCosMatchLibm) {
    EXPECT_EQ(det::sin(0.0), 0.0);
    EXPECT_EQ(det::cos(0.0), 1.0);
    for (int i = -4000; i <= 4000; ++i) {
        const double x = i * 0.025 + 0.0001 * (i % 7);
        EXPECT_NEAR(det::sin(x), std::sin(x), 1e-15) << x;
        EXPECT_NEAR(det::cos(x), std::cos(x), 1e-15) << x;
    }
}

// The hash noise stays in [0, 1) and is periodic in x with the given period.
TEST(BuiltinHumanDetMath, ValueNoiseRangeAndPeriod) {
    for (int i = 0; i < 2000; ++i) {
        const double x = i * 0.37, y = i * 0.11;
        const double v = det::valueNoise(x, y, 16, 5u);
        ASSERT_GE(v, 0.0);
        ASSERT_LT(v, 1.0);
        ASSERT_NEAR(v, det::valueNoise(x + 16.0, y, 16, 5u), 1e-9) << x;  // x + 16 rounds the fraction
    }
    EXPECT_EQ(det::smoothstep(0.0, 0.005, -0.0), 0.0);
    EXPECT_EQ(det::smoothstep(0.0, 0.005, 0.01), 1.0);
}

// Built once: builtinHuman() is deterministic (tested below), so the tests can share it.
const Scene& human() {
    static const Scene scene = builtinHuman();
    return scene;
}

const Primitive& bust() {
    const Scene& s = human();
    return s.meshes[static_cast<std::size_t>(s.nodes[static_cast<std::size_t>(s.findNode("bust"))].mesh)].primitives[0];
}

double length(const glm::vec3& v) { return std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z); }

// The issue: at least 20k triangles, and not so many that skinning every frame is slow.
TEST(BuiltinHuman, BustHasEnoughTriangles) {
    const std::size_t triangles = bust().indices.size() / 3;
    EXPECT_GE(triangles, 20000u);
    EXPECT_LE(triangles, 45000u);
    EXPECT_EQ(bust().indices.size() % 3, 0u);
}

// scene.h: every vertex array has positions.size() entries; indices, materials, textures,
// meshes and skins in range.
TEST(BuiltinHuman, ArraysConsistentAndIndicesInRange) {
    const Scene& s = human();
    EXPECT_EQ(s.source, "builtin:human");
    for (const Mesh& m : s.meshes) {
        for (const Primitive& p : m.primitives) {
            const std::size_t n = p.positions.size();
            ASSERT_GT(n, 0u) << m.name;
            EXPECT_EQ(p.normals.size(), n) << m.name;
            EXPECT_EQ(p.tangents.size(), n) << m.name;
            EXPECT_EQ(p.uv0.size(), n) << m.name;
            EXPECT_TRUE(p.joints.empty() || p.joints.size() == n) << m.name;
            EXPECT_EQ(p.joints.size(), p.weights.size()) << m.name;
            for (std::uint32_t i : p.indices) ASSERT_LT(i, n) << m.name;
            EXPECT_GE(p.material, 0) << m.name;
            EXPECT_LT(p.material, static_cast<int>(s.materials.size())) << m.name;
            for (const MorphTarget& t : p.targets) EXPECT_EQ(t.positions.size(), n) << m.name;
            for (const glm::vec3& v : p.positions) ASSERT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
        }
    }
    for (const Material& mat : s.materials)
        for (const TextureRef* t : {&mat.baseColorTexture, &mat.metallicRoughnessTexture, &mat.normalTexture,
                                    &mat.occlusionTexture, &mat.emissiveTexture})
            EXPECT_LT(t->texture, static_cast<int>(s.textures.size())) << mat.name;
    for (const Node& n : s.nodes) {
        EXPECT_LT(n.mesh, static_cast<int>(s.meshes.size())) << n.name;
        EXPECT_LT(n.skin, static_cast<int>(s.skins.size())) << n.name;
    }
}

// Normals unit; tangents unit, orthogonal to the normal, w = ±1 (float rounding of unit vectors: 1e-5).
TEST(BuiltinHuman, NormalsAndTangentsAreOrthonormal) {
    for (const Mesh& m : human().meshes) {
        for (const Primitive& p : m.primitives) {
            for (std::size_t i = 0; i < p.positions.size(); ++i) {
                const glm::vec3 n = p.normals[i], t = glm::vec3(p.tangents[i]);
                ASSERT_NEAR(length(n), 1.0, 1e-5) << m.name << " vertex " << i;
                ASSERT_NEAR(length(t), 1.0, 1e-5) << m.name << " vertex " << i;
                ASSERT_NEAR(glm::dot(n, t), 0.0, 1e-5) << m.name << " vertex " << i;
                ASSERT_TRUE(p.tangents[i].w == 1.0f || p.tangents[i].w == -1.0f) << m.name << " vertex " << i;
            }
        }
    }
}

// Counter-clockwise outward winding: the computed normals point away from the head centre on
// the head, and the nose tip is the frontmost point of the face, looking along +Z.
TEST(BuiltinHuman, NormalsPointOutwardAndFaceLooksAlongPlusZ) {
    const Primitive& p = bust();
    std::size_t inward = 0, head = 0, front = 0;
    for (std::size_t i = 0; i < p.positions.size(); ++i) {
        const glm::vec3 q = p.positions[i];
        if (q.y < 1.52f) continue;
        ++head;
        if (glm::dot(p.normals[i], q - glm::vec3(0.0f, 1.595f, -0.005f)) < 0.0f) ++inward;
        if (q.z > p.positions[front].z) front = i;
    }
    EXPECT_LT(inward, head / 50) << "of " << head << " head vertices";  // only inside sockets and ears
    const glm::vec3 tip = p.positions[front];
    EXPECT_NEAR(tip.x, 0.0f, 0.005f);
    EXPECT_GT(tip.y, 1.55f);
    EXPECT_LT(tip.y, 1.58f);
    EXPECT_GT(tip.z, 0.10f);
    EXPECT_GT(p.normals[front].z, 0.8f);
}

// Tangents follow +u and w agrees with the UV orientation: on the face u grows to -X (see
// builtin_human_bust.h), and v grows downward, so cross(N, T)·w points up.
TEST(BuiltinHuman, TangentsFollowTheUvParameterisation) {
    const Primitive& p = bust();
    std::size_t checked = 0;
    for (std::size_t i = 0; i < p.positions.size(); ++i) {
        const glm::vec3 q = p.positions[i];
        if (std::abs(q.x) > 0.02f || q.z < 0.07f || q.y < 1.625f || q.y > 1.67f) continue;  // the forehead
        const glm::vec4 t = p.tangents[i];
        EXPECT_LT(t.x, -0.8f) << "vertex " << i;
        EXPECT_GT((glm::cross(p.normals[i], glm::vec3(t)) * t.w).y, 0.5f) << "vertex " << i;
        ++checked;
    }
    EXPECT_GT(checked, 20u);
}

// The skeleton: 7 named joints in a chain root → spine → neck → head → {jaw, eye_L, eye_R};
// inverse bind matrices invert the joints' bind world matrices.
TEST(BuiltinHuman, SkeletonNamesParentsAndInverseBind) {
    const Scene& s = human();
    const char* names[] = {"root", "spine", "neck", "head", "jaw", "eye_L", "eye_R"};
    const char* parents[] = {nullptr, "root", "spine", "neck", "head", "head", "head"};
    ASSERT_EQ(s.skins.size(), 1u);
    const Skin& skin = s.skins[0];
    ASSERT_EQ(skin.joints.size(), 7u);
    ASSERT_EQ(skin.inverseBind.size(), 7u);
    for (int j = 0; j < 7; ++j) {
        const int node = s.findNode(names[j]);
        ASSERT_GE(node, 0) << names[j];
        EXPECT_EQ(skin.joints[static_cast<std::size_t>(j)], node) << names[j];
        const int parent = s.nodes[static_cast<std::size_t>(node)].parent;
        if (parents[j]) {
            EXPECT_EQ(parent, s.findNode(parents[j])) << names[j];
        } else {
            EXPECT_EQ(parent, -1);
        }
        // world(bind) × inverseBind = identity
        glm::mat4 world(1.0f);
        for (int n = node; n >= 0; n = s.nodes[static_cast<std::size_t>(n)].parent)
            world = localMatrix(s.nodes[static_cast<std::size_t>(n)]) * world;
        const glm::mat4 id = world * skin.inverseBind[static_cast<std::size_t>(j)];
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) EXPECT_NEAR(id[c][r], c == r ? 1.0f : 0.0f, 1e-6f) << names[j];
    }
    // The eye joints sit at the eyeball centres, on the character's left (+X) and right.
    const glm::vec3 eyeL = -glm::vec3(skin.inverseBind[5][3]), eyeR = -glm::vec3(skin.inverseBind[6][3]);
    EXPECT_GT(eyeL.x, 0.02f);
    EXPECT_LT(eyeR.x, -0.02f);
    EXPECT_NEAR(eyeL.y, 1.60f, 0.02f);
}

// docs/pipeline.md §2: ≤ 4 joints per vertex, weights ≥ 0 summing to 1 ± 1e-3 (we promise 1e-6).
TEST(BuiltinHuman, SkinWeightsSumToOne) {
    const Scene& s = human();
    for (const Mesh& m : s.meshes) {
        for (const Primitive& p : m.primitives) {
            for (std::size_t i = 0; i < p.weights.size(); ++i) {
                const glm::vec4 w = p.weights[i];
                ASSERT_GE(std::min(std::min(w.x, w.y), std::min(w.z, w.w)), 0.0f) << m.name << " vertex " << i;
                ASSERT_NEAR(double(w.x) + w.y + w.z + w.w, 1.0, 1e-6) << m.name << " vertex " << i;
                for (int k = 0; k < 4; ++k) ASSERT_LT(p.joints[i][k], s.skins[0].joints.size()) << m.name;
            }
        }
    }
    // Every skinned mesh is skinned in full; the background is not skinned.
    for (const char* name : {"bust", "eye_L_mesh", "eye_R_mesh"}) {
        const Node& n = s.nodes[static_cast<std::size_t>(s.findNode(name))];
        EXPECT_EQ(n.skin, 0) << name;
        EXPECT_EQ(s.meshes[static_cast<std::size_t>(n.mesh)].primitives[0].weights.size(),
                  s.meshes[static_cast<std::size_t>(n.mesh)].primitives[0].positions.size()) << name;
    }
    for (const char* name : {"backdrop", "floor", "lamp"}) {
        const Node& n = s.nodes[static_cast<std::size_t>(s.findNode(name))];
        EXPECT_EQ(n.skin, -1) << name;
        EXPECT_TRUE(s.meshes[static_cast<std::size_t>(n.mesh)].primitives[0].joints.empty()) << name;
    }
}

// Weights follow the body: the crown is all head, the shoulders all spine, the chin mostly jaw,
// and each eye is rigid to its own joint.
TEST(BuiltinHuman, WeightsFollowTheBody) {
    const Primitive& p = bust();
    const auto weightOf = [&](std::size_t i, unsigned joint) {
        float w = 0.0f;
        for (int k = 0; k < 4; ++k) if (p.joints[i][k] == joint) w += p.weights[i][k];
        return w;
    };
    std::size_t crown = 0, chin = 0;
    for (std::size_t i = 0; i < p.positions.size(); ++i) {
        if (p.positions[i].y > p.positions[crown].y) crown = i;
        const glm::vec3 q = p.positions[i];
        if (std::abs(q.x) < 0.003f && q.y > 1.49f && q.y < 1.52f && q.z > p.positions[chin].z) chin = i;
    }
    EXPECT_FLOAT_EQ(weightOf(crown, human::kHead), 1.0f);
    EXPECT_GT(weightOf(chin, human::kJaw), 0.6f);
    EXPECT_FLOAT_EQ(weightOf(p.positions.size() - 1, human::kSpine), 1.0f);  // the cut
    const Scene& s = human();
    for (auto [name, joint] : {std::pair{"eye_L_mesh", human::kEyeL}, std::pair{"eye_R_mesh", human::kEyeR}}) {
        const Primitive& e = s.meshes[static_cast<std::size_t>(s.nodes[static_cast<std::size_t>(s.findNode(name))].mesh)].primitives[0];
        for (std::size_t i = 0; i < e.positions.size(); ++i) {
            ASSERT_EQ(e.joints[i].x, static_cast<unsigned>(joint)) << name;
            ASSERT_EQ(e.weights[i].x, 1.0f) << name;
        }
    }
}

// The 52 FACS targets: ARKit names in order, each one moves something by at least 1 mm.
TEST(BuiltinHuman, AllFacsTargetsNamedAndNonEmpty) {
    const Scene& s = human();
    const Mesh& m = s.meshes[static_cast<std::size_t>(s.nodes[static_cast<std::size_t>(s.findNode("bust"))].mesh)];
    ASSERT_EQ(m.targetNames.size(), static_cast<std::size_t>(kFacsCount));
    ASSERT_EQ(m.targetFacs.size(), static_cast<std::size_t>(kFacsCount));
    ASSERT_EQ(m.weights.size(), static_cast<std::size_t>(kFacsCount));
    ASSERT_EQ(m.primitives[0].targets.size(), static_cast<std::size_t>(kFacsCount));
    for (int k = 0; k < kFacsCount; ++k) {
        EXPECT_EQ(m.targetNames[static_cast<std::size_t>(k)], kFacsNames[static_cast<std::size_t>(k)]);
        EXPECT_EQ(m.targetFacs[static_cast<std::size_t>(k)], k);
        EXPECT_EQ(m.weights[static_cast<std::size_t>(k)], 0.0f);
        double maxMove = 0.0;
        for (const glm::vec3& d : m.primitives[0].targets[static_cast<std::size_t>(k)].positions) maxMove = std::max(maxMove, length(d));
        EXPECT_GE(maxMove, 0.001) << kFacsNames[static_cast<std::size_t>(k)];
        EXPECT_LE(maxMove, 0.025) << kFacsNames[static_cast<std::size_t>(k)];
    }
}

// One-sided shapes: a *Left shape moves no vertex with x < 0 (exactly zero delta), a *Right
// shape none with x > 0; and the mirror pair moves the same amount.
TEST(BuiltinHuman, OneSidedTargetsStayOnTheirSide) {
    const Primitive& p = bust();
    for (int k = 0; k < kFacsCount; ++k) {
        const std::string name(kFacsNames[static_cast<std::size_t>(k)]);
        const bool left = name.ends_with("Left"), right = name.ends_with("Right");
        if (!left && !right) continue;
        const std::vector<glm::vec3>& d = p.targets[static_cast<std::size_t>(k)].positions;
        for (std::size_t i = 0; i < d.size(); ++i) {
            const float x = p.positions[i].x;
            if ((left && x < 0.0f) || (right && x > 0.0f)) {
                ASSERT_TRUE(d[i] == glm::vec3(0.0f)) << name << " moves vertex " << i << " at x = " << x;
            }
        }
    }
}

// jawOpen: the lower lip and chin go down; the upper face and the back of the head stay.
TEST(BuiltinHuman, JawOpenMovesTheLowerFaceDown) {
    const Primitive& p = bust();
    const std::vector<glm::vec3>& d = p.targets[static_cast<std::size_t>(facsIndex("jawOpen"))].positions;
    double sumY = 0.0;
    std::size_t below = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
        const glm::vec3 q = p.positions[i];
        if (q.y > 1.56f || q.z < 0.0f) {
            EXPECT_TRUE(d[i] == glm::vec3(0.0f)) << "vertex " << i;
        }
        if (q.y < 1.525f && q.y > 1.48f && q.z > 0.03f && std::abs(q.x) < 0.03f) {
            sumY += d[i].y;
            ++below;
        }
    }
    ASSERT_GT(below, 50u);
    EXPECT_LT(sumY / below, -0.005);
}

// eyeBlinkLeft closes the left (+X) lids: only vertices near the left eye move, forward, by
// more than the 3.5 mm the eyeball sits behind the closed surface.
TEST(BuiltinHuman, EyeBlinkLeftMovesOnlyTheLeftLids) {
    const Primitive& p = bust();
    const std::vector<glm::vec3>& d = p.targets[static_cast<std::size_t>(facsIndex("eyeBlinkLeft"))].positions;
    const glm::vec3 eye(static_cast<float>(human::kEyeX), static_cast<float>(human::kEyeY), static_cast<float>(human::eyeCentreZ()));
    float maxForward = 0.0f;
    for (std::size_t i = 0; i < d.size(); ++i) {
        if (d[i] == glm::vec3(0.0f)) continue;
        const glm::vec3 q = p.positions[i];
        EXPECT_LT(glm::length(glm::vec2(q.x - eye.x, q.y - eye.y)), 0.025f) << "vertex " << i;
        maxForward = std::max(maxForward, d[i].z);
    }
    EXPECT_GT(maxForward, 0.01f);
}

// Eyes: in the sockets (in front of the skull surface but behind the brow), glossy, not skin.
TEST(BuiltinHuman, EyesAreGlossyAndInTheSockets) {
    const Scene& s = human();
    for (const char* name : {"eye_L_mesh", "eye_R_mesh"}) {
        const Node& n = s.nodes[static_cast<std::size_t>(s.findNode(name))];
        const Primitive& e = s.meshes[static_cast<std::size_t>(n.mesh)].primitives[0];
        const Material& mat = s.materials[static_cast<std::size_t>(e.material)];
        EXPECT_FALSE(mat.sss) << name;
        EXPECT_LT(mat.roughnessFactor, 0.3f) << name;
        EXPECT_TRUE(mat.baseColorTexture.valid()) << name;
        glm::vec3 lo(1e9f), hi(-1e9f);
        for (const glm::vec3& q : e.positions) lo = glm::min(lo, q), hi = glm::max(hi, q);
        EXPECT_NEAR(hi.x - lo.x, 0.024f, 1e-4f) << name;
        EXPECT_NEAR((lo.y + hi.y) * 0.5f, 1.603f, 1e-4f) << name;
    }
}

// Materials: skin is sss with albedo, normal and ORM; backdrop and floor are background and
// matte; the lamp's radiance is above the bloom threshold 0.9 (docs/pipeline.md defaults).
TEST(BuiltinHuman, MaterialsAndBackground) {
    const Scene& s = human();
    const Material& skin = s.materials[static_cast<std::size_t>(bust().material)];
    EXPECT_EQ(skin.name, "skin");
    EXPECT_TRUE(skin.sss);
    EXPECT_TRUE(skin.baseColorTexture.valid());
    EXPECT_TRUE(skin.normalTexture.valid());
    EXPECT_TRUE(skin.metallicRoughnessTexture.valid());
    EXPECT_TRUE(skin.occlusionTexture.valid());
    for (const TextureRef* t : {&skin.baseColorTexture, &skin.normalTexture, &skin.metallicRoughnessTexture}) {
        const Texture& tex = s.textures[static_cast<std::size_t>(t->texture)];
        EXPECT_EQ(tex.image.width, 512);
        EXPECT_EQ(tex.image.height, 512);
        EXPECT_EQ(t->sampler.minFilter, Filter::LinearMipmapLinear);
        EXPECT_EQ(t->sampler.wrapS, Wrap::Repeat);
    }
    // ORM: roughness 0.45–0.6 on average, metallic 0, occlusion near 1 with darker creases.
    const Texture& orm = s.textures[static_cast<std::size_t>(skin.metallicRoughnessTexture.texture)];
    double rough = 0.0;
    int minOcc = 255;
    for (const raster::Rgba8& t : orm.image.pixels) {
        rough += t.g / 255.0;
        minOcc = std::min(minOcc, int(t.r));
        ASSERT_EQ(t.b, 0);
    }
    rough /= static_cast<double>(orm.image.pixels.size());
    EXPECT_GT(rough, 0.45);
    EXPECT_LT(rough, 0.6);
    EXPECT_LT(minOcc, 200);
    // The normal map is tangent space: z (blue) dominant everywhere.
    for (const raster::Rgba8& t : s.textures[static_cast<std::size_t>(skin.normalTexture.texture)].image.pixels)
        ASSERT_GT(t.b, 200);

    for (const char* name : {"backdrop", "floor"}) {
        const Node& n = s.nodes[static_cast<std::size_t>(s.findNode(name))];
        EXPECT_TRUE(n.background) << name;
        const Material& mat = s.materials[static_cast<std::size_t>(s.meshes[static_cast<std::size_t>(n.mesh)].primitives[0].material)];
        EXPECT_GE(mat.roughnessFactor, 0.8f) << name;
        EXPECT_FALSE(mat.sss) << name;
    }
    for (const char* name : {"bust", "eye_L_mesh", "eye_R_mesh", "lamp"})
        EXPECT_FALSE(s.nodes[static_cast<std::size_t>(s.findNode(name))].background) << name;
    const Node& lampNode = s.nodes[static_cast<std::size_t>(s.findNode("lamp"))];
    const Material& lamp = s.materials[static_cast<std::size_t>(s.meshes[static_cast<std::size_t>(lampNode.mesh)].primitives[0].material)];
    const glm::vec3 e = lamp.emissiveFactor * lamp.emissiveStrength;
    EXPECT_GT(0.2126f * e.x + 0.7152f * e.y + 0.0722f * e.z, 0.9f * 4.0f);
}

// Lips are redder than the cheeks in the albedo (sampled at the lips' and a cheek's UVs).
TEST(BuiltinHuman, AlbedoLipsAreRedder) {
    const Scene& s = human();
    const Primitive& p = bust();
    const Texture& albedo = s.textures[static_cast<std::size_t>(s.materials[static_cast<std::size_t>(p.material)].baseColorTexture.texture)];
    const auto texel = [&](glm::vec3 target) {
        std::size_t best = 0;
        for (std::size_t i = 0; i < p.positions.size(); ++i)
            if (glm::length(p.positions[i] - target) < glm::length(p.positions[best] - target)) best = i;
        const int x = std::min(511, static_cast<int>(p.uv0[best].x * 512)), y = std::min(511, static_cast<int>(p.uv0[best].y * 512));
        return albedo.image(x, y);
    };
    const raster::Rgba8 lip = texel({0.0f, 1.526f, 0.1f}), cheek = texel({0.05f, 1.57f, 0.08f});
    EXPECT_GT(int(lip.r) - int(lip.g), int(cheek.r) - int(cheek.g) + 20);
}

// The idle clip: ~3 s, head and jaw rotation channels, a 52-weight channel with a blink.
TEST(BuiltinHuman, IdleAnimation) {
    const Scene& s = human();
    const int a = s.findAnimation("idle");
    ASSERT_EQ(a, 0);
    const Animation& anim = s.animations[0];
    EXPECT_NEAR(anim.duration(), 3.0f, 1e-6f);
    bool headRot = false, jawRot = false, weights = false;
    for (const AnimationChannel& c : anim.channels) {
        const AnimationSampler& smp = anim.samplers[static_cast<std::size_t>(c.sampler)];
        const std::size_t per = static_cast<std::size_t>(smp.components) * (smp.interpolation == Interpolation::CubicSpline ? 3 : 1);
        ASSERT_EQ(smp.output.size(), smp.input.size() * per);
        for (std::size_t k = 1; k < smp.input.size(); ++k) ASSERT_GT(smp.input[k], smp.input[k - 1]);
        const std::string& node = s.nodes[static_cast<std::size_t>(c.node)].name;
        if (c.path == AnimPath::Rotation) {
            ASSERT_EQ(smp.components, 4);
            const std::size_t valueOffset = smp.interpolation == Interpolation::CubicSpline ? 4 : 0;
            for (std::size_t k = 0; k < smp.input.size(); ++k) {
                const float* q = &smp.output[k * per + valueOffset];
                EXPECT_NEAR(double(q[0]) * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-6) << node;
            }
            headRot |= node == "head" || node == "neck";
            jawRot |= node == "jaw";
        }
        if (c.path == AnimPath::Weights) {
            EXPECT_EQ(node, "bust");
            ASSERT_EQ(smp.components, kFacsCount);
            // eyeBlinkLeft/Right reach 1 at t = 1.5 s, 0 at both ends.
            for (const char* blink : {"eyeBlinkLeft", "eyeBlinkRight"}) {
                const std::size_t b = static_cast<std::size_t>(facsIndex(blink));
                EXPECT_EQ(smp.output[b], 0.0f);
                EXPECT_EQ(smp.output[(smp.input.size() - 1) * kFacsCount + b], 0.0f);
                float peak = 0.0f, peakTime = 0.0f;
                for (std::size_t k = 0; k < smp.input.size(); ++k)
                    if (smp.output[k * kFacsCount + b] > peak) peak = smp.output[k * kFacsCount + b], peakTime = smp.input[k];
                EXPECT_EQ(peak, 1.0f);
                EXPECT_NEAR(peakTime, 1.5f, 0.2f);
            }
            weights = true;
        }
    }
    EXPECT_TRUE(headRot);
    EXPECT_TRUE(jawRot);
    EXPECT_TRUE(weights);
}

// With ref/pose/pose.h and ref/pose/skinning.h: the idle clip at t = 0 is the bind pose (every palette
// matrix is the identity, the skinned bust equals its bind positions to float rounding), and at
// t = 1.5 s both eyes are closed and the jaw is a little open.
TEST(BuiltinHuman, IdleClipPosesThroughThePipeline) {
    const Scene& s = human();
    PoseDesc desc;
    desc.time = 0.0f;
    const PoseFrame rest = evaluatePose(s, desc, "builtin_human_test");
    ASSERT_EQ(rest.joints.size(), 7u);
    for (const glm::mat4& m : rest.joints)
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) ASSERT_NEAR(m[c][r], c == r ? 1.0f : 0.0f, 1e-6f);
    const PosedScene posed = skinScene(s, rest, MorphOrder::AfterSkinning);
    const Primitive& p = bust();
    for (const PosedMesh& pm : posed.meshes) {
        if (s.nodes[static_cast<std::size_t>(pm.node)].name != "bust") continue;
        for (std::size_t i = 0; i < p.positions.size(); ++i)
            ASSERT_NEAR(glm::length(pm.primitives[0].positions[i] - p.positions[i]), 0.0f, 1e-5f) << "vertex " << i;
    }

    desc.time = 1.5f;
    const PoseFrame blink = evaluatePose(s, desc, "builtin_human_test");
    EXPECT_NEAR(blink.morphWeights[static_cast<std::size_t>(facsIndex("eyeBlinkLeft"))], 1.0f, 1e-6f);
    EXPECT_NEAR(blink.morphWeights[static_cast<std::size_t>(facsIndex("eyeBlinkRight"))], 1.0f, 1e-6f);
    EXPECT_GT(blink.morphWeights[static_cast<std::size_t>(facsIndex("jawOpen"))], 0.05f);
    // The jaw joint rotates the chin down (palette of joint 4 applied to the chin's bind point).
    const glm::vec4 chin(0.0f, 1.51f, 0.07f, 1.0f);
    EXPECT_LT((blink.joints[human::kJaw] * chin).y, chin.y - 0.001f);
}

// Determinism: two builds give the same bits (positions, normals, tangents, a target, texels).
TEST(BuiltinHuman, DeterministicBits) {
    const Scene a = builtinHuman();
    const Primitive& pa = a.meshes[0].primitives[0];
    const Primitive& pb = bust();
    ASSERT_EQ(pa.positions.size(), pb.positions.size());
    EXPECT_EQ(std::memcmp(pa.positions.data(), pb.positions.data(), pa.positions.size() * sizeof(glm::vec3)), 0);
    EXPECT_EQ(std::memcmp(pa.normals.data(), pb.normals.data(), pa.normals.size() * sizeof(glm::vec3)), 0);
    EXPECT_EQ(std::memcmp(pa.tangents.data(), pb.tangents.data(), pa.tangents.size() * sizeof(glm::vec4)), 0);
    EXPECT_EQ(std::memcmp(pa.targets[24].positions.data(), pb.targets[24].positions.data(), pa.positions.size() * sizeof(glm::vec3)), 0);
    for (std::size_t t = 0; t < a.textures.size(); ++t)
        EXPECT_TRUE(a.textures[t].image.pixels == human().textures[t].image.pixels) << a.textures[t].name;
}

// Cheap enough to build for every default render: well under half a second (Release).
TEST(BuiltinHuman, BuildsQuickly) {
    const auto start = std::chrono::steady_clock::now();
    const Scene s = builtinHuman();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    RecordProperty("seconds", std::to_string(seconds));
    EXPECT_LT(seconds, 1.0);  // generous: shared CI machines, debug builds are slower
    EXPECT_FALSE(s.meshes.empty());
}

}  // namespace
}  // namespace ohref::ref
