#include "ref/frame/ibl_cache.h"

#include "raster/formats.h"
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/sha256.h"

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <tuple>
#include <mutex>

namespace ohref::ref {

namespace {

constexpr char kMagic[8] = {'O', 'H', 'R', 'E', 'F', 'I', 'B', 'L'};
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::size_t kKeyChars = 32;
constexpr std::size_t kHeaderBytes = sizeof(kMagic) + 4 + kKeyChars + 7 * 4 + 8 + 8;

std::mutex gMutex;
std::map<std::string, std::shared_ptr<const shading::IblMaps>> gMemory;  // key → maps
std::atomic<bool> gWarnedNoDisk{false};
// The BRDF LUT does not depend on the environment: built once per process (per size and sample
// count) and copied into each environment's maps.
std::map<std::tuple<int, int, int>, raster::Image<shading::Rg32f>> gLuts;  // (size, samples, store rules)

// FNV-1a 64 (Fowler–Noll–Vo) over bytes.
struct Fnv1a64 {
    std::uint64_t h = 14695981039346656037ull;
    void add(const void* data, std::size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    }
};

// A cache key: the first 128 bits of the SHA-256 of the bytes given, as 32 hex digits.
class CacheKey {
  public:
    void add(const void* data, std::size_t n) { sha_.update(std::span<const std::byte>(static_cast<const std::byte*>(data), n)); }
    std::string hex() { return toHex(sha_.finish()).substr(0, kKeyChars); }

