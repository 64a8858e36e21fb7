// ref/builtin_human.h: `builtin:human`, the procedural default character.
//
// A bust (head, neck, shoulders) of at least 20k triangles with UVs, normals and tangents and
// recognisable features (eye sockets, nose, mouth, ears); a skeleton root, spine, neck, head, jaw,
// eye_L, eye_R with smooth weights of up to 4 joints summing to 1; all 52 FACS targets with the
// ARKit names, each a localised deformation; a skin material (sss = true) with procedural albedo,
// normal and ORM textures; glossy eyes; a backdrop and floor (extras.background) that receive
// the shadow; one small emissive element bright enough to bloom; and one clip "idle" (head turn,
// a blink, a jaw movement; joint and morph-weight channels). Deterministic: the same bits on
// every run and machine (no libm calls whose results differ between libraries in the geometry:
// see the .cpp).
#pragma once

#include "ref/scene.h"

namespace ohref::ref {

Scene builtinHuman();

}  // namespace ohref::ref
