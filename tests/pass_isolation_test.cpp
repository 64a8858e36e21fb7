// tests/pass_isolation_test.cpp: `ohref passes`, `ohref pass` and `render --from`
// (docs/passes.md), end to end through the binary and files.
//
//  * Chaining: every pass of `ohref passes --json`, run one after the other with `ohref pass`, each
//    fed every input from the file the pass before wrote, reproduces `ohref render`'s buffers bit
//    for bit, at each preset (high with DoF on, so its passes are in the chain).
//  * `render --from bloom --inputs ref.exr` reproduces the reference.
//  * Inputs are used: FXAA of docs/algorithms.md §1.5's images A and B, the SSS blur of one bright skin
//    pixel (the §2.2 kernel spread by the step), the bloom chain of the §3.2 impulse.
//  * Bad input: exit 2, the message names the problem, nothing written.
#include "post/sss.h"
#include "raster/formats.h"
#include "ref/pose/cpu_phase.h"
#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "ref/io/output.h"
#include "ref/frame/pass_inputs.h"
#include "ref/pose/posed_vertices.h"
#include "tests/support/test_temp_dir.h"
#include "tests/support/buffer_file.h"
#include "tests/support/run_ohref.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace ohref::ref {
namespace {

using ohref::testing::runOhref;
using ref::testing::TempDir;

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

using ohref::testing::bufferBytes;
using ohref::testing::bytesOf;
using ohref::testing::loadBuffer;

// Runs every pass of the job alone, each input from the file of the pass that wrote it, and
// compares every output with the full render's.
void chainEveryPass(const std::string& jobJson) {
    TempDir dir("ohref_chain");
    const std::string jobPath = dir.file("job.json");
    writeText(jobPath, jobJson);
    const Job job = loadJob(jobPath);
    ASSERT_EQ(runOhref("render " + jobPath + " -o " + dir.file("ref.exr") + " --quiet").exitCode, 0);

    const auto listing = runOhref("passes " + jobPath + " --json");
    ASSERT_EQ(listing.exitCode, 0) << listing.output;
    const nlohmann::json passes = nlohmann::json::parse(listing.output)["passes"];
    ASSERT_EQ(passes.size(), framePasses(job).size());

    std::map<std::string, std::string> fileOf;  // buffer → the file the pass that wrote it wrote
    std::vector<std::string> compared;          // the render's layers the chain reproduced
    for (const auto& pass : passes) {
        const std::string name = pass["name"];
        const bool vertices = name == "skinning";
        const std::string out = dir.file(name + (vertices ? ".ohpv" : ".exr"));
        std::string args = "pass " + name + " " + jobPath + " -o " + out + " --quiet";
        for (const std::string input : pass["inputs"]) {
            ASSERT_TRUE(fileOf.count(input)) << name << " reads " << input << " before any pass wrote it";
            args += " --input " + input + "=" + fileOf[input];
        }
        const auto r = runOhref(args);
        ASSERT_EQ(r.exitCode, 0) << args << "\n" << r.output;
        for (const std::string output : pass["outputs"]) {
            fileOf[output] = out;
            if (vertices) {
                // The render writes no vertex file: compare with the CPU phase run here.
                const LoadResult scene = loadScene(job.scene);
                const PosedVertexFile expected = posedVertices(runCpuPhase(scene.scene, job).posed);
                EXPECT_EQ(bufferBytes(out, output, job), bytesOf(BufferData(expected))) << output;
            } else {
                EXPECT_EQ(bufferBytes(out, output, job), bufferBytes(dir.file("ref.exr"), output, job))
                    << name << " → " << output << " differs from the render's";
                compared.push_back(output);
            }
        }
    }
    // Every layer of the render came out of some pass of the chain.
    std::vector<std::string> layers = exrLayerNames(dir.file("ref.exr"));
    std::sort(layers.begin(), layers.end());
    std::sort(compared.begin(), compared.end());
    EXPECT_EQ(compared, layers);
}

const char* kChainSize = R"("output": {"width": 96, "height": 54})";

TEST(PassIsolation, ChainingEveryPassReproducesTheRenderAtHighWithDof) {
    chainEveryPass(std::string("{") + kChainSize + R"(, "quality": "high", "dof": {"enabled": true, "focalDistance": 0.5, "focalRange": 0.1}})");
}

TEST(PassIsolation, ChainingEveryPassReproducesTheRenderAtMedium) {
    chainEveryPass(std::string("{") + kChainSize + R"(, "quality": "medium"})");
}

TEST(PassIsolation, ChainingEveryPassReproducesTheRenderAtLow) {
    chainEveryPass(std::string("{") + kChainSize + R"(, "quality": "low"})");
}

TEST(PassIsolation, RenderFromBloomOnTheReferenceReproducesIt) {
    TempDir dir("ohref_from");
    const std::string jobPath = dir.file("job.json");
    writeText(jobPath, R"({"output": {"width": 96, "height": 54}, "dof": {"enabled": true, "focalDistance": 0.5, "focalRange": 0.1}})");
    const Job job = loadJob(jobPath);
    ASSERT_EQ(runOhref("render " + jobPath + " -o " + dir.file("ref.exr") + " --quiet").exitCode, 0);
    const auto r = runOhref("render " + jobPath + " --from bloom --inputs " + dir.file("ref.exr") + " -o " + dir.file("from.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    // It says where its inputs came from, and it did not need the forward pass's colour.
    EXPECT_NE(r.output.find("hdr_sss from " + dir.file("ref.exr") + ":hdr_sss"), std::string::npos) << r.output;
    const std::vector<std::string> layers = exrLayerNames(dir.file("from.exr"));
    EXPECT_EQ(std::count(layers.begin(), layers.end(), "hdr_color"), 0);
    for (const char* layer : {"bloom_bright", "bloom_down_4", "bloom_up_1", "bloom", "hdr_bloom", "hdr_dof", "ldr_tonemap", "ldr_fxaa", "final"})
        EXPECT_EQ(bufferBytes(dir.file("from.exr"), layer, job), bufferBytes(dir.file("ref.exr"), layer, job)) << layer;
}

// docs/algorithms.md §1.5: FXAA of images A (32×16) and B (9×9) through `ohref pass fxaa`, at both presets.
TEST(PassIsolation, FxaaOfHandMadeImagesGivesTheAlgorithmsValues) {
    TempDir dir("ohref_fxaa");
    struct Probe {
        int x, y;
        float r;
    };
    const auto run = [&](const std::string& name, int w, int h, auto white, const std::vector<Probe>& probes) {
        raster::Image<raster::Rgba8> ldr(w, h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) ldr(x, y) = white(x, y) ? raster::Rgba8{255, 255, 255, 255} : raster::Rgba8{0, 0, 0, 0};
        writePng(dir.file(name + ".png"), ldr);
        for (const char* quality : {"high", "medium"}) {
            const std::string jobPath = dir.file(name + "_" + quality + ".json");
            writeText(jobPath, R"({"output": {"width": )" + std::to_string(w) + R"(, "height": )" + std::to_string(h) +
                                   R"(}, "quality": ")" + quality + "\"}");
            const std::string out = dir.file(name + "_" + quality + ".exr");
            const auto r = runOhref("pass fxaa " + jobPath + " --input ldr_tonemap=" + dir.file(name + ".png") + " -o " + out);
            ASSERT_EQ(r.exitCode, 0) << r.output;
            EXPECT_NE(r.output.find("ldr_tonemap from " + dir.file(name + ".png")), std::string::npos) << r.output;
            const auto fxaa = std::get<raster::Image<raster::Rgba8>>(loadBuffer(out, "ldr_fxaa", loadJob(jobPath)));
            for (const Probe& p : probes)
                EXPECT_EQ(fxaa(p.x, p.y).r, raster::toUnorm8(p.r)) << name << " " << quality << " (" << p.x << ", " << p.y << ")";
        }
    };
    run("a", 32, 16, [](int i, int j) { return (j + 0.5) < 6 + (i + 0.5) / 8; },
        {{4, 6, 0.605263f}, {3, 5, 0.981689f}, {16, 7, 0.949588f}, {12, 6, 1.0f}});
    run("b", 9, 9, [](int i, int) { return i == 4; }, {{4, 4, 0.588477f}, {3, 4, 0.050412f}, {5, 4, 0.050412f}});
}

// The SSS blur of one bright skin pixel, every pixel skin at one depth (so follow-surface never
// acts): each output pixel is Σᵢ wᵢ·hat(x + aᵢ·step − x₀), the §2.2 kernel spread by the step, and
// the centre keeps exactly w₀ when the step moves every other tap off it.
TEST(PassIsolation, SssBlurOfOneSkinPixelIsTheKernelScaledByTheStep) {
    TempDir dir("ohref_sss");
    for (const bool vertical : {false, true}) {
        const int w = vertical ? 16 : 720, h = vertical ? 720 : 16, x0 = w / 2, y0 = h / 2;
        // The step is finalStep·H with H the image height in both directions (§9.7): at this depth
        // it is about 64 px, so every tap but the centre is off it (|a|·64 ≥ 1.33 for 25 taps).
        const std::string jobPath = dir.file("job.json");
        writeText(jobPath, R"({"output": {"width": )" + std::to_string(w) + R"(, "height": )" + std::to_string(h) + "}}");
        const Job job = loadJob(jobPath);
        const float d2pw = post::sssDistanceToProjectionWindow(job.camera.fovYDegrees);
        const float depth = post::sssStepPx(job.sss.widthMetres, d2pw, 1.0f, h) / 64.0f;
        raster::Image<raster::Rgb16f> accum(w, h);
        raster::Image<float> viewDepth(w, h), skin(w, h);
        for (std::size_t i = 0; i < accum.pixels.size(); ++i) {
            accum.pixels[i] = {};
            viewDepth.pixels[i] = depth;
            skin.pixels[i] = 1.0f;
        }
        accum(x0, y0) = {raster::Half::fromFloat(1.0f), raster::Half::fromFloat(1.0f), raster::Half::fromFloat(1.0f)};
        const std::string in = dir.file("in.exr");
        const std::string source = vertical ? "sss_horizontal" : "sss_accum";
        writeExr(in, std::vector<ExrLayer>{{source, &accum}, {"view_depth", &viewDepth}, {"skin_mask", &skin}}, {});
        const std::string pass = vertical ? "sss_blur_v" : "sss_blur_h", out = dir.file(pass + ".exr");
        const auto r = runOhref("pass " + pass + " " + jobPath + " --input " + source + "=" + in + " --input view_depth=" + in +
                                " --input skin_mask=" + in + " -o " + out);
        ASSERT_EQ(r.exitCode, 0) << r.output;
        const auto blurred = std::get<raster::Image<raster::Rgb16f>>(loadBuffer(out, vertical ? "sss_blurred" : "sss_horizontal", job));

        const std::vector<glm::vec4> kernel = post::sssKernel(25);
        const float step = post::sssStepPx(job.sss.widthMetres, d2pw, depth, h);
        EXPECT_NEAR(blurred(x0, y0).r.toFloat(), 0.530605f, 1e-3f);  // docs/algorithms.md §2.2's 25-tap centre
        EXPECT_NEAR(blurred(x0, y0).g.toFloat(), 0.613514f, 1e-3f);
        EXPECT_NEAR(blurred(x0, y0).b.toFloat(), 0.739601f, 1e-3f);
        glm::dvec3 sum(0.0);
        for (int k = 0; k < (vertical ? h : w); ++k) {
            const int x = vertical ? x0 : k, y = vertical ? k : y0;
            glm::vec3 expected(0.0f);
            for (const glm::vec4& tap : kernel)
                expected += glm::vec3(tap) * std::max(0.0f, 1.0f - std::fabs(static_cast<float>(k - (vertical ? y0 : x0)) + tap.a * step));
            const raster::Rgb16f got = blurred(x, y);
            for (int c = 0; c < 3; ++c) {
                const float g = c == 0 ? got.r.toFloat() : c == 1 ? got.g.toFloat() : got.b.toFloat();
                EXPECT_NEAR(g, expected[c], 2e-3f * expected[c] + 1e-7f) << (vertical ? "v" : "h") << " pixel " << k << " channel " << c;
                sum[c] += g;
            }
            // Off the line through the impulse nothing moves.
            const raster::Rgb16f off = blurred(vertical ? x0 + 1 : k, vertical ? k : y0 + 1);
            EXPECT_EQ(off.r.toFloat(), 0.0f);
        }
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], 1.0, 3e-3) << "the kernel sums to 1, channel " << c;
    }
}