  private:
    Sha256 sha_;
};

void expectedSizes(const shading::IblSizes& s, int out[7]) {
    out[0] = s.environment;
    out[1] = shading::fullMipLevels(s.environment);
    out[2] = s.irradiance;
    out[3] = 1;
    out[4] = s.prefiltered;
    out[5] = s.prefilteredLevels;
    out[6] = s.brdfLut;
}

std::size_t cubeTexels(int size, int levels) {
    std::size_t n = 0;
    for (int l = 0; l < levels; ++l) {
        const std::size_t W = static_cast<std::size_t>(std::max(1, size >> l));
        n += W * W;
    }
    return 6 * n;
}

std::size_t payloadBytes(const int sizes[7]) {
    const std::size_t halves = 3 * (cubeTexels(sizes[0], sizes[1]) + cubeTexels(sizes[2], sizes[3]) +
                                    cubeTexels(sizes[4], sizes[5])) +
                               2 * static_cast<std::size_t>(sizes[6]) * static_cast<std::size_t>(sizes[6]);
    return 2 * halves;
}

// Every stored value is already an fp16, so either rounding mode gives its exact bits.
void putHalf(std::string& out, float v) {
    const std::uint16_t bits = raster::floatToHalfBits(v, raster::HalfRounding::NearestEven);
    out.append(reinterpret_cast<const char*>(&bits), 2);
}

float getHalf(const char*& p) {
    std::uint16_t bits;
    std::memcpy(&bits, p, 2);
    p += 2;
    return raster::halfBitsToFloat(bits);
}

void putCube(std::string& out, const shading::CubeMap& cube) {
    for (int f = 0; f < 6; ++f)
        for (int l = 0; l < cube.levels; ++l)
            for (const raster::Rgb32f& t : cube.faces[f][l].pixels) {
                putHalf(out, t.r);
                putHalf(out, t.g);
                putHalf(out, t.b);
            }
}

shading::CubeMap getCube(const char*& p, int size, int levels) {
    shading::CubeMap cube = shading::makeCubeMap(size, levels);
    for (int f = 0; f < 6; ++f)
        for (int l = 0; l < levels; ++l)
            for (raster::Rgb32f& t : cube.faces[f][l].pixels) {
                t.r = getHalf(p);
                t.g = getHalf(p);
                t.b = getHalf(p);
            }
    return cube;
}

template <class T>
void putPod(std::string& out, const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
T getPod(const char*& p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    p += sizeof v;
    return v;
}

void warnNoDiskOnce(const std::string& why) {
    if (!gWarnedNoDisk.exchange(true))
        std::fprintf(stderr, "ohref: IBL disk cache off (%s); IBL maps are rebuilt in every run\n", why.c_str());
}

// The folder, created; empty (after one warning) when it cannot be.
std::string usableCacheDirectory() {
    const std::string dir = iblCacheDirectory();
    if (dir.empty()) {
        warnNoDiskOnce("no OHREF_CACHE_DIR, XDG_CACHE_HOME or HOME");
        return {};
    }
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir, ec)) {
        warnNoDiskOnce("cannot create " + dir + (ec ? ": " + ec.message() : std::string(": not a folder")));
        return {};
    }
    return dir;
}

// The LUT's own file: magic "OHREFLUT", u32 version, 32-char key, i32 size, u64 payload bytes,
// u64 FNV-1a 64 of the payload, payload = rows of RG fp16 bits.
constexpr char kLutMagic[8] = {'O', 'H', 'R', 'E', 'F', 'L', 'U', 'T'};
constexpr std::size_t kLutHeaderBytes = sizeof(kLutMagic) + 4 + kKeyChars + 4 + 8 + 8;

// The active fp16 store rules as one number for the keys: 0 for the reference's rules (the keys
// written before profiles existed), else one code per combination.
int halfStoreCode() {
    const raster::HalfStore& store = raster::halfStore();
    if (store == raster::HalfStore{}) return 0;
    return 1 + static_cast<int>(store.rounding) + 2 * static_cast<int>(store.overflow) +
           8 * static_cast<int>(store.infinity) + 32 * static_cast<int>(store.flushSubnormals);
}

// The LUT of (size, sampleCount) under the active fp16 store rules from memory, else from disk, else built (and written).
const raster::Image<shading::Rg32f>& lutFor(const shading::IblSizes& sizes, const std::string& dir) {
    const std::tuple<int, int, int> id{sizes.brdfLut, sizes.sampleCount, halfStoreCode()};
    if (auto it = gLuts.find(id); it != gLuts.end()) return it->second;
    const std::string key = brdfLutCacheKey(sizes);
    const std::string file = dir.empty() ? std::string() : dir + "/brdf-lut-" + key + ".bin";
    std::optional<raster::Image<shading::Rg32f>> lut;
    std::error_code ec;
    if (!file.empty() && std::filesystem::is_regular_file(file, ec)) {
        try {
            lut = deserializeBrdfLut(readFile(file), key, sizes.brdfLut);
        } catch (const InputError&) {
            lut.reset();  // unreadable: rebuilt and rewritten below
        }
    }
    if (!lut) {
        lut = shading::buildBrdfLut(sizes.brdfLut, sizes.sampleCount);
        if (!file.empty()) {
            try {
                writeFileAtomic(file, serializeBrdfLut(*lut, key));
            } catch (const InputError& e) {
                warnNoDiskOnce(e.what());
            }
        }
    }
    return gLuts.emplace(id, std::move(*lut)).first->second;
}

std::optional<shading::IblMaps> loadFromDisk(const std::string& file, const std::string& key,
                                             const shading::IblSizes& sizes) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) return std::nullopt;
    try {
        return deserializeIbl(readFile(file), key, sizes);
    } catch (const InputError&) {
        return std::nullopt;  // unreadable: rebuilt and rewritten below
    }
}


}  // namespace

std::string iblCacheKey(const EnvironmentImage& image, const shading::IblSizes& sizes) {
    CacheKey key;
    const int header[8] = {image.width,    image.height,  sizes.environment,       sizes.irradiance,
                           sizes.prefiltered, sizes.prefilteredLevels, sizes.brdfLut, sizes.sampleCount};
    const int rounding = halfStoreCode();
    key.add(kIblVersion, std::strlen(kIblVersion));
    key.add(header, sizeof header);
    key.add(&rounding, sizeof rounding);
    key.add(image.pixels.data(), image.pixels.size() * sizeof(raster::Rgb32f));
    return key.hex();
}

