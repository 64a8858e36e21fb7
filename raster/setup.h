// raster/setup.h: triangle setup, from clip space to fixed-point edges (docs/algorithms.md §7.1–7.3).
//
// Perspective divide and viewport transform, then window x and y snapped to 1/256 pixel
// (8 sub-pixel bits, as D3D10+ hardware and ANGLE do; an implementation profile may ask for fewer,
// down to GL ES's minimum of 4, see subPixelBits()), in IMAGE orientation: row 0 is the top
// row, so a GL window y becomes height − y. Edge functions are exact int64 in 1/256 pixel units,
// normalised so that the inside is E >= 0; the top-left fill rule of docs/algorithms.md §9.9 (in image
// orientation) is applied once as a bias of −1 on the edges that are neither top nor left.
// Facing is decided in GL window orientation (counter-clockwise is front, glFrontFace(GL_CCW)).
// Window depth is z_w = (z_ndc + 1)/2, interpolated linearly in screen space; 1/w is kept per
// vertex for perspective-correct attributes. Does not clip (raster/clip.h) and does not walk
// pixels (raster/rasterizer.h).
#pragma once

#include "raster/clip.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace ohref::raster {

// Fixed-point positions are always held in 1/256 pixel (kSubPixelScale units).
inline constexpr int kSubPixelBits = 8;
inline constexpr std::int64_t kSubPixelScale = 1 << kSubPixelBits;

// The sub-pixel precision positions are snapped to, 4…8 bits (GL's SUBPIXEL_BITS): with b bits a
// window coordinate is rounded to 1/2^b pixel and then held in 1/256 pixel units, exactly, so a
// rasterizer with b bits and pixel centres at +0.5 covers the same pixels. Process-wide, set with
// the implementation profile before any frame work starts (ref::applyProfile); 8 by default.
int subPixelBits();
void setSubPixelBits(int bits);

enum class CullMode { None, Back };

// One triangle ready to rasterize. Vertex order as given (fixed-point coordinates are the
// snapped positions; `orientation` tells whether edges were negated).
struct TriangleSetup {
    std::int64_t x[3], y[3];   // snapped window position, 1/256 pixel, image orientation
    std::int64_t a[3], b[3];   // edge i (opposite vertex i): E_i = a·X + b·Y + c, inside E_i >= 0
    std::int64_t c[3];
    std::int64_t bias[3];      // 0 for top and left edges, −1 otherwise
    std::int64_t area2 = 0;    // E_0 + E_1 + E_2 at any point, > 0
    float z[3];                // window depth of each vertex
    float invW[3];             // 1/w_clip of each vertex
    glm::vec3 bary[3];         // the source triangle's barycentrics at each vertex (raster/clip.h)
    int minX = 0, minY = 0, maxX = -1, maxY = -1;  // covered pixel box, inclusive, in the viewport
    std::uint32_t source = 0;  // the caller's index of the source triangle
    bool frontFacing = true;   // counter-clockwise in GL window coordinates
    bool alphaTested = false;  // its fragments must pass the rasterizer's coverage test
    std::uint32_t draw = 0;    // the draw call of `source` (raster/draw.h), so shading needs no lookup
};

// The bytes of the setups of `triangles` source triangles that clipping leaves whole (one setup
// each; a clipped triangle adds up to six more): what assembleDraws' list holds per triangle.
inline std::uint64_t assembledTriangleBytes(std::uint64_t triangles) { return triangles * sizeof(TriangleSetup); }

// Edge value at the centre of pixel (px, py): X = 256·px + 128, Y = 256·py + 128.
inline std::int64_t edgeAt(const TriangleSetup& t, int i, int px, int py) {
    return t.a[i] * (px * kSubPixelScale + kSubPixelScale / 2) + t.b[i] * (py * kSubPixelScale + kSubPixelScale / 2) + t.c[i];
}

// Sets up triangle (v0, v1, v2) of clip-space positions inside the guard band (after clipping)
// for a width × height viewport at the origin. Returns false when it covers no pixel centre's
// possible area: zero area, back-facing under CullMode::Back, or outside the viewport.
bool setupTriangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, int width, int height,
                   CullMode cull, TriangleSetup& out);

// Clips triangle `source` (clip-space a, b, c; raster/clip.h) and sets up what is left, fanned
// from its first vertex, appending 0 to 7 setups to `out` in a fixed order.
void assembleTriangle(const glm::vec4& a, const glm::vec4& b, const glm::vec4& c, std::uint32_t source, int width,
                      int height, CullMode cull, std::vector<TriangleSetup>& out);

// Screen-space barycentrics λ (of the setup's three vertices) at pixel centre (px, py); any pixel,
// inside the triangle or not (helper pixels of a 2×2 quad extrapolate the same planes).
glm::dvec3 screenBarycentrics(const TriangleSetup& t, int px, int py);

// Perspective-correct barycentrics of the SOURCE triangle at pixel centre (px, py)
// (docs/algorithms.md §7.3: a = Σ λᵢaᵢ/wᵢ / Σ λᵢ/wᵢ), then mapped through the clip barycentrics.
glm::vec3 sourceBarycentrics(const TriangleSetup& t, int px, int py);

// Window depth at pixel centre (px, py), linear in screen space.
float depthAt(const TriangleSetup& t, int px, int py);

}  // namespace ohref::raster
