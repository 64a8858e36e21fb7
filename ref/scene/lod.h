// ref/scene/lod.h: choosing a character's level of detail (glTF MSFT_lod, docs/scene.md "LOD groups").
//
// A node with MSFT_lod is an LOD group: level 0 is the node and its subtree, level k the node
// `lodLevels[k - 1]` and its subtree, which stands in the group node's place (its parent, or
// the scene's roots). selectLod turns a loaded Scene into the scene of one level: the levels not
// drawn lose their meshes (their nodes stay, so joints and animations keep their indices), the
// drawn level node is put in the group node's place, and every mesh node of the drawn level is
// marked with the group (Node::lodGroup) so that the CPU phase culls the group as one box
// (ref/pose/cull.h). A level past the group's last draws the last. After it the Scene is an
// ordinary one: the passes, the export and the GPU backends draw it as they draw any scene.
#pragma once

#include "ref/scene/scene.h"

namespace ohref::ref {

// The number of LOD groups of `scene` (nodes with MSFT_lod levels).
int lodGroupCount(const Scene& scene);

// Selects level `level` (>= 0) of every LOD group of `scene`, in node order.
void selectLod(Scene& scene, int level);

}  // namespace ohref::ref
