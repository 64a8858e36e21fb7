// ref/frame/ibl_cache.h: the IBL maps of an environment, built once and reused (shading/ibl.h).
//
// Building the maps of a 1k–2k equirect takes seconds (docs/ibl.md), so a render asks here
// instead of calling shading::buildIbl. The key is a content hash: the first 128 bits of the
// SHA-256 (ref/io/sha256.h) of the equirect's size and float32 pixels and of kIblVersion with the
// map sizes; the spec string is used only in messages. Two levels:
//   - in process: a map from key to shared maps, and the environment-independent BRDF LUT built
//     once per process (clearIblMemoryCache() empties both, for tests);
//   - on disk: "<dir>/ibl-<key>.bin", dir = $OHREF_CACHE_DIR, else $XDG_CACHE_HOME/ohref, else
//     ~/.cache/ohref. Files are written atomically (ref/io/atomic_file.h). Format (native little
//     endian): magic "OHREFIBL", u32 format version, the 32-hex-digit key, seven i32 sizes
//     (environment size and levels, irradiance size and levels, prefiltered size and levels, LUT
//     size), u64 payload bytes, u64 FNV-1a 64 of the payload, then the payload: the fp16 bits of
//     every texel (environment, irradiance, prefiltered: face-major, then level, then rows of RGB;
//     then the LUT rows of RG). Every stored value is an fp16 already, so this is lossless. A file
//     whose header, sizes, length or checksum does not match is ignored and rebuilt, never trusted.
// If the folder cannot be created or written, the maps are still built and returned, and stderr
// says once that the disk cache is off.
#pragma once

#include "ref/scene/environment.h"
#include "shading/ibl.h"

#include <memory>
#include <optional>
#include <string>

namespace ohref::ref {

// Changes whenever an IBL parameter or algorithm changes, so old cache files stop matching.
inline constexpr const char* kIblVersion =
    "ohref-ibl-1: docs/algorithms.md §4 + §9.4 + §9.8; env box mips; irradiance step 0.025 at LOD "
    "log2(env/irr); prefilter saTexel of env size; fp16 store per raster::halfStore()";

enum class IblSource { Memory, Disk, Built };

struct IblCacheResult {
    std::shared_ptr<const shading::IblMaps> maps;
    IblSource source = IblSource::Built;
    std::string cacheFile;  // the disk cache file; empty for a Memory hit or when the disk cache is off
};

// The maps of `image` (spec only names it in messages). Thread-safe; a second call with the same
// pixels and sizes is a Memory hit, and a fresh process finds them on Disk.
IblCacheResult iblForEnvironment(const std::string& environmentSpec, const EnvironmentImage& image,
                                 const shading::IblSizes& sizes = {});

// Empties the in-process cache and LUT (the disk cache is kept).
void clearIblMemoryCache();

// The content key: 32 lowercase hex digits.
std::string iblCacheKey(const EnvironmentImage& image, const shading::IblSizes& sizes);

// The disk cache folder from the environment ($OHREF_CACHE_DIR, $XDG_CACHE_HOME/ohref,
// $HOME/.cache/ohref), not yet created; empty when none can be named.
std::string iblCacheDirectory();

// The BRDF LUT does not depend on the environment: it also has its own file,
// "<dir>/brdf-lut-<key>.bin" (magic "OHREFLUT", u32 version, key, i32 size, u64 payload bytes,
// u64 FNV-1a 64, rows of RG fp16 bits), so a new environment reuses it. Its key hashes
// kIblVersion, the LUT size, the sample count and the fp16 rounding.
std::string brdfLutCacheKey(const shading::IblSizes& sizes);
std::string serializeBrdfLut(const raster::Image<shading::Rg32f>& lut, const std::string& key);
std::optional<raster::Image<shading::Rg32f>> deserializeBrdfLut(const std::string& bytes, const std::string& key,
                                                                int size);

// The file format above, exposed for tests. deserializeIbl returns nothing for any mismatch.
std::string serializeIbl(const shading::IblMaps& maps, const std::string& key);
std::optional<shading::IblMaps> deserializeIbl(const std::string& bytes, const std::string& key,
                                               const shading::IblSizes& sizes);

}  // namespace ohref::ref
