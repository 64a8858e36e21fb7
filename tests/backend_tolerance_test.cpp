// tests/backend_tolerance_test.cpp: docs/backends.md's recommended tolerances at work. A
// reference frame is perturbed the way a GPU backend's frame would differ: one half-float step
// of rounding (passes), the image shifted by one pixel so every edge moves (passes with --shift
// 1), a pass skipped (fails), a wrong sRGB decode of the albedo (fails); `ohref diff`'s
// comparison names the layer.
#include "raster/formats.h"
#include "ref/scene/builtin/builtin_human.h"
#include "ref/verify/diff.h"
#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "ref/io/output.h"

#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace ohref::ref {
namespace {

namespace fs = std::filesystem;

struct Fixture {
    Frame frame;
    fs::path dir;
};

const Fixture& fixture() {
    static const Fixture f = [] {
        Fixture x;
        Job job = defaultJob();
        job.width = 160;
        job.height = 90;
        x.frame = renderFrame(builtinHuman(), job, nullptr);
        x.dir = testing::processTestDir("ohref_backend_tolerance");
        return x;
    }();
    return f;
}

std::string write(const std::string& name, const raster::Image<raster::Rgba16f>& hdr, const raster::Image<raster::Rgba8>& ldr) {
    const std::string path = (fixture().dir / name).string();
    const ExrLayer layers[] = {{"hdr_color", &hdr}, {"final", &ldr}};
    writeExr(path, layers, {});
    return path;
}

DiffReport compare(const std::string& test, const std::string& ref, const std::string& layer, int ulp, int shift, double fail) {
    DiffOptions o;
    o.test = test;
    o.reference = ref;
    o.layers = {layer};
    o.ulp = ulp;
    o.shift = shift;
    o.fail = fail;
    return diffImages(o);
}

// One half step away from zero on every channel of every pixel: what a round-to-nearest target
// gives where ohref's round-toward-zero truncated.
TEST(BackendTolerance, OneHalfStepOfRoundingPassesWithUlpOne) {
    const FrameBuffers& fb = fixture().frame.buffers;
    raster::Image<raster::Rgba16f> bumped = fb.hdrColor;
    for (raster::Rgba16f& p : bumped.pixels)
        for (raster::Half* h : {&p.r, &p.g, &p.b}) h->bits = static_cast<std::uint16_t>(h->bits + 1);
    const std::string ref = write("ref.exr", fb.hdrColor, fb.finalImage);
    const std::string gpu = write("rounding.exr", bumped, fb.finalImage);
    EXPECT_TRUE(compare(gpu, ref, "hdr_color", 1, 1, 0.0).pass);
    EXPECT_FALSE(compare(gpu, ref, "hdr_color", 0, 0, 0.0).pass) << "the perturbation must be visible without tolerance";
}

// The whole image moved by one pixel: every edge is one pixel off, as under another fill rule.
TEST(BackendTolerance, OnePixelEdgeShiftPassesWithShiftOne) {
    const FrameBuffers& fb = fixture().frame.buffers;
    raster::Image<raster::Rgba8> shifted = fb.finalImage;
    for (int y = 0; y < shifted.height; ++y)
        for (int x = 1; x < shifted.width; ++x) shifted(x, y) = fb.finalImage(x - 1, y);
    const std::string ref = write("ref.exr", fb.hdrColor, fb.finalImage);
    const std::string gpu = write("shifted.exr", fb.hdrColor, shifted);
    EXPECT_TRUE(compare(gpu, ref, "final", 0, 1, 1.0 / 255.0).pass);
    EXPECT_FALSE(compare(gpu, ref, "final", 0, 0, 1.0 / 255.0).pass);
}

// A backend that skips bloom: its HDR is the pre-bloom one; the comparison fails on that layer.
TEST(BackendTolerance, ASkippedPassFailsNamingTheLayer) {
    const FrameBuffers& fb = fixture().frame.buffers;
    ASSERT_FALSE(fb.hdrBloom.empty());
    const std::string ref = write("ref_bloom.exr", fb.hdrBloom, fb.finalImage);
    const std::string gpu = write("no_bloom.exr", fb.hdrSss, fb.finalImage);
    const DiffReport r = compare(gpu, ref, "hdr_color", 1, 1, 0.0);
    ASSERT_EQ(r.layers.size(), 1u);
    EXPECT_FALSE(r.pass);
    EXPECT_EQ(r.layers[0].layer, "hdr_color");
    EXPECT_NE(r.layers[0].summary.find("hdr_color"), std::string::npos) << r.layers[0].summary;
}

// A backend that forgets to decode the sRGB albedo: the skin's base colour is too bright.
TEST(BackendTolerance, AWrongSrgbDecodeFails) {
    Scene scene = builtinHuman();
    // Re-encode the albedo texture so a correct decode yields the sRGB values themselves: the
    // same mistake as sampling an sRGB texture as linear.
    for (raster::Rgba8& p : scene.textures[0].image.pixels)
        for (std::uint8_t* c : {&p.r, &p.g, &p.b})
            *c = raster::toUnorm8(std::pow((*c) / 255.0f, 1.0f / 2.4f));
    Job job = defaultJob();
    job.width = 160;
    job.height = 90;
    const Frame wrong = renderFrame(scene, job, nullptr);
    const FrameBuffers& fb = fixture().frame.buffers;
    const std::string ref = write("ref.exr", fb.hdrColor, fb.finalImage);
    const std::string gpu = write("srgb.exr", wrong.buffers.hdrColor, wrong.buffers.finalImage);
    EXPECT_FALSE(compare(gpu, ref, "final", 0, 1, 1.0 / 255.0).pass);
    EXPECT_FALSE(compare(gpu, ref, "hdr_color", 1, 1, 0.0).pass);
}

}  // namespace
}  // namespace ohref::ref