// docs/algorithms.md §3.2: a 64×64 source with one texel of 1 at (31, 31), offset 1 (radius 0), the
// additive chain: L4 holds 0.00390625 at (1, 1); Σ bloom = 3.976471304; bloom(31, 31) = 6.352087e-2.
TEST(PassIsolation, BloomChainOfTheImpulseGivesTheListedSums) {
    TempDir dir("ohref_bloom");
    const std::string jobPath = dir.file("job.json");
    writeText(jobPath, R"({"output": {"width": 64, "height": 64}, "bloom": {"threshold": 0.5, "intensity": 1, "radius": 0}})");
    const Job job = loadJob(jobPath);
    raster::Image<raster::Rgba16f> hdr(64, 64);
    for (auto& p : hdr.pixels) p = {};
    const raster::Half one = raster::Half::fromFloat(1.0f);
    hdr(31, 31) = {one, one, one, one};
    writeExr(dir.file("hdr.exr"), std::vector<ExrLayer>{{"impulse", &hdr}}, {});
    const auto r = runOhref("pass bloom " + jobPath + " --input hdr_sss=" + dir.file("hdr.exr") + ":impulse -o " + dir.file("bloom.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const auto l4 = std::get<raster::Image<raster::Rgba16f>>(loadBuffer(dir.file("bloom.exr"), "bloom_down_4", job));
    ASSERT_EQ(l4.width, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) EXPECT_EQ(l4(x, y).r.toFloat(), x == 1 && y == 1 ? 0.00390625f : 0.0f) << x << ", " << y;
    const auto bloom = std::get<raster::Image<raster::Rgba16f>>(loadBuffer(dir.file("bloom.exr"), "bloom", job));
    double sum = 0.0;
    for (const auto& p : bloom.pixels) sum += p.r.toFloat();
    EXPECT_NEAR(sum, 3.976471304, 3.976471304 * 2e-3);
    EXPECT_NEAR(bloom(31, 31).r.toFloat(), 6.352087e-2, 6.352087e-2 * 2e-3);
    // The composite adds intensity 1 · bloom to the impulse.
    const auto out = std::get<raster::Image<raster::Rgba16f>>(loadBuffer(dir.file("bloom.exr"), "hdr_bloom", job));
    EXPECT_NEAR(out(31, 31).r.toFloat(), 1.0f + bloom(31, 31).r.toFloat(), 1e-3f);
}

// Each bad input: exit 2, a message naming it, no output file.
TEST(PassIsolation, BadInputsAreExitTwoNamingThemAndWriteNothing) {
    TempDir dir("ohref_bad");
    const std::string jobPath = dir.file("job.json");
    writeText(jobPath, R"({"output": {"width": 32, "height": 16}})");
    raster::Image<raster::Rgba16f> small(16, 16);
    raster::Image<raster::Rgb16f> rgb(32, 16);
    raster::Image<float> mask(32, 16), depth(32, 16);
    for (auto& p : small.pixels) p = {};
    for (auto& p : rgb.pixels) p = {};
    for (float& v : mask.pixels) v = 0.5f;
    for (float& v : depth.pixels) v = 2.0f;
    writeExr(dir.file("small.exr"), std::vector<ExrLayer>{{"hdr_bloom", &small}}, {});
    writeExr(dir.file("rgb.exr"), std::vector<ExrLayer>{{"hdr_bloom", &rgb}}, {});
    writeExr(dir.file("mask.exr"), std::vector<ExrLayer>{{"skin_mask", &mask}, {"depth", &depth}}, {});
    // The header announces 5 primitives; the file ends there.
    writeText(dir.file("junk.ohpv"), std::string("OHPOSED\0\1\0\0\0\5\0\0\0", 16));
    const std::string out = dir.file("out.exr");
    struct Case {
        std::string args, says;
    };
    // J: the 32×16 job at high; L: the same at low.
    const std::vector<Case> cases = {
        {"pass nosuch J", "unknown pass nosuch"},
        {"pass sss_blur_h L", "does not run for this job (quality low"},
        {"pass tonemap J --input nosuch=" + dir.file("small.exr"), "unknown buffer nosuch"},
        {"pass tonemap J --input hdr_color=" + dir.file("small.exr"), "pass tonemap does not read hdr_color"},
        {"pass tonemap J --input hdr_bloom=" + dir.file("small.exr"), "is 16x16; hdr_bloom is 32x16"},
        {"pass tonemap J --input hdr_bloom=" + dir.file("rgb.exr"), "has channels R HALF, G HALF, B HALF; hdr_bloom is RGBA16F"},
        {"pass tonemap J --input hdr_bloom=" + dir.file("small.exr") + ":other", "no layer other"},
        {"pass tonemap J --input hdr_bloom=" + dir.file("missing.exr"), "missing.exr: cannot read"},
        {"pass sss_blur_h J --input skin_mask=" + dir.file("mask.exr"), "a mask holds 0 or 1"},
        {"pass sss_blur_h J --input view_depth=" + dir.file("rgb.exr") + ":hdr_bloom", "view_depth is R32F, read as channels Y FLOAT"},
        {"pass shadow J --input posed_vertices=" + dir.file("junk.ohpv"), "the header announces 5 primitives"},
        {"render J --from bloom --inputs " + dir.file("small.exr"), "reads hdr_sss, which the file lacks"},
        {"render J --inputs " + dir.file("small.exr"), "needs --from PASS"},
    };
    writeText(dir.file("low.json"), R"({"output": {"width": 32, "height": 16}, "quality": "low"})");
    for (const Case& c : cases) {
        std::string args = c.args;
        const std::size_t j = args.find(" J"), l = args.find(" L");
        if (j != std::string::npos) args.replace(j, 2, " " + jobPath);
        if (l != std::string::npos) args.replace(l, 2, " " + dir.file("low.json"));
        const auto r = runOhref(args + " -o " + out);
        EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.says), std::string::npos) << args << "\n" << r.output;
        EXPECT_FALSE(std::filesystem::exists(out)) << args;
    }
}

