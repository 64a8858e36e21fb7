// ref/scene/gltf_meshopt.h: EXT_meshopt_compression (part of ref/scene/gltf_loader.h).
//
// A bufferView with the extension holds its bytes compressed in another buffer's range; the
// decoder (libmeshoptimizer) turns them into `count` elements of `byteStride` bytes, which are
// written where the bufferView itself points, so that every accessor reads decoded bytes
// through ref/scene/gltf_accessor.h as if the file had never been compressed.
//
// The loader calls three steps around tinygltf:
//   1. planMeshopt, on the raw JSON before tinygltf runs: reads and checks every extension
//      object (the extension's validity rules, every range against the buffers' byteLength,
//      the decoded size against ref/scene/limits.h) and finds the placeholder buffers, those
//      without `uri` that exist only to be filled from compressed views (the extension's
//      "fallback" buffers; tinygltf would refuse them);
//   2. patchPlaceholders: gives each placeholder a one-byte data URI so tinygltf accepts it;
//   3. decodeMeshopt, on tinygltf's model: decodes every view (checking each range against the
//      bytes actually read) and writes it into its buffer; placeholders become their
//      byteLength of zeros first.
// Every problem is an InputError "<file>: /bufferViews/<i>/extensions/EXT_meshopt_compression:
// <problem>"; nothing reaches the decoder before its ranges and sizes are checked, so a corrupt
// stream ends as that error, never as a crash or a huge allocation.
#pragma once

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace ohref::ref::gltf {

enum class MeshoptMode { Attributes, Triangles, Indices };
enum class MeshoptFilter { None, Octahedral, Quaternion, Exponential };

// One compressed bufferView, as checked by planMeshopt.
struct MeshoptView {
    int view = -1;                                    // the bufferView's index
    int source = -1;                                  // extension.buffer: where the compressed bytes are
    std::uint64_t sourceOffset = 0, sourceLength = 0;  // extension.byteOffset, byteLength
    std::uint64_t byteStride = 0, count = 0;          // the decoded layout
    MeshoptMode mode = MeshoptMode::Attributes;
    MeshoptFilter filter = MeshoptFilter::None;
    int target = -1;                                  // bufferView.buffer: where the decoded bytes go
    std::uint64_t targetOffset = 0;                   // bufferView.byteOffset (byteLength = count × byteStride)
};

struct MeshoptPlan {
    std::vector<MeshoptView> views;
    std::vector<int> placeholders;  // buffers without data of their own, in index order
    std::vector<std::uint64_t> placeholderLengths;  // their byteLength
};

// Step 1. `binary`: the file is a .glb (its buffer 0 without uri is the BIN chunk, never a
// placeholder).
MeshoptPlan planMeshopt(const std::string& file, const nlohmann::json& gltf, bool binary);

// Step 2: edits `gltf` in place.
void patchPlaceholders(const MeshoptPlan& plan, nlohmann::json& gltf);

// Step 3.
void decodeMeshopt(const std::string& file, const MeshoptPlan& plan, tinygltf::Model& model);

// Decodes one stream of `size` bytes at `data` into `out` (count × byteStride bytes), filter
// applied; `where` starts the InputError when the stream does not decode. `v`'s layout must
// have passed planMeshopt's checks (mode, filter and stride agree).
void decodeMeshoptStream(const MeshoptView& v, const unsigned char* data, std::uint64_t size, unsigned char* out,
                         const std::string& where);

}  // namespace ohref::ref::gltf
