#include "ref/io/image_library.h"
#include "tests/support/test_temp_dir.h"

#include "ref/io/atomic_file.h"
#include "ref/io/output.h"
#include "ref/io/png_writer.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

using testing::TempDir;

// A 3×2 RGBA PNG with straight alpha, through ref/io's own writer.
std::string writeTestPng(const TempDir& dir) {
    raster::Image<raster::Rgba8> image(3, 2);
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
        image.pixels[i] = {static_cast<std::uint8_t>(40 * i), static_cast<std::uint8_t>(255 - 10 * i), 7,
                           static_cast<std::uint8_t>(i == 0 ? 0 : 100 + i)};
    const std::string path = dir.file("t.png");
    writePng(path, image);
    return path;
}

// The plugin reads a PNG: header (size, channel names, uint8) and samples as code/255, or as
// the bytes, straight alpha untouched under a zero alpha.
TEST(ImageLibrary, ReadsAPngThroughThePlugin) {
    const TempDir dir;
    const std::string path = writeTestPng(dir);
    ImageReadRequest bytes;
    bytes.samples = ImageSamples::Uint8;
    bytes.unassociatedAlpha = true;
    const ImageReadResult b = imageLibrary().readImage(path, bytes);
    ASSERT_EQ(b.status, ImageReadStatus::Ok) << b.error;
    EXPECT_EQ(b.info.width, 3);
    EXPECT_EQ(b.info.height, 2);
    EXPECT_EQ(b.info.channelNames, (std::vector<std::string>{"R", "G", "B", "A"}));
    EXPECT_TRUE(b.info.eightBit);
    EXPECT_EQ(b.info.format, "uint8");
    ASSERT_EQ(b.bytes.size(), 24u);
    EXPECT_EQ(b.bytes[0], 0);  // pixel 0 has alpha 0 and keeps its colour
    EXPECT_EQ(b.bytes[1], 255);
    EXPECT_EQ(b.bytes[4 * 5 + 0], 200);
    EXPECT_EQ(b.bytes[4 * 5 + 3], 105);
    ImageReadRequest floats;
    floats.maxChannels = 3;
    floats.unassociatedAlpha = true;  // otherwise OpenImageIO multiplies the colour by alpha
    const ImageReadResult f = imageLibrary().readImage(path, floats);
    ASSERT_EQ(f.status, ImageReadStatus::Ok) << f.error;
    EXPECT_EQ(f.channelsRead, 3);
    ASSERT_EQ(f.floats.size(), 18u);
    EXPECT_FLOAT_EQ(f.floats[3 * 5 + 0], 200.0f / 255.0f);
    EXPECT_FALSE(imageLibraryPath().empty());
}

// The header check runs before the pixels are read and its refusal comes back as the error;
// a file that is no image cannot be opened.
TEST(ImageLibrary, RefusalsAndUnreadableFilesComeBackAsText) {
    const TempDir dir;
    const std::string path = writeTestPng(dir);
    ImageReadRequest refuse;
    refuse.check = [](const ImageFileInfo& info) { return info.width == 3 ? std::string("too wide") : std::string(); };
    const ImageReadResult r = imageLibrary().readImage(path, refuse);
    EXPECT_EQ(r.status, ImageReadStatus::Refused);
    EXPECT_EQ(r.error, "too wide");
    EXPECT_TRUE(r.floats.empty());
    writeFileAtomic(dir.file("junk.png"), "not an image at all");
    const ImageReadResult junk = imageLibrary().readImage(dir.file("junk.png"), ImageReadRequest{});
    EXPECT_EQ(junk.status, ImageReadStatus::CannotOpen);
    EXPECT_FALSE(junk.error.empty());
    std::vector<std::uint8_t> out;
    const std::vector<std::uint8_t> notDds(16, 0);
    EXPECT_NE(imageLibrary().decodeDds(notDds, 4, 4, out), "");
}

// The places searched: the executable's folder first, then ../lib/ohref; the variable names one file.
TEST(ImageLibrary, LooksBesideTheExecutableFirst) {
    const std::vector<std::string> places = imageLibraryCandidates();
    ASSERT_GE(places.size(), 2u);
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe");
    EXPECT_EQ(places[0], (exe.parent_path() / kImageLibraryFile).string());
    EXPECT_NE(places[1].find("lib/ohref/libohref_oiio.so"), std::string::npos) << places[1];
    ::setenv("OHREF_IMAGE_LIBRARY", "/nowhere/libohref_oiio.so", 1);
    EXPECT_EQ(imageLibraryCandidates(), (std::vector<std::string>{"/nowhere/libohref_oiio.so"}));
    ::unsetenv("OHREF_IMAGE_LIBRARY");
}

}  // namespace
}  // namespace ohref::ref
