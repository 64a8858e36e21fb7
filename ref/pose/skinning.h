// ref/pose/skinning.h: skinning and morphs, docs/pipeline.md §5.2 (docs/algorithms.md §8.1).
//
// For each vertex, as the engine's vertex shader does: p' = Σᵢ wᵢ·(J[jᵢ]·(p,1)), summed in the
// order x, y, z, w of the weights; normals by the inverse-transpose of each joint's upper 3×3 and
// tangents by the upper 3×3, weighted and summed the same way, then renormalised (tangent w
// kept). Morph deltas are added in the posed space after skinning (the engine's order, the
// default) or to the bind pose before it (glTF's order, MorphOrder::BeforeSkinning). Weights are
// as the loader gives them (normalised unless the job says not to). A primitive with flat normals
// (no NORMAL in the file) gets each posed triangle's face normal on its three vertices. An
// unskinned mesh is skinned by one joint, its node's world matrix, with weight 1, and always
// morphed in its own space first (there is no skinned space to add deltas in).
// Does not cull (ref/pose/cull.h) and does not project.
#pragma once

#include "ref/scene/job.h"
#include "ref/pose/pose.h"
#include "ref/scene/scene.h"

#include <glm/glm.hpp>

#include <vector>

namespace ohref::ref {

// One primitive after skinning and morphs, in world space.
struct PosedPrimitive {
    int mesh = -1;
    int primitive = -1;
    int node = -1;  // the node that instances the mesh
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec4> tangents;
};

// An axis-aligned box; empty when min > max.
struct Aabb {
    glm::vec3 min{1e30f};
    glm::vec3 max{-1e30f};
    void extend(const glm::vec3& p);
    void extend(const Aabb& b);
    bool empty() const { return min.x > max.x; }
};

// One mesh instance (a node with a mesh) after posing: its primitives and its world AABB.
struct PosedMesh {
    int node = -1;
    int mesh = -1;
    std::vector<PosedPrimitive> primitives;
    Aabb worldBounds;
    bool background = false;  // the node or an ancestor has extras.background
    bool culled = false;      // set by ref/pose/cull.h
    int character = 0;        // the job's character it belongs to (ref/pose/cpu_phase.h)
    int lodGroup = -1;        // Node::lodGroup: culled with the other meshes of its LOD group
};

// The whole posed scene: one PosedMesh per mesh node, in node order.
struct PosedScene {
    std::vector<PosedMesh> meshes;
};

// The weighted sum of joint transforms for one vertex, as the shader computes it.
glm::vec3 skinPosition(const glm::mat4* palette, const glm::uvec4& joints, const glm::vec4& weights,
                       const glm::vec3& p);
// The normal matrices (inverse-transpose of each joint's upper 3×3), precomputed per palette.
std::vector<glm::mat3> normalMatrices(const std::vector<glm::mat4>& palette);

// The union of the world AABBs of the meshes the CPU phase did not cull: what the shadow map is
// fitted to (docs/pipeline.md §5.3). Empty when every mesh is culled.
Aabb shadowCasterBounds(const PosedScene& posed);

// One morph target of a primitive with the weight it is added with.
struct ActiveMorph {
    int target = -1;
    float weight = 0.0f;
};

// The morph targets that move primitive `prim` of node `node`, in the order their deltas are
// added: the FACS weights k = 0…51, each on the target that carries it, then the targets that
// carry no FACS weight in file order with their PoseFrame::targetWeights (none when the pose has
// no entry for the node). Zero weights are skipped (they add +0). A GPU backend adds them in the
// same order.
std::vector<ActiveMorph> activeMorphs(const Scene& scene, const PoseFrame& pose, int node, const Primitive& prim);

// Skins and morphs every mesh node of `scene` with `pose`, in world space.
PosedScene skinScene(const Scene& scene, const PoseFrame& pose, MorphOrder order);

}  // namespace ohref::ref
