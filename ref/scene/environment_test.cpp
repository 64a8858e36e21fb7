#include "ref/scene/environment.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"

#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>

namespace ohref::ref {
namespace {

std::string tempPath(const std::string& name) {
    static const std::filesystem::path dir = testing::processTestDir("ohref_environment_test");
    return (dir / name).string();
}

EnvironmentImage gradient() {
    EnvironmentImage img(8, 4);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) img(x, y) = {x * 0.37f, y * 11.5f + 0.001f, 65504.0f * 4.0f};
    return img;
}

// An environment written as float EXR reads back bit for bit (export-scene's studio.exr).
TEST(Environment, ExrRoundTripIsExact) {
    const EnvironmentImage img = gradient();
    const std::string path = tempPath("gradient.exr");
    writeEnvironmentExr(img, path);
    const EnvironmentImage back = loadEnvironment(path);
    ASSERT_EQ(back.width, 8);
    ASSERT_EQ(back.height, 4);
    for (std::size_t i = 0; i < img.pixels.size(); ++i) EXPECT_EQ(back.pixels[i], img.pixels[i]) << "pixel " << i;
}

// docs/architecture.md §7: output files are byte-stable (no timestamps in the header).
TEST(Environment, ExrBytesAreStable) {
    const std::string a = tempPath("a.exr"), b = tempPath("b.exr");
    writeEnvironmentExr(gradient(), a);
    writeEnvironmentExr(gradient(), b);
    EXPECT_EQ(readFile(a), readFile(b));
}

TEST(Environment, MissingOrBadFilesAreErrors) {
    EXPECT_THROW(loadEnvironment(tempPath("nope.hdr")), InputError);
    EXPECT_THROW(loadEnvironment("builtin:office"), InputError);
    const std::string junk = tempPath("junk.hdr");
    writeFileAtomic(junk, "not an image");
    try {
        loadEnvironment(junk);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(junk), std::string::npos) << e.what();
    }
}

// A failed write leaves nothing behind (atomic outputs).
TEST(Environment, FailedWriteLeavesNoFile) {
    const std::string path = tempPath("no_such_folder/env.exr");
    EXPECT_THROW(writeEnvironmentExr(gradient(), path), InputError);
    EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(path).parent_path()));
}

// The real Poly Haven HDRs in ../shared/assets decode to finite, positive radiance above 1.
TEST(Environment, LoadsRealHdr) {
    const std::string path = std::string(OHREF_SHARED_DIR) + "/assets/env/royal_esplanade_1k.hdr";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "../shared/assets is absent: " << path;
    const EnvironmentImage env = loadEnvironment(path);
    EXPECT_EQ(env.width, 2 * env.height);
    float maxV = 0.0f;
    for (const raster::Rgb32f& p : env.pixels) maxV = std::max({maxV, p.r, p.g, p.b});
    EXPECT_GT(maxV, 1.0f);
}

// A header claiming more texels than the limits is refused from the header, before a pixel is
// allocated; a FIFO or a folder is refused before OpenImageIO opens it.
TEST(Environment, AbsurdSizesAndSpecialFilesAreInputErrors) {
    const std::string hdr = tempPath("huge.hdr");
    writeFileAtomic(hdr, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n" + std::string(64, '\x80'));
    const auto errorOf = [](const std::string& path) {
        try {
            loadEnvironment(path);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(errorOf(hdr), hdr + ": 100000x100000 texels, above the limit of 16384 a side and 67108864 in all (docs/scene.md \"Limits\")");
    const std::string fifo = tempPath("fifo.hdr");
    std::filesystem::remove(fifo);
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(errorOf(fifo), fifo + ": cannot read: not a regular file (a FIFO)");
    EXPECT_EQ(errorOf("/dev/zero"), "/dev/zero: cannot read: not a regular file (a character device)");
}

}  // namespace
}  // namespace ohref::ref