std::string brdfLutCacheKey(const shading::IblSizes& sizes) {
    CacheKey key;
    const std::string tag = std::string("brdf-lut;") + kIblVersion;
    const int header[3] = {sizes.brdfLut, sizes.sampleCount, halfStoreCode()};
    key.add(tag.data(), tag.size());
    key.add(header, sizeof header);
    return key.hex();
}

std::string serializeBrdfLut(const raster::Image<shading::Rg32f>& lut, const std::string& key) {
    OHREF_CHECK(key.size() == kKeyChars, "IBL cache key is 32 hex digits");
    std::string payload;
    payload.reserve(lut.pixels.size() * 4);
    for (const shading::Rg32f& t : lut.pixels) {
        putHalf(payload, t.r);
        putHalf(payload, t.g);
    }
    Fnv1a64 checksum;
    checksum.add(payload.data(), payload.size());
    std::string out;
    out.append(kLutMagic, sizeof kLutMagic);
    putPod(out, kFormatVersion);
    out.append(key);
    putPod(out, static_cast<std::int32_t>(lut.width));
    putPod(out, static_cast<std::uint64_t>(payload.size()));
    putPod(out, checksum.h);
    out.append(payload);
    return out;
}

std::optional<raster::Image<shading::Rg32f>> deserializeBrdfLut(const std::string& bytes, const std::string& key,
                                                                int size) {
    if (bytes.size() < kLutHeaderBytes || std::memcmp(bytes.data(), kLutMagic, sizeof kLutMagic) != 0)
        return std::nullopt;
    const char* p = bytes.data() + sizeof kLutMagic;
    if (getPod<std::uint32_t>(p) != kFormatVersion) return std::nullopt;
    if (key.size() != kKeyChars || std::memcmp(p, key.data(), kKeyChars) != 0) return std::nullopt;
    p += kKeyChars;
    if (getPod<std::int32_t>(p) != size) return std::nullopt;
    const auto length = getPod<std::uint64_t>(p);
    const auto sum = getPod<std::uint64_t>(p);
    const std::size_t expected = static_cast<std::size_t>(size) * static_cast<std::size_t>(size) * 4;
    if (length != expected || bytes.size() - kLutHeaderBytes != length) return std::nullopt;
    Fnv1a64 checksum;
    checksum.add(p, static_cast<std::size_t>(length));
    if (checksum.h != sum) return std::nullopt;
    raster::Image<shading::Rg32f> lut(size, size);
    for (shading::Rg32f& t : lut.pixels) {
        t.r = getHalf(p);
        t.g = getHalf(p);
    }
    return lut;
}

std::string iblCacheDirectory() {
    auto env = [](const char* name) -> std::string {
        const char* v = std::getenv(name);
        return v ? std::string(v) : std::string();
    };
    if (const std::string d = env("OHREF_CACHE_DIR"); !d.empty()) return d;
    if (const std::string d = env("XDG_CACHE_HOME"); !d.empty()) return d + "/ohref";
    if (const std::string d = env("HOME"); !d.empty()) return d + "/.cache/ohref";
    return {};
}

std::string serializeIbl(const shading::IblMaps& maps, const std::string& key) {
    OHREF_CHECK(key.size() == kKeyChars, "IBL cache key is 32 hex digits");
    const int sizes[7] = {maps.environment.size, maps.environment.levels, maps.irradiance.size, maps.irradiance.levels,
                          maps.prefiltered.size, maps.prefiltered.levels, maps.brdfLut.width};
    std::string payload;
    payload.reserve(payloadBytes(sizes));
    putCube(payload, maps.environment);
    putCube(payload, maps.irradiance);
    putCube(payload, maps.prefiltered);
    for (const shading::Rg32f& t : maps.brdfLut.pixels) {
        putHalf(payload, t.r);
        putHalf(payload, t.g);
    }
    Fnv1a64 checksum;
    checksum.add(payload.data(), payload.size());

    std::string out;
    out.reserve(kHeaderBytes + payload.size());
    out.append(kMagic, sizeof kMagic);
    putPod(out, kFormatVersion);
    out.append(key);
    for (int s : sizes) putPod(out, static_cast<std::int32_t>(s));
    putPod(out, static_cast<std::uint64_t>(payload.size()));
    putPod(out, checksum.h);
    out.append(payload);
    return out;
}

