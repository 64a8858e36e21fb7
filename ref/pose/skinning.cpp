#include "ref/pose/skinning.h"

#include "ref/io/error.h"
#include "raster/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace ohref::ref {

void Aabb::extend(const glm::vec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
}

void Aabb::extend(const Aabb& b) {
    if (b.empty()) return;
    extend(b.min);
    extend(b.max);
}

namespace {

// Fixed chunk of vertices per task: the partition never depends on the thread count. Each
// vertex is computed by itself, so the result does not depend on who runs a chunk either.
constexpr std::size_t kVertexGrain = 2048;

// M·(p, 1) as a column-major shader product, summed column by column in a fixed order.
glm::vec3 transformPoint(const glm::mat4& m, const glm::vec3& p) {
    const glm::vec4 r = ((m[0] * p.x + m[1] * p.y) + m[2] * p.z) + m[3];
    return glm::vec3(r);
}

glm::vec3 transformVector(const glm::mat3& m, const glm::vec3& v) { return (m[0] * v.x + m[1] * v.y) + m[2] * v.z; }

// normalize() that leaves a zero vector as it is instead of producing NaN.
glm::vec3 safeNormalize(const glm::vec3& v) {
    const float len = std::sqrt(glm::dot(v, v));
    return len > 0.0f ? v / len : v;
}

// glTF §3.7.2.1: a primitive without NORMAL is drawn with flat normals, those of the triangles as
// they are drawn. The loader un-indexed it (triangle t is vertices 3t, 3t+1, 3t+2), so each posed
// triangle gets normalize((p1 − p0) × (p2 − p0)) of its skinned, morphed positions on its three
// vertices, the loader's formula (+Z for a zero-area triangle). One writer per vertex.
void flatFaceNormals(PosedPrimitive& out) {
    OHREF_CHECK(out.positions.size() % 3 == 0, "a flat-normal primitive is un-indexed triangles");
    const std::size_t triangles = out.positions.size() / 3;
    ohref::parallelFor(
        tbb::blocked_range<std::size_t>(0, triangles, kVertexGrain / 3),
        [&](const tbb::blocked_range<std::size_t>& range) {
            for (std::size_t t = range.begin(); t != range.end(); ++t) {
                const glm::vec3* p = out.positions.data() + 3 * t;
                const glm::vec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
                const float len = glm::length(n);
                const glm::vec3 unit = len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0, 0, 1);
                out.normals[3 * t] = out.normals[3 * t + 1] = out.normals[3 * t + 2] = unit;
            }
        },
        tbb::simple_partitioner());
}

bool isBackground(const Scene& scene, int node) {
    for (int n = node; n >= 0; n = scene.nodes[n].parent)
        if (scene.nodes[n].background) return true;
    return false;
}

// docs/pipeline.md §5.2 for one primitive. `palette` has the joint matrices the primitive's
// JOINTS_0 index (an unskinned primitive: one matrix, its node's world, with weight 1).
void skinPrimitive(const Primitive& prim, const glm::mat4* palette, const glm::mat3* normalMats,
                   const glm::mat3* tangentMats, bool skinned, const std::vector<ActiveMorph>& active,
                   MorphOrder order, PosedPrimitive& out) {
    struct Morph {
        float weight;
        const MorphTarget* target;
    };
    std::vector<Morph> morphs;
    for (const ActiveMorph& a : active) morphs.push_back({a.weight, &prim.targets[static_cast<std::size_t>(a.target)]});
    const std::size_t n = prim.positions.size();
    out.positions.resize(n);
    out.normals.resize(n);
    out.tangents.resize(n);
    OHREF_CHECK(prim.normals.size() == n, "every primitive has normals (the loader makes flat ones)");
    const bool hasTangents = prim.tangents.size() == n;
    ohref::parallelFor(
        tbb::blocked_range<std::size_t>(0, n, kVertexGrain),
        [&](const tbb::blocked_range<std::size_t>& range) {
            for (std::size_t v = range.begin(); v != range.end(); ++v) {
                glm::vec3 p = prim.positions[v];
                glm::vec3 nrm = prim.normals[v];
                glm::vec4 tan = hasTangents ? prim.tangents[v] : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
                glm::vec3 tan3(tan);
                // glTF's order: morph deltas on the bind pose, then skin.
                if (order == MorphOrder::BeforeSkinning)
                    for (const Morph& m : morphs) {
                        p += m.weight * m.target->positions[v];
                        if (!m.target->normals.empty()) nrm += m.weight * m.target->normals[v];
                        if (!m.target->tangents.empty()) tan3 += m.weight * m.target->tangents[v];
                    }
                glm::uvec4 j(0u);
                glm::vec4 w(1.0f, 0.0f, 0.0f, 0.0f);
                if (skinned) {
                    j = prim.joints[v];
                    w = prim.weights[v];
                }
                // Σᵢ wᵢ·(J[jᵢ]·(p,1)) in the order x, y, z, w of the weights, as the shader sums.
                glm::vec3 ps(0.0f), ns(0.0f), ts(0.0f);
                for (int i = 0; i < (skinned ? 4 : 1); ++i) {
                    ps += w[i] * transformPoint(palette[j[i]], p);
                    ns += w[i] * transformVector(normalMats[j[i]], nrm);
                    ts += w[i] * transformVector(tangentMats[j[i]], tan3);
                }
                // The engine's order: morph deltas added in the posed space.
                if (order == MorphOrder::AfterSkinning)
                    for (const Morph& m : morphs) {
                        ps += m.weight * m.target->positions[v];
                        if (!m.target->normals.empty()) ns += m.weight * m.target->normals[v];
                        if (!m.target->tangents.empty()) ts += m.weight * m.target->tangents[v];
                    }
                out.positions[v] = ps;
                out.normals[v] = safeNormalize(ns);
                out.tangents[v] = glm::vec4(safeNormalize(ts), tan.w);
            }
        },
        tbb::simple_partitioner());
    if (prim.flatNormals) flatFaceNormals(out);
}

}  // namespace

