// tests/support/test_scene_util.h: tiny hand-made scenes for the unit tests of ref/ (test-only, header-only).
#pragma once

#include "ref/scene/facs.h"
#include "ref/scene/scene.h"

#include <string>
#include <vector>

namespace ohref::ref::testing {

// One triangle in the z = 0 plane around `centre`, normal +Z, tangent +X.
inline Primitive triangle(const glm::vec3& centre = glm::vec3(0.0f), float size = 0.1f) {
    Primitive p;
    p.positions = {centre + glm::vec3(-size, -size, 0.0f), centre + glm::vec3(size, -size, 0.0f),
                   centre + glm::vec3(0.0f, size, 0.0f)};
    p.normals.assign(3, glm::vec3(0.0f, 0.0f, 1.0f));
    p.tangents.assign(3, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    p.uv0 = {{0.0f, 1.0f}, {1.0f, 1.0f}, {0.5f, 0.0f}};
    p.indices = {0, 1, 2};
    return p;
}

inline int addNode(Scene& scene, const std::string& name, int parent = -1) {
    Node node;
    node.name = name;
    node.parent = parent;
    scene.nodes.push_back(node);
    const int index = static_cast<int>(scene.nodes.size()) - 1;
    if (parent >= 0) scene.nodes[parent].children.push_back(index);
    else scene.roots.push_back(index);
    return index;
}

// A node `name` instancing a one-primitive mesh.
inline int addMeshNode(Scene& scene, const std::string& name, const Primitive& prim, int parent = -1) {
    Mesh mesh;
    mesh.name = name;
    mesh.primitives.push_back(prim);
    scene.meshes.push_back(mesh);
    const int node = addNode(scene, name, parent);
    scene.nodes[node].mesh = static_cast<int>(scene.meshes.size()) - 1;
    return node;
}

// Gives mesh `mesh` one morph target per (FACS name, per-vertex position delta).
inline void addTarget(Scene& scene, int mesh, const std::string& facsName, const std::vector<glm::vec3>& deltas) {
    Mesh& m = scene.meshes[mesh];
    MorphTarget t;
    t.positions = deltas;
    m.primitives[0].targets.push_back(t);
    m.targetNames.push_back(facsName);
    m.targetFacs.push_back(facsIndex(facsName));
    m.weights.push_back(0.0f);
}

}  // namespace ohref::ref::testing
