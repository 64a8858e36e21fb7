// ref/gltf_export.h: a Scene written back as a binary glTF (.glb).
//
// `export-scene` uses it so a GPU backend can load the very scene ohref renders. Everything the
// loader reads is written: nodes, meshes with float32 POSITION/NORMAL/TANGENT/TEXCOORD_0/
// JOINTS_0 (unsigned short)/WEIGHTS_0 and morph targets, `mesh.extras.targetNames`,
// `material.extras.sss`, node `extras.background`, skins, textures as PNG (lossless), samplers
// and animations. Loading the written file back gives the same geometry bit for bit (tested).
// Written atomically: a failed export leaves no partial file.
#pragma once

#include "ref/scene.h"

#include <string>

namespace ohref::ref {

// Throws InputError when the file cannot be written.
void exportGlb(const Scene& scene, const std::string& path);

}  // namespace ohref::ref
