// ref/scene/limits.h: the sizes ohref refuses before it allocates anything (docs/scene.md "Limits").
//
// Inputs come from many hands; a corrupt or hostile count must end as a clear InputError, not
// as a huge allocation, an out-of-memory kill or a long hang. Every limit is far above what a
// real character, texture or frame needs.
#pragma once

#include <cstdint>

namespace ohref::ref {

inline constexpr std::uint64_t kMaxAccessorValues = std::uint64_t{1} << 26;  // components of one accessor (512 MiB as doubles)
inline constexpr std::uint64_t kMaxSkinJoints = 4096;                        // joints of one skin
inline constexpr std::uint64_t kMaxMorphTargets = 1024;                      // morph targets of one primitive
inline constexpr std::uint64_t kMaxTextureSide = 16384;                      // texels, width or height
inline constexpr std::uint64_t kMaxTexturePixels = std::uint64_t{1} << 26;   // width × height (8192², 1 GiB as float RGBA)
inline constexpr std::uint64_t kMaxEncodedImageBytes = std::uint64_t{256} << 20;  // one PNG/JPEG as stored
inline constexpr std::uint64_t kMaxDataUriBytes = std::uint64_t{64} << 20;        // one data: URI, decoded (a .bin or .glb for more)
// EXT_meshopt_compression (ref/scene/gltf_meshopt.h): the bytes decoded from one file (the sum
// of count × byteStride over its compressed bufferViews), and the sum of its placeholder
// buffers' byteLength, each checked before anything is allocated or decoded.
inline constexpr std::uint64_t kMaxMeshoptDecodedBytes = std::uint64_t{1} << 30;  // 1 GiB
inline constexpr int kMaxCharacters = 64;  // job `characters` entries (ref/scene/job.cpp)
inline constexpr int kMaxLodLevel = 64;    // a character's `lod`
inline constexpr int kMaxOutputSide = 16384;  // job output.width/height (ref/scene/job.cpp)

// Whether a glTF may name files outside its own folder (absolute paths, "..", symbolic links
// that lead out). Off by default; `ohref --allow-outside-uris` turns it on for one run. URL
// schemes other than data: are never read.
void setAllowUrisOutsideAssetFolder(bool allow);
bool allowUrisOutsideAssetFolder();

}  // namespace ohref::ref
