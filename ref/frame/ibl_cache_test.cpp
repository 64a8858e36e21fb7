#include "ref/frame/ibl_cache.h"

#include "raster/formats.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

namespace ohref::ref {
namespace {

// Small maps, so each build takes milliseconds; the cache logic does not depend on the sizes.
shading::IblSizes smallSizes() {
    shading::IblSizes s;
    s.environment = 16;
    s.irradiance = 4;
    s.prefiltered = 8;
    s.prefilteredLevels = 4;
    s.brdfLut = 8;
    s.sampleCount = 64;
    return s;
}

EnvironmentImage gradient(float scale) {
    EnvironmentImage img(32, 16);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 32; ++x) img(x, y) = {scale * x, scale * y, x == 3 && y == 4 ? 30.0f : 0.5f};
    return img;
}

// A fresh cache folder under the test's temporary directory, set as OHREF_CACHE_DIR.
std::string freshCacheDir(const std::string& name) {
    // Per process and test (tests run in parallel processes); not created: a test may put a file there.
    const std::filesystem::path dir =
        std::filesystem::path(::testing::TempDir()) / ("ohref_ibl_cache_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    ::setenv("OHREF_CACHE_DIR", dir.c_str(), 1);
    return dir.string();
}

void expectSameBits(const shading::IblMaps& a, const shading::IblMaps& b) {
    for (int f = 0; f < 6; ++f) {
        ASSERT_EQ(a.environment.levels, b.environment.levels);
        for (int l = 0; l < a.environment.levels; ++l)
            EXPECT_EQ(a.environment.faces[f][l].pixels, b.environment.faces[f][l].pixels) << f << " " << l;
        EXPECT_EQ(a.irradiance.faces[f][0].pixels, b.irradiance.faces[f][0].pixels) << f;
        for (int l = 0; l < a.prefiltered.levels; ++l)
            EXPECT_EQ(a.prefiltered.faces[f][l].pixels, b.prefiltered.faces[f][l].pixels) << f << " " << l;
    }
    EXPECT_EQ(a.brdfLut.pixels, b.brdfLut.pixels);
}

// A second request is a memory hit; a fresh in-process state loads the same bits from disk.
TEST(IblCache, BuildOnceThenMemoryThenDisk) {
    const std::string dir = freshCacheDir("hit");
    clearIblMemoryCache();
    const EnvironmentImage img = gradient(0.25f);
    const IblCacheResult built = iblForEnvironment("test:gradient", img, smallSizes());
    EXPECT_EQ(built.source, IblSource::Built);
    ASSERT_FALSE(built.cacheFile.empty());
    EXPECT_TRUE(std::filesystem::is_regular_file(built.cacheFile));
    EXPECT_EQ(std::filesystem::path(built.cacheFile).parent_path(), std::filesystem::path(dir));

    const IblCacheResult again = iblForEnvironment("test:gradient", img, smallSizes());
    EXPECT_EQ(again.source, IblSource::Memory);
    EXPECT_EQ(again.maps.get(), built.maps.get());

    clearIblMemoryCache();
    const IblCacheResult loaded = iblForEnvironment("test:gradient", img, smallSizes());
    EXPECT_EQ(loaded.source, IblSource::Disk);
    expectSameBits(*loaded.maps, *built.maps);
    // And the disk copy is what a direct build gives.
    expectSameBits(*loaded.maps, shading::buildIbl(img, smallSizes()));
}

// The BRDF LUT has its own file: a new environment in a fresh process state reads it (same bits
// as a build), and a corrupt LUT file is rebuilt and rewritten.
TEST(IblCache, BrdfLutFileIsSharedAcrossEnvironments) {
    const std::string dir = freshCacheDir("lut");
    clearIblMemoryCache();
    iblForEnvironment("test:first", gradient(1.0f), smallSizes());
    const std::string lutFile = dir + "/brdf-lut-" + brdfLutCacheKey(smallSizes()) + ".bin";
    ASSERT_TRUE(std::filesystem::is_regular_file(lutFile));
    const raster::Image<shading::Rg32f> built = shading::buildBrdfLut(smallSizes().brdfLut, smallSizes().sampleCount);

    clearIblMemoryCache();
    const IblCacheResult second = iblForEnvironment("test:second", gradient(3.0f), smallSizes());
    EXPECT_EQ(second.source, IblSource::Built);
    EXPECT_EQ(second.maps->brdfLut.pixels, built.pixels);

    const auto size = std::filesystem::file_size(lutFile);
    std::filesystem::resize_file(lutFile, size - 1);
    clearIblMemoryCache();
    EXPECT_EQ(iblForEnvironment("test:third", gradient(4.0f), smallSizes()).maps->brdfLut.pixels, built.pixels);
    EXPECT_EQ(std::filesystem::file_size(lutFile), size);

    const std::string key = brdfLutCacheKey(smallSizes());
    const std::string bytes = serializeBrdfLut(built, key);
    ASSERT_TRUE(deserializeBrdfLut(bytes, key, smallSizes().brdfLut).has_value());
    EXPECT_FALSE(deserializeBrdfLut(bytes, key, 16).has_value());
    std::string flipped = bytes;
    flipped[flipped.size() - 3] ^= 0x10;
    EXPECT_FALSE(deserializeBrdfLut(flipped, key, smallSizes().brdfLut).has_value());
}

// The key is the content: same pixels give the same key, one changed pixel or other sizes do not.
// The maps and the BRDF LUT are stored through the active fp16 rules (an implementation profile's):
// in one process, maps built under other rules are never handed out, from memory or from disk.
TEST(IblCache, StoreRulesAreInTheKeysAndTheProcessCopies) {
    freshCacheDir("rules");
    clearIblMemoryCache();
    const EnvironmentImage img = gradient(0.7f);
    const IblCacheResult reference = iblForEnvironment("test:rules", img, smallSizes());
    const std::string referenceLutKey = brdfLutCacheKey(smallSizes());
    raster::setHalfStore({raster::HalfRounding::NearestEven, raster::HalfOverflow::Infinity, raster::HalfOverflow::Infinity, false});
    const IblCacheResult nearest = iblForEnvironment("test:rules", img, smallSizes());
    const shading::IblMaps direct = shading::buildIbl(img, smallSizes());
    const std::string nearestLutKey = brdfLutCacheKey(smallSizes());
    raster::setHalfStore({});
    EXPECT_EQ(nearest.source, IblSource::Built);
    EXPECT_NE(referenceLutKey, nearestLutKey);
    expectSameBits(*nearest.maps, direct);
    EXPECT_NE(nearest.maps->brdfLut.pixels, reference.maps->brdfLut.pixels);
    // Back under the reference's rules: the reference's maps again.
    EXPECT_EQ(iblForEnvironment("test:rules", img, smallSizes()).maps.get(), reference.maps.get());
}

TEST(IblCache, KeyIsContentAndSizes) {
    const EnvironmentImage a = gradient(0.25f);
    EnvironmentImage b = a;
    EXPECT_EQ(iblCacheKey(a, smallSizes()), iblCacheKey(b, smallSizes()));
    EXPECT_EQ(iblCacheKey(a, smallSizes()).size(), 32u);
    b(7, 7).g += 1.0f;
    EXPECT_NE(iblCacheKey(a, smallSizes()), iblCacheKey(b, smallSizes()));
    shading::IblSizes other = smallSizes();
    other.irradiance = 8;
    EXPECT_NE(iblCacheKey(a, smallSizes()), iblCacheKey(a, other));
}

// A corrupt or truncated cache file is ignored and rebuilt (and rewritten whole), never trusted.
TEST(IblCache, CorruptOrTruncatedFilesAreRebuilt) {
    freshCacheDir("corrupt");
    clearIblMemoryCache();
    const EnvironmentImage img = gradient(0.5f);
    const IblCacheResult built = iblForEnvironment("test:gradient", img, smallSizes());
    const std::string file = built.cacheFile;
    const auto fullSize = std::filesystem::file_size(file);

    // One flipped payload byte: the checksum rejects it.
    {
        std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(fullSize - 5));
        f.put('\x5a');
    }
    clearIblMemoryCache();
    const IblCacheResult rebuilt = iblForEnvironment("test:gradient", img, smallSizes());
    EXPECT_EQ(rebuilt.source, IblSource::Built);
    expectSameBits(*rebuilt.maps, *built.maps);
    EXPECT_EQ(std::filesystem::file_size(file), fullSize);

    // Truncated to half.
    std::filesystem::resize_file(file, fullSize / 2);
    clearIblMemoryCache();
    EXPECT_EQ(iblForEnvironment("test:gradient", img, smallSizes()).source, IblSource::Built);

    // Garbage of the right length.
    std::ofstream(file, std::ios::binary | std::ios::trunc) << std::string(fullSize, 'x');
    clearIblMemoryCache();
    EXPECT_EQ(iblForEnvironment("test:gradient", img, smallSizes()).source, IblSource::Built);

    // The rewritten file is good again.
    clearIblMemoryCache();
    EXPECT_EQ(iblForEnvironment("test:gradient", img, smallSizes()).source, IblSource::Disk);
}

// The header is validated: another key or other sizes refuse the bytes.
TEST(IblCache, DeserializeChecksKeyAndSizes) {
    const EnvironmentImage img = gradient(0.125f);
    const shading::IblMaps maps = shading::buildIbl(img, smallSizes());
    const std::string key = iblCacheKey(img, smallSizes());
    const std::string bytes = serializeIbl(maps, key);
    ASSERT_TRUE(deserializeIbl(bytes, key, smallSizes()).has_value());
    EXPECT_FALSE(deserializeIbl(bytes, std::string(32, '0'), smallSizes()).has_value());
    shading::IblSizes other = smallSizes();
    other.prefiltered = 16;
    EXPECT_FALSE(deserializeIbl(bytes, key, other).has_value());
    EXPECT_FALSE(deserializeIbl(bytes.substr(0, 20), key, smallSizes()).has_value());
    EXPECT_FALSE(deserializeIbl(bytes + "x", key, smallSizes()).has_value());
}

// A cache folder that cannot be created: the maps are still built, with no disk file.
TEST(IblCache, WorksWithoutADiskCache) {
    const std::string dir = freshCacheDir("blocked");
    std::filesystem::create_directories(std::filesystem::path(dir).parent_path());
    std::ofstream(dir) << "a file where the folder should be";
    ::setenv("OHREF_CACHE_DIR", (dir + "/sub").c_str(), 1);
    clearIblMemoryCache();
    const IblCacheResult r = iblForEnvironment("test:gradient", gradient(2.0f), smallSizes());
    EXPECT_EQ(r.source, IblSource::Built);
    EXPECT_TRUE(r.cacheFile.empty());
    ASSERT_TRUE(r.maps);
    std::filesystem::remove(dir);
}

// The folder comes from OHREF_CACHE_DIR, else XDG_CACHE_HOME/ohref, else HOME/.cache/ohref.
TEST(IblCache, CacheDirectoryFromTheEnvironment) {
    // Save and restore the three variables around the test.
    auto save = [](const char* name) -> std::optional<std::string> {
        const char* v = std::getenv(name);
        return v ? std::optional<std::string>(v) : std::nullopt;
    };
    auto restore = [](const char* name, const std::optional<std::string>& v) {
        if (v) ::setenv(name, v->c_str(), 1);
        else ::unsetenv(name);
    };
    const auto cache = save("OHREF_CACHE_DIR"), xdg = save("XDG_CACHE_HOME"), home = save("HOME");
    ::setenv("OHREF_CACHE_DIR", "/tmp/a", 1);
    EXPECT_EQ(iblCacheDirectory(), "/tmp/a");
    ::unsetenv("OHREF_CACHE_DIR");
    ::setenv("XDG_CACHE_HOME", "/tmp/xdg", 1);
    EXPECT_EQ(iblCacheDirectory(), "/tmp/xdg/ohref");
    ::unsetenv("XDG_CACHE_HOME");
    ::setenv("HOME", "/tmp/home", 1);
    EXPECT_EQ(iblCacheDirectory(), "/tmp/home/.cache/ohref");
    restore("OHREF_CACHE_DIR", cache);
    restore("XDG_CACHE_HOME", xdg);
    restore("HOME", home);
}

}  // namespace
}  // namespace ohref::ref
