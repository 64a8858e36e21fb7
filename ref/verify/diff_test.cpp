#include "ref/verify/diff.h"
#include "tests/support/test_temp_dir.h"

#include "raster/formats.h"
#include "raster/image.h"
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/output.h"

#include <OpenEXR/ImfRgbaFile.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <unistd.h>

namespace ohref::ref {
namespace {

namespace fs = std::filesystem;
using raster::Half;
using raster::Image;
using raster::Rgba16f;
using raster::Rgba8;

// A fresh folder under the system temp directory, removed at the end of the test.
using testing::TempDir;

std::string writeFloatLayer(const TempDir& dir, const std::string& file, const std::string& layer, const Image<float>& image) {
    const std::string path = dir.file(file);
    const ExrLayer layers[] = {{layer, &image}};
    writeExr(path, layers, {});
    return path;
}

// A vertical edge: 0 left of column `edgeX`, 1 from it on.
Image<float> edgeImage(int edgeX) {
    Image<float> image(8, 8, 0.0f);
    for (int y = 0; y < 8; ++y)
        for (int x = edgeX; x < 8; ++x) image(x, y) = 1.0f;
    return image;
}

DiffOptions options(const std::string& test, const std::string& ref) {
    DiffOptions o;
    o.test = test;
    o.reference = ref;
    return o;
}

// RMSE and PSNR of a constant offset d: RMSE = d, PSNR = −20·log10(d) with peak 1, so 0.1 → 20 dB.
// Tolerance: 0.6f − 0.5f is 0.1 to within float rounding (2.4e-8).
TEST(Diff, ConstantOffsetHasKnownRmseAndPsnr) {
    TempDir dir;
    const std::string ref = writeFloatLayer(dir, "ref.exr", "view_depth", Image<float>(8, 8, 0.5f));
    const std::string test = writeFloatLayer(dir, "test.exr", "view_depth", Image<float>(8, 8, 0.6f));
    const DiffReport report = diffImages(options(test, ref));
    ASSERT_EQ(report.layers.size(), 1u);
    const LayerReport& l = report.layers[0];
    ASSERT_EQ(l.channels.size(), 1u);
    EXPECT_NEAR(l.channels[0].rmse, 0.1, 1e-7);
    EXPECT_NEAR(l.channels[0].meanAbs, 0.1, 1e-7);
    EXPECT_NEAR(l.channels[0].maxAbs, 0.1, 1e-7);
    EXPECT_NEAR(l.channels[0].psnr, 20.0, 1e-5);
    EXPECT_EQ(l.failShare, 1.0) << "the default threshold is exact";
    EXPECT_FALSE(report.pass);
    EXPECT_TRUE(std::isnan(l.flipMean)) << "a Y layer is not a colour image";
}

// Identical files pass with PSNR +inf and a worst pixel of (−1, −1).
TEST(Diff, IdenticalFilesPass) {
    TempDir dir;
    const std::string ref = writeFloatLayer(dir, "ref.exr", "depth", edgeImage(3));
    const DiffReport report = diffImages(options(ref, ref));
    EXPECT_TRUE(report.pass);
    EXPECT_TRUE(std::isinf(report.layers[0].channels[0].psnr));
    EXPECT_EQ(report.layers[0].worstX, -1);
}

// dEQP's position-deviation compare: at N = 1 an edge moved by one pixel passes in both
// directions, one moved by two does not: test column 5 (black) has no black within 1 in the
// reference, and reference column 4 (white) no white within 1 in the test, so two columns fail.
TEST(Diff, ShiftOneAcceptsAOnePixelEdgeShiftAndRejectsTwo) {
    TempDir dir;
    const std::string ref = writeFloatLayer(dir, "ref.exr", "depth", edgeImage(4));
    const std::string one = writeFloatLayer(dir, "one.exr", "depth", edgeImage(5));
    const std::string two = writeFloatLayer(dir, "two.exr", "depth", edgeImage(6));
    DiffOptions o = options(one, ref);
    EXPECT_FALSE(diffImages(o).pass) << "without --shift the moved column fails";
    o.shift = 1;
    EXPECT_TRUE(diffImages(o).pass);
    o.test = two;
    const DiffReport report = diffImages(o);
    EXPECT_FALSE(report.pass);
    EXPECT_DOUBLE_EQ(report.layers[0].failShare, 2.0 / 8.0) << "columns 4 and 5 fail, one from each direction";
}

// A size mismatch fails the layer (exit 1), naming the layer and both sizes.
TEST(Diff, SizeMismatchFailsNamingTheLayer) {
    TempDir dir;
    const std::string ref = writeFloatLayer(dir, "ref.exr", "depth", Image<float>(8, 9, 0.0f));
    const std::string test = writeFloatLayer(dir, "test.exr", "depth", Image<float>(8, 8, 0.0f));
    const DiffReport report = diffImages(options(test, ref));
    ASSERT_EQ(report.layers.size(), 1u);
    EXPECT_TRUE(report.layers[0].sizeMismatch);
    EXPECT_FALSE(report.pass);
    EXPECT_NE(report.layers[0].summary.find("depth"), std::string::npos) << report.layers[0].summary;
    EXPECT_NE(report.layers[0].summary.find("8x9"), std::string::npos) << report.layers[0].summary;
    EXPECT_EQ(runDiff(options(test, ref)), 1);
}

// Exit codes like diff(1): 0 within tolerance, 1 out of it; trouble throws InputError (exit 2).
TEST(Diff, RunDiffReturnsZeroOrOneAndThrowsOnTrouble) {
    TempDir dir;
    const std::string ref = writeFloatLayer(dir, "ref.exr", "depth", edgeImage(4));
    const std::string test = writeFloatLayer(dir, "test.exr", "depth", edgeImage(5));
    EXPECT_EQ(runDiff(options(ref, ref)), 0);
    EXPECT_EQ(runDiff(options(test, ref)), 1);
    EXPECT_THROW(runDiff(options(dir.file("missing.exr"), ref)), InputError);
    writeFileAtomic(dir.file("garbage.png"), "not an image");
    EXPECT_THROW(runDiff(options(dir.file("garbage.png"), ref)), InputError);
    DiffOptions bad = options(test, ref);
    bad.ulp = -1;
    EXPECT_THROW(runDiff(bad), InputError);
}

// Layers of the same name with other channels (RGB against RGBA) fail, saying so.
TEST(Diff, ChannelMismatchFails) {
    TempDir dir;
    const Image<Rgba16f> rgba(4, 4);
    const Image<raster::Rgb16f> rgb(4, 4);
    const ExrLayer a[] = {{"sss_accum", &rgba}}, b[] = {{"sss_accum", &rgb}};
    writeExr(dir.file("a.exr"), a, {});
    writeExr(dir.file("b.exr"), b, {});
    const DiffReport report = diffImages(options(dir.file("a.exr"), dir.file("b.exr")));
    EXPECT_FALSE(report.pass);
    EXPECT_NE(report.layers[0].summary.find("channels differ"), std::string::npos) << report.layers[0].summary;
}

// A chosen layer the reference lacks is an InputError naming it and listing what there is.
TEST(Diff, MissingLayerIsInputError) {
    TempDir dir;
    const std::string ref = writeFloatLayer(dir, "ref.exr", "depth", edgeImage(4));
    DiffOptions o = options(ref, ref);
    o.layers = {"nope"};
    try {
        diffImages(o);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("'nope'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("depth"), std::string::npos) << e.what();
    }
}

// hdr_color with one value moved by 1 and by 2 half steps (on the raw bits, after the tonemap
// is what the abs error sees): --ulp 1 passes the first and fails the second; --ulp 0 fails both.
TEST(Diff, UlpOnePassesOneHalfStepAndFailsTwo) {
    TempDir dir;
    Image<Rgba16f> ref(4, 4, Rgba16f{Half::fromFloat(0.5f), Half::fromFloat(0.25f), Half::fromFloat(2.0f), Half::fromFloat(1.0f)});
    Image<Rgba16f> one = ref, two = ref;
    one(2, 1).g.bits += 1;
    two(2, 1).g.bits += 2;
    auto write = [&](const std::string& name, const Image<Rgba16f>& image) {
        const ExrLayer layers[] = {{"hdr_color", &image}};
        writeExr(dir.file(name), layers, {});
        return dir.file(name);
    };
    DiffOptions o = options(write("one.exr", one), write("ref.exr", ref));
    EXPECT_FALSE(diffImages(o).pass);
    o.ulp = 1;
    const DiffReport passed = diffImages(o);
    EXPECT_TRUE(passed.pass) << passed.layers[0].summary;
    EXPECT_EQ(passed.layers[0].worstX, 2);
    EXPECT_EQ(passed.layers[0].worstY, 1);
    EXPECT_FALSE(std::isnan(passed.layers[0].flipMean)) << "HDR colour is compared after the tonemap";
    o.test = write("two.exr", two);
    EXPECT_FALSE(diffImages(o).pass);
}

// Strict tolerance files: an unknown key is an InputError naming it; known keys apply per layer.
TEST(Diff, ToleranceFileUnknownKeyIsInputErrorAndKnownKeysApply) {
    TempDir dir;
    const std::string ref = writeFloatLayer(dir, "ref.exr", "depth", edgeImage(4));
    const std::string test = writeFloatLayer(dir, "test.exr", "depth", edgeImage(5));
    DiffOptions o = options(test, ref);
    o.tolerancesFile = dir.file("tol.json");
    writeFileAtomic(o.tolerancesFile, R"({"layers": {"depth": {"fial": 0.1}}})");
    try {
        diffImages(o);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("tol.json: /layers/depth/fial: unknown key (expected one of: fail, warn,"),
                  std::string::npos)
            << e.what();
    }
    writeFileAtomic(o.tolerancesFile, R"({"default": {"shift": 0}, "layers": {"depth": {"shift": 1}}})");
    EXPECT_TRUE(diffImages(o).pass);
    writeFileAtomic(o.tolerancesFile, R"({"default": {"allowedFailShare": 0.125}})");
    EXPECT_TRUE(diffImages(o).pass) << "one column of eight is the allowed share";
    writeFileAtomic(o.tolerancesFile, R"({"defaults": {}})");
    EXPECT_THROW(diffImages(o), InputError);
}

// The fail threshold and the warn share: a 0.05 difference passes --fail 0.1 and counts as a warning at 0.01.
TEST(Diff, FailAndWarnThresholds) {
    TempDir dir;
    const std::string ref = writeFloatLayer(dir, "ref.exr", "depth", Image<float>(4, 4, 0.5f));
    const std::string test = writeFloatLayer(dir, "test.exr", "depth", Image<float>(4, 4, 0.55f));
    DiffOptions o = options(test, ref);
    o.fail = 0.1;
    o.warn = 0.01;
    const DiffReport report = diffImages(o);
    EXPECT_TRUE(report.pass);
    EXPECT_EQ(report.layers[0].failShare, 0.0);
    EXPECT_EQ(report.layers[0].warnShare, 1.0);
}

// LDR buffers in an EXR are compared as codes: every one-code step (c against c + 1) is exactly
// 1/255 apart and passes --fail 1/255 (docs/backends.md's LDR tolerance), two codes do not.
TEST(Diff, LdrLayersCompareAsCodes) {
    TempDir dir;
    Image<Rgba8> ref(255, 1), one(255, 1), two(255, 1);
    for (int c = 0; c < 255; ++c) {
        const auto code = static_cast<std::uint8_t>(c);
        ref(c, 0) = Rgba8{code, code, code, 255};
        one(c, 0) = Rgba8{static_cast<std::uint8_t>(c + 1), code, code, 255};
        two(c, 0) = Rgba8{static_cast<std::uint8_t>(std::min(c + 2, 255)), code, code, 255};
    }
    auto write = [&](const std::string& name, const Image<Rgba8>& image) {
        const ExrLayer layers[] = {{"ldr_tonemap", &image}};
        writeExr(dir.file(name), layers, {});
        return dir.file(name);
    };
    DiffOptions o = options(write("one.exr", one), write("ref.exr", ref));
    o.fail = 1.0 / 255.0;
    const DiffReport report = diffImages(o);
    EXPECT_TRUE(report.pass) << report.layers[0].summary;
    EXPECT_DOUBLE_EQ(report.layers[0].channels[0].maxAbs, 1.0 / 255.0);
    o.test = write("two.exr", two);
    EXPECT_FALSE(diffImages(o).pass);
}

// Any part of a multi-part EXR: a layer of the "shadow" part is found by name.
TEST(Diff, ReadsLayersOfEveryPart) {
    TempDir dir;
    const Image<float> frame(4, 4, 0.0f), shadow(8, 8, 0.25f), shadowMoved(8, 8, 0.5f);
    auto write = [&](const std::string& name, const Image<float>& s) {
        const ExrPart parts[] = {{"frame", {{"depth", &frame}}}, {"shadow", {{"shadow_depth", &s}}}};
        writeExrParts(dir.file(name), parts, {});
        return dir.file(name);
    };
    DiffOptions o = options(write("test.exr", shadowMoved), write("ref.exr", shadow));
    const DiffReport all = diffImages(o);
    ASSERT_EQ(all.layers.size(), 2u);
    EXPECT_TRUE(all.layers[0].pass);
    EXPECT_FALSE(all.layers[1].pass);
    EXPECT_EQ(all.layers[1].layer, "shadow_depth");
    EXPECT_EQ(all.layers[1].width, 8);
    o.layers = {"shadow_depth"};
    EXPECT_EQ(diffImages(o).layers.size(), 1u);
}

// PNGs are one layer "image" (values code/255), display-referred: ꟻLIP is computed; the
// heatmap and the JSON are written.
TEST(Diff, PngLayerWithFlipHeatmapAndJson) {
    TempDir dir;
    Image<Rgba8> a(8, 8, Rgba8{0, 0, 0, 255}), b = a;
    b(3, 3) = Rgba8{255, 255, 255, 255};
    writePng(dir.file("a.png"), a);
    writePng(dir.file("b.png"), b);
    DiffOptions o = options(dir.file("a.png"), dir.file("b.png"));
    o.heatmapPng = dir.file("heat.png");
    o.jsonOut = dir.file("diff.json");
    EXPECT_EQ(runDiff(o), 1);
    EXPECT_TRUE(fs::exists(o.heatmapPng));
    EXPECT_NE(readFile(o.jsonOut).find("\"flipMean\""), std::string::npos);
    const DiffReport report = diffImages(o);
    EXPECT_EQ(report.layers[0].layer, "image");
    EXPECT_GT(report.layers[0].flipMean, 0.0);
    EXPECT_NEAR(report.layers[0].channels[0].maxAbs, 1.0, 0.0);
    o.test = o.reference;
    EXPECT_EQ(diffImages(o).layers[0].flipMean, 0.0);
}

// Float layers `names` (each 4x4 of `value`) in one EXR.
std::string writeFloatLayers(const TempDir& dir, const std::string& file, const std::vector<std::string>& names,
                             float value = 0.5f) {
    const Image<float> image(4, 4, value);
    std::vector<ExrLayer> layers;
    for (const std::string& name : names) layers.push_back({name, &image});
    writeExr(dir.file(file), layers, {});
    return dir.file(file);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A layer of the reference that the test lacks fails the diff (exit 1), named in the verdict and
// in the JSON; the layers present in both are still compared and pass.
TEST(DiffMissing, ReferenceLayerMissingFromTheTestFails) {
    TempDir dir;
    const std::string ref = writeFloatLayers(dir, "ref.exr", {"depth", "view_depth", "skin_mask"});
    const std::string test = writeFloatLayers(dir, "test.exr", {"depth"});
    DiffOptions o = options(test, ref);
    o.jsonOut = dir.file("d.json");
    const DiffReport report = diffImages(o);
    EXPECT_FALSE(report.pass);
    ASSERT_EQ(report.layers.size(), 1u);
    EXPECT_TRUE(report.layers[0].pass);
    EXPECT_EQ(report.missingLayers, (std::vector<std::string>{"skin_mask", "view_depth"})) << "in the file's (sorted) order";
    EXPECT_TRUE(report.skippedLayers.empty());
    EXPECT_TRUE(contains(report.summary, "diff: FAIL: 1 layer compared, all within tolerance; 2 layers missing from the test: "
                                         "skin_mask, view_depth"))
        << report.summary;
    EXPECT_EQ(runDiff(o), 1);
    const std::string json = readFile(o.jsonOut);
    EXPECT_TRUE(contains(json, "\"missingLayers\": [\n    \"skin_mask\",\n    \"view_depth\"\n  ]")) << json;
    EXPECT_TRUE(contains(json, "\"pass\": false")) << json;
}

// --allow-missing: the missing layers are skipped, listed as such, and the verdict covers the
// layers present in both (here: passes; a failing shared layer still fails).
TEST(DiffMissing, AllowMissingSkipsAndListsThem) {
    TempDir dir;
    const std::string ref = writeFloatLayers(dir, "ref.exr", {"depth", "view_depth"});
    DiffOptions o = options(writeFloatLayers(dir, "test.exr", {"depth"}), ref);
    o.allowMissing = true;
    o.jsonOut = dir.file("d.json");
    const DiffReport report = diffImages(o);
    EXPECT_TRUE(report.pass) << report.summary;
    EXPECT_EQ(report.missingLayers, std::vector<std::string>{"view_depth"});
    EXPECT_EQ(report.skippedLayers, std::vector<std::string>{"view_depth"});
    EXPECT_TRUE(contains(report.summary, "diff: PASS: 1 layer compared, all within tolerance; 1 skipped (missing from the "
                                         "test, allowed): view_depth"))
        << report.summary;
    EXPECT_EQ(runDiff(o), 0);
    EXPECT_TRUE(contains(readFile(o.jsonOut), "\"skippedLayers\": [\n    \"view_depth\"\n  ]")) << readFile(o.jsonOut);
    o.test = writeFloatLayers(dir, "off.exr", {"depth"}, 0.75f);
    EXPECT_FALSE(diffImages(o).pass) << "the layers present in both must still pass";
}

// The tolerance file's "allowMissing" allows one layer to be missing, not the others.
TEST(DiffMissing, ToleranceFileAllowsOneLayerToBeMissing) {
    TempDir dir;
    const std::string ref = writeFloatLayers(dir, "ref.exr", {"depth", "triangle_id", "view_depth"});
    DiffOptions o = options(writeFloatLayers(dir, "test.exr", {"depth", "view_depth"}), ref);
    o.tolerancesFile = dir.file("tol.json");
    writeFileAtomic(o.tolerancesFile, R"({"layers": {"triangle_id": {"allowMissing": true}}})");
    const DiffReport report = diffImages(o);
    EXPECT_TRUE(report.pass) << report.summary;
    EXPECT_EQ(report.skippedLayers, std::vector<std::string>{"triangle_id"});
    o.test = writeFloatLayers(dir, "test2.exr", {"depth"});
    const DiffReport stricter = diffImages(o);
    EXPECT_FALSE(stricter.pass);
    EXPECT_TRUE(contains(stricter.summary, "1 layer missing from the test: view_depth")) << stricter.summary;
    EXPECT_TRUE(contains(stricter.summary, "1 skipped (missing from the test, allowed): triangle_id")) << stricter.summary;
    writeFileAtomic(o.tolerancesFile, R"({"layers": {"triangle_id": {"allowMissing": 1}}})");
    EXPECT_THROW(diffImages(o), InputError) << "allowMissing is a boolean";
}

// Layers only the test has are reported and do not fail.
TEST(DiffMissing, TestOnlyLayersAreReportedNotFailed) {
    TempDir dir;
    const DiffOptions o = options(writeFloatLayers(dir, "test.exr", {"depth", "debug"}), writeFloatLayers(dir, "ref.exr", {"depth"}));
    const DiffReport report = diffImages(o);
    EXPECT_TRUE(report.pass) << report.summary;
    EXPECT_EQ(report.testOnlyLayers, std::vector<std::string>{"debug"});
    EXPECT_TRUE(contains(report.summary, "; 1 only in the test (not compared): debug")) << report.summary;
}

// --layer: only the chosen layers must be in both. A chosen layer the test lacks fails (exit 1);
// one the reference lacks is trouble (InputError, exit 2); --allow-missing skips the first.
TEST(DiffMissing, ChosenLayersMustBeInBoth) {
    TempDir dir;
    const std::string ref = writeFloatLayers(dir, "ref.exr", {"depth", "view_depth"});
    DiffOptions o = options(writeFloatLayers(dir, "test.exr", {"depth"}), ref);
    o.layers = {"depth"};
    EXPECT_TRUE(diffImages(o).pass) << "view_depth was not chosen";
    o.layers = {"depth", "view_depth"};
    const DiffReport report = diffImages(o);
    EXPECT_FALSE(report.pass);
    EXPECT_EQ(report.missingLayers, std::vector<std::string>{"view_depth"});
    EXPECT_EQ(runDiff(o), 1);
    o.allowMissing = true;
    EXPECT_TRUE(diffImages(o).pass);
    o.layers = {"depth", "skin_mask"};
    try {
        diffImages(o);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_TRUE(contains(e.what(), "ref.exr: the reference has no layer 'skin_mask' (available: depth, view_depth)")) << e.what();
    }
}

// A diff that compares no layer never passes: a test sharing no layer with the reference fails
// (exit 1, naming what is missing), and so does one whose every layer was skipped.
TEST(DiffMissing, NothingComparedFails) {
    TempDir dir;
    DiffOptions o = options(writeFloatLayers(dir, "test.exr", {"colour"}), writeFloatLayers(dir, "ref.exr", {"depth", "view_depth"}));
    const DiffReport report = diffImages(o);
    EXPECT_FALSE(report.pass);
    EXPECT_TRUE(report.layers.empty());
    EXPECT_TRUE(contains(report.summary, "diff: FAIL: no layer compared; 2 layers missing from the test: depth, view_depth; "
                                         "1 only in the test (not compared): colour"))
        << report.summary;
    EXPECT_EQ(runDiff(o), 1);
    o.allowMissing = true;
    const DiffReport skipped = diffImages(o);
    EXPECT_FALSE(skipped.pass) << "every layer skipped is no pass";
    EXPECT_EQ(skipped.skippedLayers.size(), 2u);
    EXPECT_TRUE(contains(skipped.summary, "diff: FAIL: no layer compared; 2 skipped")) << skipped.summary;
    o.layers = {"depth"};
    EXPECT_FALSE(diffImages(o).pass) << "the one chosen layer skipped";
}

// A tolerance entry naming a layer of neither file is reported (a typo shows), not failed: one
// tolerance file serves jobs and presets with other layers.
TEST(DiffMissing, UnusedToleranceEntriesAreReported) {
    TempDir dir;
    const std::string ref = writeFloatLayers(dir, "ref.exr", {"depth"});
    DiffOptions o = options(ref, ref);
    o.tolerancesFile = dir.file("tol.json");
    writeFileAtomic(o.tolerancesFile, R"({"layers": {"depth": {"shift": 1}, "dpeth": {"shift": 1}}})");
    const DiffReport report = diffImages(o);
    EXPECT_TRUE(report.pass);
    EXPECT_EQ(report.unusedTolerances, std::vector<std::string>{"dpeth"});
}

// Images without layers keep working: a PNG stands for an EXR's final image (the EXR's other
// layers are not expected of it), two PNGs compare as "image", and an EXR test without `final`
// against a PNG reference lacks the final image it stands for.
TEST(DiffMissing, PlainImagesStandForTheFinalImage) {
    TempDir dir;
    const Image<Rgba8> finalImage(4, 4, Rgba8{10, 20, 30, 255});
    const Image<float> depth(4, 4, 0.5f);
    const ExrLayer layers[] = {{"depth", &depth}, {"final", &finalImage}};
    writeExr(dir.file("ref.exr"), layers, {});
    writePng(dir.file("final.png"), finalImage);
    const DiffReport png = diffImages(options(dir.file("final.png"), dir.file("ref.exr")));
    EXPECT_TRUE(png.pass) << png.summary;
    ASSERT_EQ(png.layers.size(), 1u);
    EXPECT_EQ(png.layers[0].layer, "final");
    EXPECT_TRUE(png.missingLayers.empty());
    EXPECT_TRUE(diffImages(options(dir.file("ref.exr"), dir.file("final.png"))).pass);
    EXPECT_TRUE(diffImages(options(dir.file("final.png"), dir.file("final.png"))).pass);
    const DiffReport noFinal = diffImages(options(writeFloatLayers(dir, "nofinal.exr", {"depth", "view_depth"}), dir.file("final.png")));
    EXPECT_FALSE(noFinal.pass);
    EXPECT_EQ(noFinal.missingLayers, std::vector<std::string>{"final"});
}

// An EXR of plain R, G, B (and A) channels, no layer prefix: each channel is a layer of its own
// name, so the same file passes and one without A lacks the reference's layer A.
TEST(DiffMissing, PlainRgbaExrChannelsAreLayers) {
    TempDir dir;
    const auto write = [&](const std::string& name, Imf::RgbaChannels channels) {
        std::vector<Imf::Rgba> pixels(16, Imf::Rgba(0.25f, 0.5f, 0.75f, 1.0f));
        Imf::RgbaOutputFile file(dir.file(name).c_str(), 4, 4, channels);
        file.setFrameBuffer(pixels.data(), 1, 4);
        file.writePixels(4);
        return dir.file(name);
    };
    const std::string rgba = write("rgba.exr", Imf::WRITE_RGBA), rgb = write("rgb.exr", Imf::WRITE_RGB);
    const DiffReport same = diffImages(options(rgba, rgba));
    EXPECT_TRUE(same.pass) << same.summary;
    EXPECT_EQ(same.layers.size(), 4u);
    const DiffReport noAlpha = diffImages(options(rgb, rgba));
    EXPECT_FALSE(noAlpha.pass);
    EXPECT_EQ(noAlpha.missingLayers, std::vector<std::string>{"A"});
    EXPECT_TRUE(diffImages(options(rgba, rgb)).pass) << "A only in the test is informational";
}

}  // namespace
}  // namespace ohref::ref
