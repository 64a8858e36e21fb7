// ref/scene/gltf_loader.h: glTF 2.0 (.gltf, .glb) into a validated Scene, through tinygltf.
//
// Decodes EXT_meshopt_compression bufferViews first (ref/scene/gltf_meshopt.h), then reads the
// node hierarchy, every mesh primitive (indexed or not; triangles, strips and fans as
// triangle lists; points and lines skipped with a warning), skins, morph targets (POSITION,
// NORMAL, TANGENT deltas) with `mesh.extras.targetNames` matched to FACS (ref/scene/facs.h), metallic-
// roughness materials with `extras.sss`, every PNG/JPEG image decoded to RGBA8, samplers,
// KHR_materials_emissive_strength, node `extras.background`, and animations. Accessors go
// through ref/scene/gltf_accessor.h (bounds-checked, sparse applied, normalized integers decoded);
// meshes through ref/scene/gltf_mesh.h, images and materials through ref/scene/gltf_material.h.
// glTF's rules hold: a skinned mesh's node transform is ignored (skinning.h), a primitive
// without normals gets flat normals (un-indexed), one without tangents gets tangents generated
// from UV0 (ref/scene/tangents.h). docs/scene.md has the details.
//
// Bad input throws InputError "<file>: <place>: <problem>": a missing or truncated file,
// malformed JSON, an `extensionsRequired` entry ohref does not support (all of them named, and
// checked before any buffer or image is read), an accessor out of its buffer, an index out of
// range (vertex, mesh, material, texture, node, skin, ...), joint indices beyond the skin,
// non-finite positions, a texture that does not decode, a node hierarchy cycle. Non-fatal
// findings (weights that do not sum to 1 ± 1e-3, with count and first vertex; morph targets
// without a FACS name; unsupported optional extensions) are returned as warnings. The one repair
// glTF asks of a client is made: such weights are normalised (w / sum), unless
// GltfLoadOptions::normalizeWeights is false (the job's `skinning.normalizeWeights`).
#pragma once

#include "ref/scene/scene.h"

#include <string>
#include <vector>

namespace ohref::ref {

struct LoadResult {
    Scene scene;
    std::vector<std::string> warnings;  // each already prefixed with the file name
};

// The glTF extensions ohref implements (and so accepts in extensionsRequired):
// EXT_meshopt_compression (ref/scene/gltf_meshopt.h), KHR_materials_emissive_strength,
// KHR_mesh_quantization, KHR_texture_basisu (the texture's source read; its KTX2 image decoded
// when it holds BC7/BC5 blocks, else loaded without texels: Texture::undecodable) and
// KHR_texture_transform.
const std::vector<std::string>& supportedGltfExtensions();

// A vertex whose WEIGHTS_0 sum is further than this from 1 is "not normalised" (docs/scene.md).
inline constexpr float kWeightSumTolerance = 1e-3f;

struct GltfLoadOptions {
    // glTF 2.0 §3.7.3.3: weights must sum to one. true: vertices off by more than
    // kWeightSumTolerance are divided by their sum; false: kept as given (both warn).
    bool normalizeWeights = true;
};

LoadResult loadGltf(const std::string& path, const GltfLoadOptions& options = {});

}  // namespace ohref::ref
