// The implementation probe (probe.h): its inputs are the shaders' constants, its classification
// turns read-backs into the profile they show, and on this machine's llvmpipe it measures the
// profile shipped as profiles/llvmpipe.json.
#include "backends/gles/probe.h"

#include "backends/gles/egl_context.h"
#include "backends/gles/shaders.h"
#include "ref/io/error.h"
#include "ref/io/input_file.h"
#include "tests/support/chromium.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <regex>
#include <string>

namespace ohref::gles {
namespace {

// The uint constants of `array` in the shader text, in order.
std::vector<std::uint32_t> shaderConstants(const std::string& text, const std::string& array) {
    const std::size_t at = text.find("const uint " + array + "[");
    EXPECT_NE(at, std::string::npos) << array;
    const std::size_t end = text.find(';', at);
    const std::string body = text.substr(at, end - at);
    std::vector<std::uint32_t> out;
    const std::regex hex("0x([0-9A-Fa-f]{8})u");
    for (auto it = std::sregex_iterator(body.begin(), body.end(), hex); it != std::sregex_iterator(); ++it)
        out.push_back(static_cast<std::uint32_t>(std::stoul((*it)[1].str(), nullptr, 16)));
    return out;
}

TEST(GlesProbe, InputsAreTheShadersConstants) {
    const std::vector<std::uint32_t> half = shaderConstants(shaders::kProbeStoreFragment, "kHalf");
    ASSERT_EQ(half.size(), 16u);
    for (int i = 0; i < 16; ++i) EXPECT_EQ(half[i], std::bit_cast<std::uint32_t>(kProbeHalfValues[i])) << i;
    const std::vector<std::uint32_t> unorm = shaderConstants(shaders::kProbeStoreFragment, "kUnorm");
    ASSERT_EQ(unorm.size(), 8u);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(unorm[i], std::bit_cast<std::uint32_t>(kProbeUnormValues[i])) << i;
}

// Read-backs of an implementation that does what `store`, `bits` and the rest say, made here
// from ohref's own rules (the interpolation from corners snapped to `bits`).
ProbeReadback synthetic(const raster::HalfStore& store, raster::Unorm8Rounding unorm8, int bits, bool floatDepth) {
    ProbeReadback p;
    p.renderer = "synthetic";
    p.subPixelBitsQuery = bits;
    for (float v : kProbeHalfValues) p.halfStore.push_back(raster::halfBitsToFloat(raster::floatToHalfBits(v, store)));
    for (float v : kProbeUnormValues) p.unorm8Store.push_back(raster::toUnorm8(v, unorm8));
    for (int r = 0; r < 6; ++r) p.coverage.push_back(bits < r + 4 ? 1 : 0);
    p.interpolation.assign(8 * 8 * 2, std::numeric_limits<float>::quiet_NaN());
    p.depthColumns.assign(8, floatDepth ? 1 : 0);
    return p;
}

TEST(GlesProbe, ClassifiesTheReadBacksOfEachRule) {
    const raster::HalfStore reference{};
    ref::Profile p = classifyProbe(synthetic(reference, raster::Unorm8Rounding::NearestTiesUp, 8, false), "r", "test");
    EXPECT_TRUE(p.isReference());
    EXPECT_EQ(p.recorded["fp16StoreValuesAsEmulated"], "16 of 16");

    const raster::HalfStore swiftshader{raster::HalfRounding::NearestEven, raster::HalfOverflow::InfinityOrNaN,
                                        raster::HalfOverflow::NaN, false};
    p = classifyProbe(synthetic(swiftshader, raster::Unorm8Rounding::NearestTiesEven, 4, true), "s", "test");
    EXPECT_EQ(p.halfStore, swiftshader);
    EXPECT_EQ(p.unorm8, raster::Unorm8Rounding::NearestTiesEven);
    EXPECT_EQ(p.subPixelBits, 4);
    EXPECT_EQ(p.depth, raster::DepthStorage::Float32);
    EXPECT_EQ(p.recorded["fp16StoreValuesAsEmulated"], "16 of 16");

    const raster::HalfStore other{raster::HalfRounding::TowardZero, raster::HalfOverflow::Infinity,
                                  raster::HalfOverflow::Saturate, true};
    p = classifyProbe(synthetic(other, raster::Unorm8Rounding::NearestTiesUp, 6, false), "o", "test");
    EXPECT_EQ(p.halfStore, other);
    EXPECT_EQ(p.subPixelBits, 6);
    EXPECT_EQ(p.depth, raster::DepthStorage::Unorm24);
}

TEST(GlesProbe, RefusesAStoreItCannotEmulate) {
    ProbeReadback p = synthetic({}, raster::Unorm8Rounding::NearestTiesUp, 8, false);
    p.halfStore[0] = 1.5f;  // neither rounding
    try {
        classifyProbe(p, "x", "test");
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("neither toward zero nor to nearest even"), std::string::npos) << e.what();
    }
}

TEST(GlesProbe, ReadBacksRoundTripAsJson) {
    ProbeReadback p = synthetic({}, raster::Unorm8Rounding::NearestTiesEven, 4, true);
    p.halfStore[9] = std::numeric_limits<float>::infinity();
    p.halfStore[10] = std::numeric_limits<float>::quiet_NaN();
    const ProbeReadback back = parseProbe(probeToJson(p), "readback.json");
    EXPECT_EQ(back.renderer, "synthetic");
    EXPECT_TRUE(std::isinf(back.halfStore[9]));
    EXPECT_TRUE(std::isnan(back.halfStore[10]));
    EXPECT_EQ(back.unorm8Store, p.unorm8Store);
    EXPECT_EQ(back.coverage, p.coverage);
    EXPECT_TRUE(back.filterRgba8.empty());
    try {
        parseProbe(R"({"renderer": "x", "subPixelBitsQuery": 4, "halfStore": [1, 2]})", "rb.json");
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "rb.json: /halfStore: expected 16 values, got 2");
    }
}