std::vector<ActiveMorph> activeMorphs(const Scene& scene, const PoseFrame& pose, int node, const Primitive& prim) {
    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(scene.nodes[static_cast<std::size_t>(node)].mesh)];
    const int targets = static_cast<int>(std::min(mesh.targetFacs.size(), prim.targets.size()));
    std::array<int, kFacsCount> carrier;
    carrier.fill(-1);
    for (int t = 0; t < targets; ++t)
        if (const int f = mesh.targetFacs[t]; f >= 0 && carrier[f] < 0) carrier[f] = t;
    std::vector<ActiveMorph> active;
    for (int k = 0; k < kFacsCount; ++k)
        if (carrier[k] >= 0 && pose.morphWeights[k] != 0.0f) active.push_back({carrier[k], pose.morphWeights[k]});
    const std::vector<float>* own =
        static_cast<std::size_t>(node) < pose.targetWeights.size() ? &pose.targetWeights[static_cast<std::size_t>(node)] : nullptr;
    if (own && own->size() == mesh.targetFacs.size())
        for (int t = 0; t < targets; ++t)
            if (mesh.targetFacs[t] < 0 && (*own)[t] != 0.0f) active.push_back({t, (*own)[t]});
    return active;
}

glm::vec3 skinPosition(const glm::mat4* palette, const glm::uvec4& joints, const glm::vec4& weights,
                       const glm::vec3& p) {
    glm::vec3 sum(0.0f);
    for (int i = 0; i < 4; ++i) sum += weights[i] * transformPoint(palette[joints[i]], p);
    return sum;
}

std::vector<glm::mat3> normalMatrices(const std::vector<glm::mat4>& palette) {
    std::vector<glm::mat3> out;
    out.reserve(palette.size());
    for (const glm::mat4& m : palette) out.push_back(glm::transpose(glm::inverse(glm::mat3(m))));
    return out;
}

Aabb shadowCasterBounds(const PosedScene& posed) {
    Aabb bounds;
    for (const PosedMesh& m : posed.meshes)
        if (!m.culled) bounds.extend(m.worldBounds);
    return bounds;
}

PosedScene skinScene(const Scene& scene, const PoseFrame& pose, MorphOrder order) {
    OHREF_CHECK(static_cast<int>(pose.joints.size()) == paletteSize(scene), "pose palette matches the scene's skins");
    OHREF_CHECK(pose.nodeWorld.size() == scene.nodes.size(), "pose has a world matrix per node");
    const std::vector<glm::mat3> jointNormal = normalMatrices(pose.joints);
    std::vector<glm::mat3> jointTangent;
    for (const glm::mat4& m : pose.joints) jointTangent.push_back(glm::mat3(m));

    PosedScene posed;
    for (std::size_t n = 0; n < scene.nodes.size(); ++n) {
        const Node& node = scene.nodes[n];
        if (node.mesh < 0) continue;
        const Mesh& mesh = scene.meshes[node.mesh];
        PosedMesh pm;
        pm.node = static_cast<int>(n);
        pm.mesh = node.mesh;
        pm.background = isBackground(scene, pm.node);
        pm.lodGroup = node.lodGroup;
        const glm::mat4 nodeWorld = pose.nodeWorld[n];
        const glm::mat3 nodeNormal = glm::transpose(glm::inverse(glm::mat3(nodeWorld)));
        const glm::mat3 nodeTangent(nodeWorld);
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const Primitive& prim = mesh.primitives[p];
            // glTF: a skinned mesh's node transform is ignored; the palette is already in world space.
            const bool skinned = node.skin >= 0 && prim.joints.size() == prim.positions.size() &&
                                 prim.weights.size() == prim.positions.size();
            const int offset = skinned ? paletteOffset(scene, node.skin) : 0;
            PosedPrimitive out;
            out.mesh = node.mesh;
            out.primitive = static_cast<int>(p);
            out.node = pm.node;
            skinPrimitive(prim, skinned ? pose.joints.data() + offset : &nodeWorld,
                          skinned ? jointNormal.data() + offset : &nodeNormal,
                          skinned ? jointTangent.data() + offset : &nodeTangent, skinned,
                          activeMorphs(scene, pose, pm.node, prim),
                          // Without a skin there is no skinned space to add deltas in: an unskinned
                          // mesh is morphed in its own space, then placed (docs/pose.md).
                          skinned ? order : MorphOrder::BeforeSkinning, out);
            for (const glm::vec3& v : out.positions) pm.worldBounds.extend(v);
            pm.primitives.push_back(std::move(out));
        }
        posed.meshes.push_back(std::move(pm));
    }
    return posed;
}

}  // namespace ohref::ref
