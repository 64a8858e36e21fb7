// ref/scene/builtin/builtin_human.cpp: builtin:human, assembled from the bust (ref/scene/builtin/builtin_human_bust.h) and
// the textures (ref/scene/builtin/builtin_human_textures.h), plus the eyes, skeleton, materials, background
// and the "idle" clip.
//
// Layout (metres, +Y up, the character faces +Z, its left is +X):
//   nodes 0..6   root → spine → neck → head → {jaw, eye_L, eye_R}: the skeleton, translations
//                only (identity rotations), so each inverse bind matrix is a translation;
//   node 7       "bust"        mesh 0, skin 0 (identity transform, as glTF skinned meshes);
//   nodes 8, 9   "eye_L_mesh", "eye_R_mesh": meshes 1, 2, skin 0, rigid to eye_L / eye_R;
//   nodes 10, 11 "backdrop" (wall at z = -0.6, x ±1.2, y 1.25–2.3), "floor" (y = 1.25, the bust's cut,
//                z -0.6–0.9: it reaches past the camera, so the near plane clips it):
//                background, unskinned;
//   node 12      "lamp": a 5 cm emissive panel behind the head, up and to the character's left.
// Materials: 0 skin (sss), 1 eye, 2 backdrop, 3 lamp. Textures: 0 skin albedo, 1 skin normal,
// 2 skin ORM, 3 eye albedo.
#include "ref/scene/builtin/builtin_human.h"

#include "ref/scene/builtin/builtin_human_bust.h"
#include "ref/scene/builtin/builtin_human_textures.h"
#include "ref/scene/builtin/det_math.h"
#include "ref/scene/facs.h"

#include <glm/gtc/matrix_transform.hpp>

#include <string>

namespace ohref::ref {
namespace {

using namespace human;

constexpr int kEyeRings = 24;     // front pole to back pole
constexpr int kEyeSegments = 32;  // around
constexpr int kEyeLMeshNode = 8, kEyeRMeshNode = 9, kBustNode = 7;

// A UV sphere whose polar axis is +Z (the gaze): v = polar angle from the front / π, so the
// eye texture's iris is a band of rows. Rigid (weight 1) to `joint`.
Primitive eyeball(const glm::dvec3& centre, int joint) {
    Primitive prim;
    for (int i = 0; i <= kEyeRings; ++i) {
        double sa, ca;
        det::sinCos(det::kPi * i / kEyeRings, sa, ca);
        for (int j = 0; j <= kEyeSegments; ++j) {
            double sb, cb;
            det::sinCos(det::kTwoPi * (j % kEyeSegments) / kEyeSegments, sb, cb);
            const glm::dvec3 dir(sa * cb, sa * sb, ca);
            prim.positions.push_back(glm::vec3(centre + kEyeRadius * dir));
            prim.normals.push_back(glm::vec3(dir));
            prim.uv0.emplace_back(static_cast<float>(double(j) / kEyeSegments), static_cast<float>(double(i) / kEyeRings));
            prim.joints.emplace_back(static_cast<unsigned>(joint), 0u, 0u, 0u);
            prim.weights.emplace_back(1.0f, 0.0f, 0.0f, 0.0f);
        }
    }
    // (i, j) → (i+1, j) → (i+1, j+1) is counter-clockwise seen from outside; skip the
    // degenerate triangle of each pole quad.
    constexpr std::uint32_t kStride = kEyeSegments + 1;
    for (std::uint32_t i = 0; i < kEyeRings; ++i) {
        for (std::uint32_t j = 0; j < kEyeSegments; ++j) {
            const std::uint32_t v00 = i * kStride + j, v01 = v00 + 1, v10 = v00 + kStride, v11 = v10 + 1;
            if (i + 1 < kEyeRings) prim.indices.insert(prim.indices.end(), {v00, v10, v11});
            if (i > 0) prim.indices.insert(prim.indices.end(), {v00, v11, v01});
        }
    }
    prim.tangents = computeTangents(prim.positions, prim.normals, prim.uv0, prim.indices);
    prim.material = 1;
    return prim;
}

// A flat n×n grid from `origin` along `edgeU` (u 0→1) and `edgeV` (v 0→1), facing `normal`.
Primitive panel(const glm::vec3& origin, const glm::vec3& edgeU, const glm::vec3& edgeV, const glm::vec3& normal, int n,
                int material) {
    Primitive prim;
    for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
            const float a = static_cast<float>(j) / n, b = static_cast<float>(i) / n;
            prim.positions.push_back(origin + edgeU * a + edgeV * b);
            prim.normals.push_back(normal);
            prim.uv0.emplace_back(a, b);
        }
    }
    const bool flip = glm::dot(glm::cross(edgeU, edgeV), normal) < 0.0f;
    const std::uint32_t stride = static_cast<std::uint32_t>(n) + 1;
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(n); ++i) {
        for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(n); ++j) {
            const std::uint32_t v00 = i * stride + j, v01 = v00 + 1, v10 = v00 + stride, v11 = v10 + 1;
            if (flip) prim.indices.insert(prim.indices.end(), {v00, v11, v01, v00, v10, v11});
            else prim.indices.insert(prim.indices.end(), {v00, v01, v11, v00, v11, v10});
        }
    }
    prim.tangents = computeTangents(prim.positions, prim.normals, prim.uv0, prim.indices);
    prim.material = material;
    return prim;
}

