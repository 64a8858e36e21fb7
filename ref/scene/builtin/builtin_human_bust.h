// ref/scene/builtin/builtin_human_bust.h: the parametric bust of builtin:human (ref/scene/builtin/builtin_human.h).
//
// The bust (head, neck, shoulders) is one grid mesh over (u, v): u = column / kColumns around the
// vertical axis, v = row / kRows from the crown (v = 0, a pole) down to the cut at y = 1.25 m
// (v = 1, left open). Rows 0..kHeadRows lie on an egg-shaped head ellipsoid in polar angle from
// the crown; then a few rows blend into elliptic rings (neck, trapezius, shoulders) given by
// height keys. Columns are denser at the face (a warped azimuth). Facial features are compact
// polynomial displacements along the head ellipsoid's normal, in face coordinates X = x and
// Y = y - kHeadCentreY: eye sockets, brow ridge, nose, cheekbones, lips with a mouth line,
// chin, ears. Normals are area-weighted face normals summed in triangle order; tangents come
// from the UV derivatives with the glTF orientation (see computeTangents).
//
// Conventions: metres, +Y up, the face looks along +Z, the character's left is +X.
// u = 0 and u = 1 are the same meridian at the back of the head (a UV seam: the seam column's
// vertices are duplicated); u grows over the character's left side (+X) to the face at u = 0.5.
//
// This unit makes geometry, skin weights and the 52 FACS targets; materials, textures,
// skeleton and animation are in ref/scene/builtin/builtin_human.cpp and ref/scene/builtin/builtin_human_textures.cpp.
#pragma once

#include "ref/scene/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace ohref::ref::human {

constexpr int kColumns = 144;  // quads around
constexpr int kHeadRows = 100;  // rows 0..kHeadRows on the head ellipsoid
constexpr int kRows = 126;     // quads down, crown to cut

constexpr double kHeadCentreY = 1.595;
constexpr double kHeadCentreZ = -0.005;
constexpr double kEyeX = 0.032;        // eye centres at x = ±kEyeX
constexpr double kEyeY = 1.603;
constexpr double kEyeRadius = 0.012;
constexpr double kMouthY = 1.533;      // the mouth line at x = 0

// Joint indices of the skin (== node indices of the skeleton, ref/scene/builtin/builtin_human.cpp).
enum Joint : int { kRoot = 0, kSpine = 1, kNeck = 2, kHead = 3, kJaw = 4, kEyeL = 5, kEyeR = 6, kJointCount = 7 };

// z of the eyeball centres: 3.5 mm behind the undisplaced head surface in front of them.
double eyeCentreZ();

// The undisplaced surface point at a fractional row (0..kRows) and column (0..kColumns).
glm::dvec3 basePoint(double row, double column);
// The same in two steps, so a caller can hoist the column's direction (cos φ, sin φ) in x, z.
void columnDirection(double column, double& cosPhi, double& sinPhi);
glm::dvec3 basePointDir(double row, double cosPhi, double sinPhi);

// Feature masks in 0..1 at an undisplaced surface point (for textures).
struct FaceMasks {
    double lips = 0;      // red of the lips
    double crease = 0;    // occlusion: sockets, nose wings, mouth line, ear bowl
    double brows = 0;     // eyebrow band
    double forehead = 0;  // where wrinkles go
    double face = 0;      // front of the head (0 at the back and on the body)
};
FaceMasks faceMasks(const glm::dvec3& base);

// The bust primitive: positions, normals, tangents, uv0, joints, weights, indices and the 52
// FACS targets (position deltas only, in kFacsNames order). `material` is left at -1.
Primitive buildBust();

// Area-weighted vertex normals in triangle order; vertices with the same `weld` value share
// their sum (seams, poles). `weld` may be empty (no welding).
std::vector<glm::vec3> computeNormals(const std::vector<glm::vec3>& positions, const std::vector<std::uint32_t>& indices,
                                      const std::vector<std::uint32_t>& weld);

// Tangents from UV derivatives (Lengyel 2001) with t = 1 - v upward, as ref/scene/tangents.h and glTF
// normal maps use: the bitangent cross(N, T)·w points up the image (towards row 0).
std::vector<glm::vec4> computeTangents(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                                       const std::vector<glm::vec2>& uv, const std::vector<std::uint32_t>& indices);

}  // namespace ohref::ref::human
