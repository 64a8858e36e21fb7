// raster/draw.h: primitive assembly of whole draw calls, from world-space triangles to setups.
//
// Each draw is a triangle list of world-space positions. Vertices are transformed by the
// view-projection matrix (column by column, in a fixed order), triangles clipped and set up
// (raster/clip.h, raster/setup.h) with the draw's cull mode. Source triangles are numbered
// across draws in order: triangle t of draw d is `drawBase[d] + t`, and every setup records its
// source number. The work is cut into fixed chunks of source triangles whose outputs are
// concatenated in chunk order, so the setup list is the same for any thread count.
#pragma once

#include "raster/setup.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace ohref::raster {

struct DrawCall {
    std::span<const glm::vec3> positions;   // world space
    std::span<const std::uint32_t> indices;  // triangle list
    CullMode cull = CullMode::Back;
    bool alphaTested = false;  // glTF alphaMode MASK: fragments pass a coverage test (rasterizer.h)
};

struct AssembledDraws {
    std::vector<TriangleSetup> triangles;   // in submission order
    std::vector<std::uint32_t> drawBase;    // first source triangle of each draw, plus the total
    std::uint32_t drawOf(std::uint32_t source) const;  // the draw a source triangle belongs to
};

// clip = M·(p, 1), summed column by column: ((m₀x + m₁y) + m₂z) + m₃.
glm::vec4 transformToClip(const glm::mat4& m, const glm::vec3& p);

AssembledDraws assembleDraws(std::span<const DrawCall> draws, const glm::mat4& viewProjection, int width, int height);

}  // namespace ohref::raster
