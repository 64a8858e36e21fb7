// ref/scene/builtin/builtin_human_textures.h: the procedural textures of builtin:human (ref/scene/builtin/builtin_human.h).
//
// The skin textures are painted in the bust's UV space (ref/scene/builtin/builtin_human_bust.h): each texel
// is mapped back to its undisplaced surface point, and the face masks there decide the colour.
//  - albedo (sRGB): a skin tone with low-frequency blotches from value noise, rosier cheeks,
//    redder lips and darker brows;
//  - normal (tangent space, n·0.5 + 0.5 in 0..255, +Y up the image as glTF): pores (fine value
//    noise) and a few horizontal forehead wrinkles, from central differences of a height field;
//  - ORM: R occlusion (1, darker in the sockets, nose wings, mouth line and ear bowl),
//    G roughness about 0.5 (glossier lips), B metallic 0.
// The eye texture maps the eyeball's polar angle from its front (v) and azimuth (u) to pupil,
// iris with radial streaks, limbus and sclera. All RGBA8, row 0 = v 0, alpha 255.
// Deterministic: integer hashes and ref/scene/builtin/det_math.h only.
#pragma once

#include "ref/scene/scene.h"

namespace ohref::ref::human {

constexpr int kSkinTextureSize = 512;
constexpr int kEyeTextureSize = 256;

struct SkinTextures {
    Texture albedo, normal, orm;
};

SkinTextures buildSkinTextures();
Texture buildEyeTexture();

}  // namespace ohref::ref::human