Node makeNode(const std::string& name, int parent, glm::vec3 translation, int mesh = -1, int skin = -1) {
    Node n;
    n.name = name;
    n.parent = parent;
    n.translation = translation;
    n.mesh = mesh;
    n.skin = skin;
    return n;
}

// The skeleton (nodes 0..6) and skin 0 with inverse bind = inverse of each joint's world
// translation (world = the sum of the local translations down the chain, in float).
void buildSkeleton(Scene& scene) {
    const glm::vec3 spineW(0.0f, 1.30f, -0.02f), neckW(0.0f, 1.45f, -0.015f), headW(0.0f, 1.55f, -0.015f);
    const glm::vec3 jawW(0.0f, 1.572f, -0.005f);
    const float ez = static_cast<float>(eyeCentreZ()), ex = static_cast<float>(kEyeX), ey = static_cast<float>(kEyeY);
    scene.nodes.push_back(makeNode("root", -1, glm::vec3(0.0f)));
    scene.nodes.push_back(makeNode("spine", kRoot, spineW));
    scene.nodes.push_back(makeNode("neck", kSpine, neckW - spineW));
    scene.nodes.push_back(makeNode("head", kNeck, headW - neckW));
    scene.nodes.push_back(makeNode("jaw", kHead, jawW - headW));
    scene.nodes.push_back(makeNode("eye_L", kHead, glm::vec3(ex, ey, ez) - headW));
    scene.nodes.push_back(makeNode("eye_R", kHead, glm::vec3(-ex, ey, ez) - headW));
    scene.nodes[kRoot].children = {kSpine};
    scene.nodes[kSpine].children = {kNeck};
    scene.nodes[kNeck].children = {kHead};
    scene.nodes[kHead].children = {kJaw, kEyeL, kEyeR};

    Skin skin;
    skin.name = "skeleton";
    skin.skeleton = kRoot;
    for (int j = 0; j < kJointCount; ++j) {
        glm::vec3 world(0.0f);
        for (int n = j; n >= 0; n = scene.nodes[static_cast<std::size_t>(n)].parent) world += scene.nodes[static_cast<std::size_t>(n)].translation;
        skin.joints.push_back(j);
        skin.inverseBind.push_back(glm::translate(glm::mat4(1.0f), -world));
    }
    scene.skins.push_back(std::move(skin));
}

