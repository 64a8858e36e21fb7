// tests/html_report_browser_test.cpp: the web page report of `ohref golden check --html DIR`
// (ref/verify/html_report.h) opened from file:// in headless Chromium
// (backends/webgl/check_report.mjs, playwright-core): a golden scene recorded, then checked with
// the bloom pass's contribution taken away (intensity 0, so the HDR after bloom is the HDR
// before it, as a backend that skips the pass gives), must show bloom as the first divergent
// pass, decode every thumbnail, show the test image in the swipe view and read back, under the
// pointer, the very values of both EXRs. The screenshots stay in the test's folder and, when
// OHREF_ARTIFACT_DIR is set, are copied there. Skipped, saying why, without Chromium, node or
// backends/webgl/node_modules.
#include "ref/verify/diff.h"
#include "tests/support/chromium.h"
#include "tests/support/report_data.h"
#include "tests/support/run_ohref.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ohref::ref {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string& kWebgl = testing::kWebglDir;

std::string readText(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// The command's stdout.
std::string capture(const std::string& command) {
    std::string out;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return out;
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
    ::pclose(pipe);
    return out;
}

std::vector<double> pixel(const std::string& exr, const std::string& layer, int x, int y) {
    const ImageFile file = loadImageFile(exr);
    for (const ImageLayer& l : file.layers)
        if (l.name == layer) {
            const std::size_t nc = l.channels.size(), i = (static_cast<std::size_t>(y) * l.width + x) * nc;
            return {l.values.begin() + static_cast<long>(i), l.values.begin() + static_cast<long>(i + nc)};
        }
    ADD_FAILURE() << exr << " has no layer " << layer;
    return {};
}

TEST(HtmlReportBrowser, FirstDivergentPassShownFirstAndTheSwipeShowsTheTest) {
    const std::string missing = testing::chromiumMissing();
    if (!missing.empty()) {
        std::fprintf(stderr, "HtmlReportBrowser: skipped: %s\n", missing.c_str());
        GTEST_SKIP() << missing;
    }
    testing::TempDir dir("html_report_browser");
    const fs::path golden = dir.path() / "golden", html = dir.path() / "html";
    fs::create_directories(golden / "jobs");
    fs::copy_file(fs::path(OHREF_SOURCE_DIR) / "golden/jobs/human_high.json", golden / "jobs/human_high.json");
    {
        std::ofstream(golden / "manifest.json")
            << R"({"scenes": [{"name": "human_high", "job": "jobs/human_high.json", "needsShared": false, "layers": {}}]})";
    }
    const auto update = ohref::testing::runOhref("golden update --golden '" + golden.string() + "'");
    ASSERT_EQ(update.exitCode, 0) << update.output;
    Json job = Json::parse(readText(golden / "jobs/human_high.json"));
    job["bloom"]["intensity"] = 0.0;
    std::ofstream(golden / "jobs/human_high.json") << job.dump(2);

    const auto check = ohref::testing::runOhref("golden check --golden '" + golden.string() + "' --html '" + html.string() + "'");
    ASSERT_EQ(check.exitCode, 1) << check.output;
    EXPECT_NE(check.output.find("first divergent pass: bloom"), std::string::npos) << check.output;
    EXPECT_TRUE(fs::is_regular_file(html / "human_high.exr")) << "the render stays beside the page without --report";
    for (const std::string& name : dir.entries()) EXPECT_EQ(name.find(".tmp-"), std::string::npos) << name;

    // The pixel to read: the first changed layer's worst, where reference and test differ.
    const Json data = testing::reportData(html);
    ASSERT_EQ(data["scenes"].size(), 1u);
    const Json& scene = data["scenes"][0];
    EXPECT_EQ(scene["firstPass"], "bloom");
    ASSERT_EQ(scene["firstLayer"], "hdr_bloom");
    int x = -1, y = -1;
    for (const Json& pass : scene["passes"])
        for (const Json& layer : pass["layers"])
            if (layer["name"] == "hdr_bloom") x = layer["stats"]["worst"][0], y = layer["stats"]["worst"][1];
    ASSERT_GE(x, 0);

    const fs::path shot = dir.path() / "report.png";
    const std::string command = "node '" + kWebgl + "/check_report.mjs' '" + html.string() + "' --screenshot '" + shot.string() +
                                "' --pixel " + std::to_string(x) + "," + std::to_string(y);
    const std::string output = capture(command);
    const Json seen = Json::parse(output, nullptr, false);
    ASSERT_FALSE(seen.is_discarded()) << command << "\n" << output;
    ASSERT_FALSE(seen.contains("error")) << seen.dump(2);
    EXPECT_TRUE(seen["consoleErrors"].empty()) << seen["consoleErrors"].dump(2);
    EXPECT_EQ(seen["firstScene"], "human_high");
    EXPECT_EQ(seen["firstPass"], "bloom") << "the first divergent pass is the one shown first";
    EXPECT_EQ(seen["firstPassLayer"], "hdr_bloom");
    EXPECT_GT(seen["images"].get<int>(), 20);
    EXPECT_EQ(seen["decoded"], seen["images"]) << "every thumbnail decodes";
    const Json& swipe = seen["swipe"];
    EXPECT_EQ(swipe["mode"], "swipe");
    EXPECT_TRUE(swipe["testVisible"].get<bool>());
    EXPECT_EQ(swipe["testSrc"], "img/s0/hdr_bloom-test.png");
    EXPECT_EQ(swipe["testNaturalWidth"], 320);
    EXPECT_NE(swipe["clip"].get<std::string>().find("30%"), std::string::npos) << swipe["clip"];

    // The readout: both EXRs' values at the pixel, read by the page from its own data.
    const Json& readout = seen["readout"];
    EXPECT_EQ(readout["x"], x);
    EXPECT_EQ(readout["y"], y);
    const std::vector<double> test = pixel((html / "human_high.exr").string(), "hdr_bloom", x, y);
    const std::vector<double> ref = pixel((golden / "refs/human_high.exr").string(), "hdr_bloom", x, y);
    ASSERT_EQ(readout["test"].size(), test.size()) << readout.dump();
    ASSERT_EQ(readout["reference"].size(), ref.size()) << readout.dump();
    for (std::size_t c = 0; c < test.size(); ++c) {
        EXPECT_EQ(readout["test"][c].get<double>(), test[c]) << "channel " << c;
        EXPECT_EQ(readout["reference"][c].get<double>(), ref[c]) << "channel " << c;
    }
    EXPECT_NE(test, ref) << "the worst pixel of a changed layer differs";

    ASSERT_GT(fs::file_size(shot), 0u);
    if (const char* artifacts = std::getenv("OHREF_ARTIFACT_DIR"); artifacts && *artifacts) {
        fs::create_directories(artifacts);
        for (const char* name : {"report.png", "report-viewer.png"})
            fs::copy_file(dir.path() / name, fs::path(artifacts) / (std::string("html_report_") + name),
                          fs::copy_options::overwrite_existing);
    }
}

}  // namespace
}  // namespace ohref::ref
