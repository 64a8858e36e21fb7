// raster/clip.h: homogeneous clipping of triangles before the perspective divide.
//
// docs/algorithms.md §7.1: GL clips to -w <= x, y, z <= w. ohref clips exactly against the near
// (z >= -w) and far (z <= w) planes, and against a guard band |x|, |y| <= kGuardBand·w instead of
// the side planes: inside the band the rasterizer's fixed-point edges are exact, and the pixels
// a triangle covers are the same as with side-plane clipping (coverage is tested per pixel
// centre inside the viewport). Each output vertex carries its barycentric coordinates in the
// input triangle, so attributes are always interpolated from the original three vertices.
// A new vertex on an edge is computed from the edge's inside endpoint towards its outside one,
// whichever way round the triangle lists them: two triangles sharing an edge get the same
// clipped points, so clipping leaves no cracks. Does not divide, cull, or set up edges.
#pragma once

#include <glm/glm.hpp>

#include <array>

namespace ohref::raster {

// Guard band in units of w: window coordinates stay within ±16 viewports, so fixed-point
// products stay far inside int64 (raster/setup.h).
inline constexpr float kGuardBand = 16.0f;

struct ClipVertex {
    glm::vec4 posClip{0.0f};
    glm::vec3 bary{0.0f};  // weights of the input triangle's vertices 0, 1, 2
};

// Sutherland-Hodgman against 6 planes adds at most one vertex per plane.
inline constexpr int kMaxClipVertices = 9;

struct ClippedPolygon {
    std::array<ClipVertex, kMaxClipVertices> vertices;
    int count = 0;  // 0: nothing left; otherwise a convex polygon, fan it from vertex 0
};

// True when all three vertices are inside every plane (the common case: no clipping needed).
bool insideAllPlanes(const glm::vec4& a, const glm::vec4& b, const glm::vec4& c);

// Clips triangle (a, b, c). The output keeps the input's winding.
void clipTriangle(const glm::vec4& a, const glm::vec4& b, const glm::vec4& c, ClippedPolygon& out);

}  // namespace ohref::raster
