// ref/scene/gltf_export.h: a Scene written back as a binary glTF (.glb), and a bitwise Scene compare.
//
// `export-scene` uses it so a GPU backend can load the very scene ohref renders. Everything the
// loader reads is written: nodes (TRS, or the matrix when the node has one), meshes with float32
// POSITION (with min/max)/NORMAL/TANGENT/TEXCOORD_0, TEXCOORD_1 and COLOR_0 when present,
// JOINTS_0 (unsigned short; joint 0 in every slot whose weight is 0)/WEIGHTS_0 (float32),
// UNSIGNED_INT indices, morph targets (float32
// POSITION/NORMAL/TANGENT deltas), `mesh.weights`, `mesh.extras.targetNames`, materials with
// their factors and `extras.sss`, KHR_materials_emissive_strength when the strength is not 1,
// node `extras.background`, skins with inverseBindMatrices, textures as PNG files (RGBA8,
// lossless) in bufferViews of the BIN chunk with explicit samplers, and animations (float32
// input/output). Every POSITION accessor, morph targets' included, has min/max; the file is
// clean under the Khronos glTF-Validator (tools/gltf-validate, run by CI). Only the default
// scene (`Scene::roots`) is written. Loading the written file back with loadGltf gives the same
// Scene bit for bit as sameGeometry() counts it (tested). Written atomically: a failed export
// leaves no partial file. Names of textures are kept where tinygltf lets them be.
#pragma once

#include "ref/scene/scene.h"

#include <string>

namespace ohref::ref {

struct GlbExportOptions {
    // Textures as KTX2 instead of PNG, by the slot that uses them (ref/scene/texture_file.h
    // compressSceneTextures): base colour and emissive BC7_SRGB, metallic-roughness and occlusion
    // BC7_UNORM, normal maps BC5_UNORM, each with its full mip chain; a texture in slots of two
    // formats becomes two images, and a texture no material uses stays PNG. The KTX2 images are
    // referenced through KHR_texture_basisu's `source` (in extensionsUsed, not
    // extensionsRequired; texture.source is left out), which ohref's loader reads (docs/scene.md
    // "KTX2 textures"). Loading the file gives the Scene compressSceneTextures makes, bit for bit
    // as sameGeometry counts it (tested).
    bool ktx2 = false;
};

// Throws InputError "<path>: cannot write: ..." when the file cannot be written, or when the
// Scene cannot be expressed (a joint index above 65535).
void exportGlb(const Scene& scene, const std::string& path, const GlbExportOptions& options = {});

// True when `a` and `b` agree bit for bit on: the node tree (parents, children, TRS or matrix,
// mesh, skin, background) and roots; every mesh's primitives (positions, normals, tangents,
// uv0, uv1, colors, weights, joints where the weight is not 0 (skinning reads no other),
// indices, material, morph deltas), target names, default
// weights and FACS map; skins (joints, inverse binds, skeleton); materials (all factors, texture
// slots with samplers, alpha, flags); texture pixels and sizes; animations (keys, values,
// components, interpolation, channels). Names of nodes, meshes and animations are compared too.
// Otherwise false, with `*firstDifference` (when not null) saying where, e.g.
// "mesh 0 primitive 0: normals: element 5 differs".
bool sameGeometry(const Scene& a, const Scene& b, std::string* firstDifference);

}  // namespace ohref::ref
