// ref/scene/gltf_mesh.h: one glTF mesh into ohref's triangle-list Mesh (part of ref/scene/gltf_loader.h).
//
// Reads every primitive's attributes through ref/scene/gltf_accessor.h, converts strips and fans to
// lists, skips points and lines (with a warning), checks indices against the vertex count and
// positions for finiteness, gives primitives without NORMAL flat normals (un-indexed: three
// vertices per triangle, each with the face normal) and those without TANGENT generated
// tangents (ref/scene/tangents.h), and maps morph target names to FACS (docs/pipeline.md §2).
// Weights not summing to 1 ± 1e-3 are normalised (unless options say not to), with one warning
// per primitive. Joint indices are checked against
// the skin by the loader, which knows which nodes use the mesh: `jointsAccessors` tells it
// which accessor held each primitive's JOINTS_0 (-1 when none).
#pragma once

#include "ref/scene/gltf_loader.h"
#include "ref/scene/scene.h"

#include <tiny_gltf.h>

#include <string>
#include <vector>

namespace ohref::ref::gltf {

struct ConvertedMesh {
    Mesh mesh;
    std::vector<int> jointsAccessors;  // per primitive of `mesh`
};

ConvertedMesh convertMesh(const tinygltf::Model& model, int meshIndex, const std::string& file,
                          const GltfLoadOptions& options, std::vector<std::string>& warnings);

}  // namespace ohref::ref::gltf