void buildMaterials(Scene& scene) {
    SkinTextures skinTex = buildSkinTextures();
    scene.textures.push_back(std::move(skinTex.albedo));
    scene.textures.push_back(std::move(skinTex.normal));
    scene.textures.push_back(std::move(skinTex.orm));
    scene.textures.push_back(buildEyeTexture());

    Material skin;
    skin.name = "skin";
    skin.metallicFactor = 1.0f;   // × ORM.B = 0
    skin.roughnessFactor = 1.0f;  // × ORM.G ≈ 0.5
    skin.baseColorTexture.texture = 0;
    skin.normalTexture.texture = 1;
    skin.metallicRoughnessTexture.texture = 2;
    skin.occlusionTexture.texture = 2;
    skin.sss = true;

    Material eye;
    eye.name = "eye";
    eye.metallicFactor = 0.0f;
    eye.roughnessFactor = 0.1f;
    eye.baseColorTexture.texture = 3;

    Material backdrop;
    backdrop.name = "backdrop";
    backdrop.baseColorFactor = glm::vec4(0.18f, 0.18f, 0.18f, 1.0f);
    backdrop.metallicFactor = 0.0f;
    backdrop.roughnessFactor = 0.9f;

    // Radiance (1, 0.9, 0.7)·8: Rec.709 luminance ≈ 7.3, far above the bloom threshold 0.9.
    Material lamp;
    lamp.name = "lamp";
    lamp.baseColorFactor = glm::vec4(0.05f, 0.05f, 0.05f, 1.0f);
    lamp.metallicFactor = 0.0f;
    lamp.roughnessFactor = 0.5f;
    lamp.emissiveFactor = glm::vec3(1.0f, 0.9f, 0.7f);
    lamp.emissiveStrength = 8.0f;

    scene.materials = {skin, eye, backdrop, lamp};
}

void buildMeshes(Scene& scene) {
    Mesh bust;
    bust.name = "bust";
    bust.primitives.push_back(buildBust());
    bust.primitives[0].material = 0;
    for (int k = 0; k < kFacsCount; ++k) {
        bust.targetNames.emplace_back(kFacsNames[static_cast<std::size_t>(k)]);
        bust.targetFacs.push_back(k);
    }
    bust.weights.assign(kFacsCount, 0.0f);

    const double ez = eyeCentreZ();
    Mesh eyeL{"eye_L", {eyeball({kEyeX, kEyeY, ez}, kEyeL)}, {}, {}, {}};
    Mesh eyeR{"eye_R", {eyeball({-kEyeX, kEyeY, ez}, kEyeR)}, {}, {}, {}};
    // Wide enough for a 16:9 frame from the default camera (±0.64 m at the wall) with margin, and
    // no larger: the shadow map is fitted to the bounding sphere of everything (docs/pipeline.md §5.3).
    Mesh backdrop{"backdrop", {panel({-1.2f, 2.3f, -0.6f}, {2.4f, 0.0f, 0.0f}, {0.0f, -1.05f, 0.0f}, {0.0f, 0.0f, 1.0f}, 8, 2)}, {}, {}, {}};
    Mesh floor{"floor", {panel({-1.2f, 1.25f, -0.6f}, {2.4f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.5f}, {0.0f, 1.0f, 0.0f}, 8, 2)}, {}, {}, {}};
    Mesh lamp{"lamp", {panel({-0.025f, 0.025f, 0.0f}, {0.05f, 0.0f, 0.0f}, {0.0f, -0.05f, 0.0f}, {0.0f, 0.0f, 1.0f}, 1, 3)}, {}, {}, {}};
    scene.meshes = {std::move(bust), std::move(eyeL), std::move(eyeR), std::move(backdrop), std::move(floor), std::move(lamp)};

    scene.nodes.push_back(makeNode("bust", -1, glm::vec3(0.0f), 0, 0));
    scene.nodes.push_back(makeNode("eye_L_mesh", -1, glm::vec3(0.0f), 1, 0));
    scene.nodes.push_back(makeNode("eye_R_mesh", -1, glm::vec3(0.0f), 2, 0));
    Node back = makeNode("backdrop", -1, glm::vec3(0.0f), 3);
    back.background = true;
    Node flr = makeNode("floor", -1, glm::vec3(0.0f), 4);
    flr.background = true;
    scene.nodes.push_back(back);
    scene.nodes.push_back(flr);
    scene.nodes.push_back(makeNode("lamp", -1, glm::vec3(0.17f, 1.72f, -0.45f), 5));
    scene.roots = {kRoot, kBustNode, kEyeLMeshNode, kEyeRMeshNode, 10, 11, 12};
}

