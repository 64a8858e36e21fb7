// ref/scene/tangents.h: per-vertex tangents from TEXCOORD_0, for primitives whose file has none.
//
// glTF 2.0 §3.7.2.1 asks a client to generate tangents when a normal-mapped primitive has none
// (MikkTSpace is recommended, not required). ohref's rule, documented in docs/scene.md:
//  1. For each triangle, in index order, the UV-derivative tangent and bitangent (Lengyel 2001,
//     "Computing Tangent Space Basis Vectors for an Arbitrary Mesh"):
//        e1 = p1 - p0, e2 = p2 - p0, (s1, t1) = uv1 - uv0, (s2, t2) = uv2 - uv0, r = s1·t2 - s2·t1
//        T = (e1·t2 - e2·t1) / r,  B = (e2·s1 - e1·s2) / r
//     with t measured upward (t = 1 - v), the OpenGL orientation glTF normal maps are authored
//     for (+Y of the normal map is "up" in the image). Triangles with r = 0 add nothing.
//  2. T and B are summed per vertex (unweighted), in triangle order, in float.
//  3. Per vertex: T ← normalize(T - N·(N·T)) (Gram-Schmidt); w = -1 when dot(N × T, B) < 0,
//     else +1. When T - N(N·T) is shorter than 1e-12 (no UVs, degenerate UVs), T is an arbitrary
//     perpendicular: X projected off N, or Y when |N.x| > 0.9; w = +1.
// Does not split vertices at UV seams or mirror lines, as MikkTSpace would.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace ohref::ref {

// `normals` must be unit length and as many as `positions`; `uv` too; indices in range.
std::vector<glm::vec4> generateTangents(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                                        const std::vector<glm::vec2>& uv, const std::vector<std::uint32_t>& indices);

}  // namespace ohref::ref