std::optional<shading::IblMaps> deserializeIbl(const std::string& bytes, const std::string& key,
                                               const shading::IblSizes& expected) {
    // Header: magic, version, key and sizes must be what this build would write.
    if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return std::nullopt;
    const char* p = bytes.data() + sizeof kMagic;
    if (getPod<std::uint32_t>(p) != kFormatVersion) return std::nullopt;
    if (key.size() != kKeyChars || std::memcmp(p, key.data(), kKeyChars) != 0) return std::nullopt;
    p += kKeyChars;
    int want[7];
    expectedSizes(expected, want);
    for (int w : want)
        if (getPod<std::int32_t>(p) != w) return std::nullopt;
    // Payload: its length and checksum must match before a byte of it is used.
    const auto length = getPod<std::uint64_t>(p);
    const auto sum = getPod<std::uint64_t>(p);
    if (length != payloadBytes(want) || bytes.size() - kHeaderBytes != length) return std::nullopt;
    Fnv1a64 checksum;
    checksum.add(p, static_cast<std::size_t>(length));
    if (checksum.h != sum) return std::nullopt;

    shading::IblMaps maps;
    maps.environment = getCube(p, want[0], want[1]);
    maps.irradiance = getCube(p, want[2], want[3]);
    maps.prefiltered = getCube(p, want[4], want[5]);
    maps.brdfLut = raster::Image<shading::Rg32f>(want[6], want[6]);
    for (shading::Rg32f& t : maps.brdfLut.pixels) {
        t.r = getHalf(p);
        t.g = getHalf(p);
    }
    return maps;
}

void clearIblMemoryCache() {
    const std::lock_guard<std::mutex> lock(gMutex);
    gMemory.clear();
    gLuts.clear();
}

IblCacheResult iblForEnvironment(const std::string& environmentSpec, const EnvironmentImage& image,
                                 const shading::IblSizes& sizes) {
    const std::string key = iblCacheKey(image, sizes);
    // One lock for the whole lookup-or-build: a second caller of the same environment waits
    // instead of building it twice.
    const std::lock_guard<std::mutex> lock(gMutex);
    IblCacheResult result;
    if (auto it = gMemory.find(key); it != gMemory.end()) {
        result.maps = it->second;
        result.source = IblSource::Memory;
        return result;
    }
    const std::string dir = usableCacheDirectory();
    if (!dir.empty()) result.cacheFile = dir + "/ibl-" + key + ".bin";

    std::optional<shading::IblMaps> maps;
    if (!result.cacheFile.empty()) maps = loadFromDisk(result.cacheFile, key, sizes);
    if (maps) {
        result.source = IblSource::Disk;
    } else {
        // shading::buildIbl's steps, with the LUT from the per-process copy or its own cache
        // file (same bits).
        maps.emplace();
        maps->environment = shading::equirectToCube(image, sizes.environment);
        maps->irradiance = shading::convolveIrradiance(maps->environment, sizes.irradiance);
        maps->prefiltered = shading::prefilterSpecular(maps->environment, sizes.prefiltered, sizes.prefilteredLevels,
                                                       sizes.sampleCount);
        maps->brdfLut = lutFor(sizes, dir);
        result.source = IblSource::Built;
        if (!result.cacheFile.empty()) {
            try {
                writeFileAtomic(result.cacheFile, serializeIbl(*maps, key));
            } catch (const InputError& e) {
                warnNoDiskOnce(std::string(e.what()) + " (environment " + environmentSpec + ")");
                result.cacheFile.clear();
            }
        }
    }
    result.maps = std::make_shared<const shading::IblMaps>(std::move(*maps));
    gMemory.emplace(key, result.maps);
    return result;
}

}  // namespace ohref::ref