// The skinning pass's file, diffed and fed to a whole render (`render --input posed_vertices=`).
TEST(PassIsolation, PosedVertexFilesDiffAndDriveAWholeRender) {
    TempDir dir("ohref_posed");
    const std::string jobPath = dir.file("job.json");
    writeText(jobPath, R"({"output": {"width": 64, "height": 36}, "quality": "medium"})");
    const Job job = loadJob(jobPath);
    ASSERT_EQ(runOhref("pass skinning " + jobPath + " -o " + dir.file("a.ohpv") + " --quiet").exitCode, 0);
    PosedVertexFile moved = readPosedVertices(dir.file("a.ohpv"));
    moved.primitives[0].vertices[7 * kPosedFloatsPerVertex + 1] += 0.001f;  // vertex 7 of primitive 0 up by 1 mm
    writePosedVertices(dir.file("b.ohpv"), moved);

    auto r = runOhref("diff " + dir.file("a.ohpv") + " " + dir.file("a.ohpv"));
    EXPECT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("position max 0 mm"), std::string::npos) << r.output;
    r = runOhref("diff " + dir.file("b.ohpv") + " " + dir.file("a.ohpv") + " --fail 0.5 --json " + dir.file("d.json"));
    EXPECT_EQ(r.exitCode, 1) << r.output;
    EXPECT_NE(r.output.find("(worst: primitive 0 [node"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("] vertex 7)"), std::string::npos) << r.output;
    const nlohmann::json report = nlohmann::json::parse(std::ifstream(dir.file("d.json")));
    EXPECT_NEAR(report["positionMaxMm"].get<double>(), 1.0, 1e-3);
    EXPECT_EQ(runOhref("diff " + dir.file("b.ohpv") + " " + dir.file("a.ohpv") + " --fail 2").exitCode, 0);
    r = runOhref("diff " + dir.file("a.ohpv") + " " + dir.file("d.json"));
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.output.find("is not a posed vertex file, but the other is"), std::string::npos) << r.output;

    ASSERT_EQ(runOhref("render " + jobPath + " -o " + dir.file("ref.exr") + " --quiet").exitCode, 0);
    r = runOhref("render " + jobPath + " --input posed_vertices=" + dir.file("a.ohpv") + " -o " + dir.file("given.exr"));
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("posed_vertices from " + dir.file("a.ohpv")), std::string::npos) << r.output;
    for (const char* layer : {"shadow_depth", "triangle_id", "hdr_color", "final"})
        EXPECT_EQ(bufferBytes(dir.file("given.exr"), layer, job), bufferBytes(dir.file("ref.exr"), layer, job)) << layer;
}