// glTF quaternion (x, y, z, w) of yaw about +Y then pitch about +X: q = q_yaw · q_pitch.
void pushYawPitch(std::vector<float>& out, double yawDeg, double pitchDeg) {
    double sy, cy, sp, cp;
    det::sinCos(yawDeg * det::kPi / 360.0, sy, cy);
    det::sinCos(pitchDeg * det::kPi / 360.0, sp, cp);
    out.insert(out.end(), {static_cast<float>(cy * sp), static_cast<float>(cp * sy), static_cast<float>(-sy * sp),
                           static_cast<float>(cy * cp)});
}

// "idle", 3 s: a head turn (LINEAR), a jaw that opens a little and closes (CUBICSPLINE with flat
// tangents), and morph weights (LINEAR): a blink of both eyes around 1.5 s, some jawOpen with
// the jaw, a faint smile.
Animation buildIdle() {
    Animation anim;
    anim.name = "idle";

    AnimationSampler head;
    head.input = {0.0f, 0.75f, 1.5f, 2.25f, 3.0f};
    head.components = 4;
    const double yaw[] = {0.0, 8.0, 0.0, -6.0, 0.0}, pitch[] = {0.0, 2.0, -1.0, 1.0, 0.0};
    for (int k = 0; k < 5; ++k) pushYawPitch(head.output, yaw[k], pitch[k]);

    AnimationSampler jaw;
    jaw.input = {0.0f, 1.0f, 2.0f, 3.0f};
    jaw.components = 4;
    jaw.interpolation = Interpolation::CubicSpline;
    const double open[] = {0.0, 5.0, 1.5, 0.0};  // degrees about +X: the chin goes down and back
    for (int k = 0; k < 4; ++k) {
        jaw.output.insert(jaw.output.end(), {0.0f, 0.0f, 0.0f, 0.0f});  // in-tangent
        pushYawPitch(jaw.output, 0.0, open[k]);
        jaw.output.insert(jaw.output.end(), {0.0f, 0.0f, 0.0f, 0.0f});  // out-tangent
    }

    AnimationSampler weights;
    weights.input = {0.0f, 1.0f, 1.35f, 1.5f, 1.65f, 2.0f, 3.0f};
    weights.components = kFacsCount;
    const float blink[] = {0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f};
    const float jawOpen[] = {0.0f, 0.2f, 0.15f, 0.12f, 0.1f, 0.05f, 0.0f};
    const float smile[] = {0.0f, 0.0f, 0.05f, 0.1f, 0.15f, 0.3f, 0.0f};
    const int iBlinkL = facsIndex("eyeBlinkLeft"), iBlinkR = facsIndex("eyeBlinkRight"), iJaw = facsIndex("jawOpen");
    const int iSmileL = facsIndex("mouthSmileLeft"), iSmileR = facsIndex("mouthSmileRight");
    for (int k = 0; k < 7; ++k) {
        std::vector<float> w(kFacsCount, 0.0f);
        w[static_cast<std::size_t>(iBlinkL)] = w[static_cast<std::size_t>(iBlinkR)] = blink[k];
        w[static_cast<std::size_t>(iJaw)] = jawOpen[k];
        w[static_cast<std::size_t>(iSmileL)] = w[static_cast<std::size_t>(iSmileR)] = smile[k];
        weights.output.insert(weights.output.end(), w.begin(), w.end());
    }

    anim.samplers = {head, jaw, weights};
    anim.channels = {{0, kHead, AnimPath::Rotation}, {1, kJaw, AnimPath::Rotation}, {2, kBustNode, AnimPath::Weights}};
    return anim;
}

}  // namespace

Scene builtinHuman() {
    Scene scene;
    scene.source = "builtin:human";
    buildSkeleton(scene);
    buildMaterials(scene);
    buildMeshes(scene);
    scene.animations.push_back(buildIdle());
    return scene;
}

}  // namespace ohref::ref
