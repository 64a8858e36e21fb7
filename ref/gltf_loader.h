// ref/gltf_loader.h: glTF 2.0 (.gltf, .glb) into a validated Scene, through tinygltf.
//
// Reads the node hierarchy, every mesh primitive (indexed or not; triangles, strips and fans as
// triangle lists), skins, morph targets (POSITION, NORMAL, TANGENT deltas) with
// `mesh.extras.targetNames` matched to FACS (ref/facs.h), metallic-roughness materials with
// `extras.sss`, their PNG/JPEG textures and samplers, KHR_materials_emissive_strength, node
// `extras.background`, and animations. Sparse and normalized-integer accessors are decoded.
// glTF's rules hold: a skinned mesh's node transform is ignored (skinning.h), a primitive
// without normals gets flat normals, one without tangents gets tangents generated from UV0.
//
// Bad input throws InputError naming the file and the problem: a missing or truncated file,
// malformed JSON, an accessor out of its buffer, joint indices beyond the skin, non-finite
// positions, a texture that does not decode, an `extensionsRequired` entry ohref does not
// support. Non-fatal findings (weights that do not sum to 1 ± 1e-3, with count and first vertex;
// morph targets without a FACS name) are returned as warnings, never silently repaired.
#pragma once

#include "ref/scene.h"

#include <string>
#include <vector>

namespace ohref::ref {

struct LoadResult {
    Scene scene;
    std::vector<std::string> warnings;  // each already prefixed with the file name
};

// The glTF extensions ohref understands (and so accepts in extensionsRequired).
const std::vector<std::string>& supportedGltfExtensions();

LoadResult loadGltf(const std::string& path);

}  // namespace ohref::ref