// Every buffer `ohref passes` lists appears in render's EXR with the listed size and part layout,
// and the depth codes survive the trip through the EXR's float (all 2²⁴ of them).
TEST(PassIsolation, BufferDescriptionsMatchTheRendersLayersAndDepthRoundTrips) {
    for (std::uint32_t code = 0; code <= raster::kDepth24Max; ++code)
        ASSERT_EQ(raster::toDepth24(raster::fromDepth24(code)), code);
    TempDir dir("ohref_descs");
    const std::string jobPath = dir.file("job.json");
    writeText(jobPath, R"({"output": {"width": 64, "height": 36}, "quality": "low"})");
    const Job job = loadJob(jobPath);
    ASSERT_EQ(runOhref("render " + jobPath + " -o " + dir.file("ref.exr") + " --quiet").exitCode, 0);
    const std::vector<std::string> layers = exrLayerNames(dir.file("ref.exr"));
    std::vector<std::string> written;
    for (const PassDesc& p : framePasses(job))
        for (const std::string& b : p.outputs)
            if (b != "posed_vertices") {
                written.push_back(b);
                EXPECT_NE(std::find(layers.begin(), layers.end(), b), layers.end()) << b;
                const BufferData data = loadBuffer(dir.file("ref.exr"), b, job);  // checks the size and format too
                EXPECT_FALSE(bytesOf(data).empty()) << b;
            }
    EXPECT_EQ(written.size(), layers.size());
    EXPECT_EQ(findBuffer(frameBufferDescs(job), "final")->part, "canvas");  // low: the canvas is not the internal size
}

}  // namespace
}  // namespace ohref::ref