// On this machine's GL (llvmpipe in CI): the probe measures the profile shipped for it.
TEST(GlesProbe, MeasuresTheShippedLlvmpipeProfile) {
    std::string why;
    if (!eglAvailable(&why)) GTEST_SKIP() << "no EGL display with OpenGL ES 3.0 here: " << why;
    EglContext context;
    if (context.renderer().find("llvmpipe") == std::string::npos)
        GTEST_SKIP() << "not llvmpipe: " << context.renderer() << " (profiles/llvmpipe.json is llvmpipe's)";
    const ref::Profile measured = classifyProbe(runProbe(), "llvmpipe", "ohref-gles --probe");
    const ref::Profile shipped = ref::loadProfile("llvmpipe");
    EXPECT_EQ(measured.halfStore, shipped.halfStore);
    EXPECT_EQ(measured.subPixelBits, shipped.subPixelBits);
    EXPECT_EQ(measured.unorm8, shipped.unorm8);
    EXPECT_EQ(measured.depth, shipped.depth);
    EXPECT_EQ(measured.recorded["depthInterpolation"]["from"], shipped.recorded["depthInterpolation"]["from"]);
    EXPECT_EQ(measured.recorded["filterRgba8"]["weightBits"], shipped.recorded["filterRgba8"]["weightBits"]);
}

// In headless Chromium (WebGL 2 on SwiftShader): the page's probe (backends/webgl/probe.js) reads
// back what the shipped profiles/swiftshader.json says.
TEST(GlesProbe, WebglProbeMeasuresTheShippedSwiftShaderProfile) {
    const std::string missing = ref::testing::chromiumMissing();
    if (!missing.empty()) GTEST_SKIP() << missing;
    const ref::testing::TempDir dir("probe_webgl");
    const std::string readback = dir.file("readback.json");
    const std::string command = "node '" + ref::testing::kWebglDir + "/run.mjs' --page probe.html -o '" + readback + "' --quiet";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const ProbeReadback p = parseProbe(ref::readInputFile(readback, ref::kMaxJsonFileBytes, "a JSON file"), readback);
    if (p.renderer.find("SwiftShader") == std::string::npos) GTEST_SKIP() << "not SwiftShader: " << p.renderer;
    const ref::Profile measured = classifyProbe(p, "swiftshader", "run.mjs --page probe.html");
    const ref::Profile shipped = ref::loadProfile("swiftshader");
    EXPECT_EQ(measured.halfStore, shipped.halfStore);
    EXPECT_EQ(measured.subPixelBits, shipped.subPixelBits);
    EXPECT_EQ(measured.unorm8, shipped.unorm8);
    EXPECT_EQ(measured.depth, shipped.depth);
    EXPECT_EQ(measured.recorded["fp16StoreValuesAsEmulated"], "16 of 16");
}

}  // namespace
}  // namespace ohref::gles
