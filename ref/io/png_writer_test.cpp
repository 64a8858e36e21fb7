#include "ref/io/png_writer.h"
#include "tests/support/test_temp_dir.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstring>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

// Pixels that exercise every filter: smooth gradients, a hash's noise, flat runs, alpha edges.
std::vector<std::uint8_t> testPixels(int width, int height, int channels) {
    std::vector<std::uint8_t> p(static_cast<std::size_t>(width) * height * channels);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < channels; ++c) {
                const std::uint32_t h = (static_cast<std::uint32_t>(x) * 73856093u) ^ (static_cast<std::uint32_t>(y) * 19349663u) ^
                                        (static_cast<std::uint32_t>(c) * 83492791u);
                std::uint8_t v = 0;
                switch ((x / 7 + y / 5 + c) % 4) {
                    case 0: v = static_cast<std::uint8_t>(x + 2 * y + c); break;
                    case 1: v = static_cast<std::uint8_t>(h >> 13); break;
                    case 2: v = 200; break;
                    default: v = static_cast<std::uint8_t>(x % 2 ? 0 : 255); break;
                }
                p[(static_cast<std::size_t>(y) * width + x) * channels + c] = v;
            }
    return p;
}

// OpenImageIO's PNG reader (libpng) decodes the bytes: the pixels it reads, as bytes.
std::vector<std::uint8_t> decode(std::vector<unsigned char> png, int& width, int& height, int& channels) {
    OIIO::Filesystem::IOMemReader proxy(png.data(), png.size());
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::create("png");
    EXPECT_TRUE(in);
    if (!in) return {};
    in->set_ioproxy(&proxy);
    OIIO::ImageSpec spec;
    EXPECT_TRUE(in->open("memory.png", spec, config)) << in->geterror();
    width = spec.width, height = spec.height, channels = spec.nchannels;
    EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT8);
    std::vector<std::uint8_t> out(static_cast<std::size_t>(width) * height * channels);
    EXPECT_TRUE(in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, out.data())) << in->geterror();
    return out;
}

// The chunk types of a PNG, in order.
std::vector<std::string> chunks(const std::vector<unsigned char>& png) {
    std::vector<std::string> types;
    for (std::size_t at = 8; at + 8 <= png.size();) {
        const std::uint32_t n = (std::uint32_t{png[at]} << 24) | (std::uint32_t{png[at + 1]} << 16) |
                                (std::uint32_t{png[at + 2]} << 8) | png[at + 3];
        types.emplace_back(reinterpret_cast<const char*>(&png[at + 4]), 4);
        at += 12 + n;
    }
    return types;
}

// Decoded by libpng, the file holds exactly the pixels given, RGBA and RGB, for sizes with one
// band of rows and several (the last one partial), including a single pixel.
TEST(PngWriter, LibpngReadsBackExactlyThePixels) {
    for (const auto& [w, h] : {std::pair{1, 1}, std::pair{3, 2}, std::pair{37, 64}, std::pair{101, 150}})
        for (int channels : {3, 4}) {
            const std::vector<std::uint8_t> pixels = testPixels(w, h, channels);
            int rw = 0, rh = 0, rc = 0;
            const std::vector<std::uint8_t> back = decode(encodePng(pixels.data(), w, h, channels, 6), rw, rh, rc);
            ASSERT_EQ(rw, w);
            ASSERT_EQ(rh, h);
            ASSERT_EQ(rc, channels);
            EXPECT_TRUE(back == pixels) << w << "x" << h << "x" << channels;
        }
}

// Every zlib level gives the same pixels; higher levels are not larger on a compressible image.
TEST(PngWriter, EveryLevelIsLossless) {
    const std::vector<std::uint8_t> pixels = testPixels(64, 130, 4);
    for (int level = 0; level <= 9; ++level) {
        int w = 0, h = 0, c = 0;
        EXPECT_TRUE(decode(encodePng(pixels.data(), 64, 130, 4, level), w, h, c) == pixels) << "level " << level;
    }
    EXPECT_LT(encodePng(pixels.data(), 64, 130, 4, 6).size(), encodePng(pixels.data(), 64, 130, 4, 0).size());
}

// Only IHDR, IDAT and IEND: no time, text or gamma chunk, so the bytes depend on the pixels alone.
TEST(PngWriter, HoldsOnlyTheRequiredChunks) {
    const std::vector<std::uint8_t> pixels = testPixels(20, 70, 4);
    const std::vector<unsigned char> png = encodePng(pixels.data(), 20, 70, 4, 6);
    EXPECT_EQ(chunks(png), (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
    static const unsigned char kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    EXPECT_EQ(std::memcmp(png.data(), kSignature, 8), 0);
}

// The bands are fixed, so one thread and all threads write the same bytes.
TEST(PngWriter, BytesDoNotDependOnTheThreadCount) {
    raster::Image<raster::Rgba8> image(200, 300);
    const std::vector<std::uint8_t> pixels = testPixels(200, 300, 4);
    std::memcpy(image.pixels.data(), pixels.data(), pixels.size());
    std::vector<unsigned char> one;
    tbb::task_arena(1).execute([&] { one = encodePng(image); });
    EXPECT_EQ(encodePng(image), one);
}

}  // namespace
}  // namespace ohref::ref
