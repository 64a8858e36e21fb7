// ref/scene/builtin/builtin_human.h: `builtin:human`, the procedural default character.
//
// A bust (head, neck, shoulders) of at least 20k triangles with UVs, normals and tangents and
// recognisable features (eye sockets, nose, mouth, ears); a skeleton root, spine, neck, head, jaw,
// eye_L, eye_R with smooth weights of up to 4 joints summing to 1; all 52 FACS targets with the
// ARKit names, each a localised deformation; a skin material (sss = true) with procedural albedo,
// normal and ORM textures; glossy eyes; a backdrop and floor (extras.background) that receive
// the shadow; one small emissive element bright enough to bloom; and one clip "idle" (head turn,
// a blink, a jaw movement; joint and morph-weight channels). Deterministic: the same bits on
// every run and machine, with g++ and clang++ (no libm transcendentals anywhere: ref/scene/builtin/det_math.h).
//
// Conventions, for whoever frames, lights or poses it: metres, +Y up, the character faces +Z and
// its left is +X (so the camera default at (0, 1.62, 0.75) sees its left on the image's right).
// Head centre (0, 1.595, -0.005), crown y ≈ 1.707, chin y ≈ 1.50, mouth line y ≈ 1.533, eyes at
// (±0.032, 1.603, ≈0.067) with radius 0.012, nose tip ≈ (0, 1.560, 0.112), shoulders y ≈ 1.34–1.40
// (±0.19 m wide), bust cut y = 1.25 (open). Backdrop wall z = -0.6 (x ±1.2, y 1.25–2.3), floor y = 1.25 (z -0.6–0.9).
// Node names: root, spine, neck, head, jaw, eye_L, eye_R (the skeleton, skin 0, joint j = node j),
// bust, eye_L_mesh, eye_R_mesh (skinned, identity transforms), backdrop, floor (background),
// lamp (the emissive panel). Materials: skin, eye, backdrop, lamp. Layout details in the .cpp.
#pragma once

#include "ref/scene/scene.h"

namespace ohref::ref {

Scene builtinHuman();

}  // namespace ohref::ref
