// ref/pose/posed_vertices.h: the posed vertex buffer as a file, the skinning pass's output
// (docs/passes.md "The posed vertex buffer").
//
// What the skinning pass (docs/pipeline.md §5.2) gives every later pass: the skinned and morphed
// world-space position, normal and tangent of every vertex of every primitive, in the engine's
// order (mesh nodes in node order, culled ones included, primitives in mesh order, vertices in
// accessor order). The layout is what a backend's transform-feedback buffer holds with
// GL_INTERLEAVED_ATTRIBS of vec3 position, vec3 normal, vec4 tangent, so a backend can dump its
// buffer with a small header and no reordering. Little-endian throughout:
//
//   header, 16 bytes:   char magic[8] = "OHPOSED\0", u32 version = 1, u32 primitiveCount
//   per primitive, 32:  u32 node, u32 mesh, u32 primitive, u32 vertexCount, u32 flags
//                       (bit 0: culled, bit 1: background), u32 reserved[3] = 0
//   then per primitive, in the same order, vertexCount × 40 bytes:
//                       f32 px py pz, nx ny nz, tx ty tz tw   (metres; unit vectors; w = ±1)
//
// A primitive without tangents (none given and none generated) stores (0, 0, 0, 0). Readers
// check the magic, the version and that the file's size is exactly what the header announces.
// Installing a file into a posed scene checks that it describes the same primitives (node,
// mesh, primitive, vertex count) and then recomputes the meshes' world bounds and culling from
// the given positions, as the CPU phase would have from its own.
//
// Not here: skinning itself (ref/pose/skinning.h), comparing two files (ref/verify/posed_diff.h).
#pragma once

#include "ref/pose/cull.h"
#include "ref/pose/skinning.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ohref::ref {

inline constexpr char kPosedVerticesMagic[8] = {'O', 'H', 'P', 'O', 'S', 'E', 'D', '\0'};
inline constexpr std::uint32_t kPosedVerticesVersion = 1;
inline constexpr int kPosedFloatsPerVertex = 10;

struct PosedVertexPrimitive {
    std::uint32_t node = 0, mesh = 0, primitive = 0, flags = 0;
    std::vector<float> vertices;  // kPosedFloatsPerVertex floats per vertex
    std::size_t vertexCount() const { return vertices.size() / kPosedFloatsPerVertex; }
};

struct PosedVertexFile {
    std::vector<PosedVertexPrimitive> primitives;
};

// The file's contents for a posed scene.
PosedVertexFile posedVertices(const PosedScene& posed);

// Writes atomically (ref/io/atomic_file.h). Throws InputError when the path cannot be written.
void writePosedVertices(const std::string& path, const PosedVertexFile& file);

// True when `path` starts with the magic (a quick test; reading validates everything).
bool isPosedVertexFile(const std::string& path);

// Throws InputError "<path>: ..." for a missing file, a wrong magic or version, or a size that
// does not match the header.
PosedVertexFile readPosedVertices(const std::string& path);

// Replaces the positions, normals and tangents of `posed` with the file's, recomputes each
// mesh's world bounds and re-culls against `camera`. Throws InputError naming `source` and the
// first primitive that differs in node, mesh, primitive index or vertex count, or a count of
// primitives that differs. The posed scene is unchanged when it throws. Returns the number of
// culled meshes.
int installPosedVertices(const PosedVertexFile& file, const std::string& source, PosedScene& posed, const Camera& camera);

}  // namespace ohref::ref
