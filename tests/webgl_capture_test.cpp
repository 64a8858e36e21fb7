// The WebGL capture module (backends/webgl/capture.js) in headless Chromium: hand-written 4×4
// targets of every format it reads (backends/webgl/tests/capture_test.js) captured into one EXR,
// which ohref's diff then compares with the values written here. Skipped, saying why, where
// Chromium, node or backends/webgl/node_modules (`npm ci` there) is missing.
#include "raster/formats.h"
#include "ref/io/output.h"
#include "ref/verify/diff.h"
#include "tests/support/chromium.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace ohref::ref {
namespace {

using raster::Half;
using raster::Image;

const std::string& kWebgl = testing::kWebglDir;

Half h(float v) { return Half{raster::floatToHalfBits(v, raster::HalfRounding::NearestEven)}; }

// Image row y (0 on top) of a 4×4 target whose GL rows 0–1, columns 0–1 hold the quadrant value.
bool inQuadrant(int x, int y) { return x < 2 && y >= 2; }

template <class T>
Image<T> painted(const T& all, const T& quad) {
    Image<T> image(4, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) image.pixels[y * 4 + x] = inQuadrant(x, y) ? quad : all;
    return image;
}

struct Expected {
    Image<raster::Rgba16f> hdr = painted(raster::Rgba16f{h(0.25f), h(1.5f), h(-3.0f), h(1.0f)},
                                         raster::Rgba16f{h(65504.0f), h(0.0009765625f), h(6.103515625e-05f), h(5.960464477539063e-08f)});
    Image<raster::Rgb16f> accum = painted(raster::Rgb16f{h(0.25f), h(1.5f), h(-3.0f)},
                                          raster::Rgb16f{h(65504.0f), h(0.0009765625f), h(6.103515625e-05f)});
    Image<raster::Rgba8> ldr = painted(raster::Rgba8{255, 128, 0, 64}, raster::Rgba8{1, 2, 3, 250});
    Image<float> viewDepth = painted(1.25f, 3500.5f);
    Image<float> skin = painted(1.0f, 0.0f), background = painted(0.0f, 1.0f);
    Image<std::uint32_t> ids = painted(7u, 0xFFFFFFFFu);
    Image<float> depth = painted(raster::fromDepth24(raster::toDepth24(0.75f)), raster::fromDepth24(raster::toDepth24(0.3f)));

    void write(const std::string& path) const {
        const ExrPart parts[] = {{"frame",
                                  {{"hdr_color", &hdr}, {"sss_accum", &accum}, {"ldr_tonemap", &ldr}, {"view_depth", &viewDepth},
                                   {"skin_mask", &skin}, {"background_mask", &background}, {"triangle_id", &ids}, {"depth", &depth}}}};
        writeExrParts(path, parts, {});
    }
};

DiffReport exactDiff(const std::string& test, const std::string& reference) {
    DiffOptions o;
    o.test = test;
    o.reference = reference;
    o.raw = true;  // the stored values, not tonemapped
    return diffImages(o);
}

TEST(WebglCapture, EveryFormatReadsBackAsOhrefWritesIt) {
    const std::string missing = testing::chromiumMissing();
    if (!missing.empty()) {
        std::fprintf(stderr, "WebglCapture: skipped: %s\n", missing.c_str());
        GTEST_SKIP() << missing;
    }
    testing::TempDir dir("webgl_capture");
    const std::string capture = dir.file("capture.exr"), expected = dir.file("expected.exr");
    const std::string command = "node '" + kWebgl + "/run.mjs' --page tests/capture_test.html -o '" + capture + "' --quiet";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    Expected want;
    want.write(expected);
    const DiffReport report = exactDiff(capture, expected);
    EXPECT_TRUE(report.pass) << report.summary;
    ASSERT_EQ(report.layers.size(), 8u) << report.summary;
    for (const LayerReport& l : report.layers) {
        EXPECT_TRUE(l.pass) << l.summary;
        EXPECT_EQ(l.width, 4) << l.layer;
        EXPECT_EQ(l.height, 4) << l.layer;
    }
    // The values could be wrong: a flipped quadrant, a rounded subnormal, another depth code or a
    // code one apart each fail the same exact comparison.
    Expected flipped;
    flipped.hdr = painted(want.hdr.pixels[0], want.hdr.pixels[0]);
    flipped.hdr.pixels[0] = want.hdr.pixels[12];  // the quadrant at the top instead of the bottom
    flipped.write(expected);
    EXPECT_FALSE(exactDiff(capture, expected).pass);
    Expected subnormal;
    subnormal.hdr.pixels[12].a = h(0.0f);
    subnormal.write(expected);
    EXPECT_FALSE(exactDiff(capture, expected).pass);
    Expected code;
    code.ldr.pixels[0].g = 127;
    code.write(expected);
    EXPECT_FALSE(exactDiff(capture, expected).pass);
    Expected deeper;
    deeper.depth.pixels[0] = raster::fromDepth24(raster::toDepth24(0.75f) + 1);
    deeper.write(expected);
    EXPECT_FALSE(exactDiff(capture, expected).pass);
}

}  // namespace
}  // namespace ohref::ref
