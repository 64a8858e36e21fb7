#include "ref/verify/html_report.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/output.h"
#include "tests/support/report_data.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace ohref::ref {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;


// Two 8×8 EXRs whose hdr_color agrees and whose final differs in one pixel.
void writePair(const fs::path& test, const fs::path& ref) {
    raster::Image<raster::Rgba16f> hdr(8, 8);
    raster::Image<raster::Rgba8> ldr(8, 8);
    for (raster::Rgba8& p : ldr.pixels) p = {10, 20, 30, 255};
    const ExrLayer refLayers[] = {{"hdr_color", &hdr}, {"final", &ldr}};
    writeExr(ref.string(), refLayers, {});
    ldr(3, 5) = {200, 20, 30, 255};
    const ExrLayer testLayers[] = {{"hdr_color", &hdr}, {"final", &ldr}};
    writeExr(test.string(), testLayers, {});
}

// `ohref diff --html`: passes in pipeline order, the first failing one named, the failing
// layer's images and pixel values beside the page, the tolerance that decided it.
TEST(HtmlReport, DiffPageNamesTheFirstFailingPassAndKeepsItsValues) {
    const testing::TempDir dir("html_report");
    writePair(dir.path() / "test.exr", dir.path() / "ref.exr");
    DiffOptions o;
    o.test = dir.file("test.exr");
    o.reference = dir.file("ref.exr");
    o.htmlDir = dir.file("html");
    const DiffReport report = diffImages(o);
    ASSERT_FALSE(report.pass);
    writeDiffHtml(o, report);
    EXPECT_EQ(readFile(dir.file("html/index.html")), kReportPageHtml);
    EXPECT_EQ(readFile(dir.file("html/report.js")), kReportPageJs);
    EXPECT_EQ(readFile(dir.file("html/report.css")), kReportPageCss);
    const Json data = testing::reportData(dir.path() / "html");
    ASSERT_EQ(data["scenes"].size(), 1u);
    const Json& scene = data["scenes"][0];
    EXPECT_EQ(scene["status"], "fail");
    EXPECT_EQ(scene["firstPass"], "blit");
    EXPECT_EQ(scene["firstLayer"], "final");
    ASSERT_EQ(scene["passes"].size(), 2u);
    EXPECT_EQ(scene["passes"][0]["name"], "forward");
    EXPECT_FALSE(scene["passes"][0]["changed"].get<bool>());
    EXPECT_EQ(scene["passes"][1]["name"], "blit");
    const Json& final = scene["passes"][1]["layers"][0];
    EXPECT_EQ(final["verdict"], "fail");
    EXPECT_EQ(final["kind"], "ldr");
    EXPECT_EQ(final["stats"]["worst"], Json::array({3, 5}));
    EXPECT_EQ(final["tolerance"]["rule"], "tolerance");
    EXPECT_EQ(final["tolerance"]["fail"], 0.0);
    for (const char* image : {"reference", "test", "heatmap"})
        EXPECT_TRUE(fs::is_regular_file(dir.path() / "html" / final["images"][image].get<std::string>())) << image;
    const std::string values = readFile((dir.path() / "html" / final["data"].get<std::string>()).string());
    EXPECT_EQ(values.rfind("ohrefReportData[\"s0/final\"] = ", 0), 0u) << values.substr(0, 80);
    EXPECT_NE(values.find("\"type\":\"u8\""), std::string::npos);
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"html", "ref.exr", "test.exr"})) << "no staging folder left";
}

// A report replaces an earlier report, never a folder of other files; an uncommitted one leaves nothing.
TEST(HtmlReport, FolderReplacesOnlyAnEarlierReport) {
    const testing::TempDir dir("html_report");
    fs::create_directories(dir.path() / "other");
    writeFileAtomic(dir.file("other/keep.txt"), "mine");
    EXPECT_THROW(HtmlReportFolder{dir.file("other")}, InputError);
    EXPECT_THROW(checkHtmlReportDir("--html", dir.file("other")), InputError);
    EXPECT_EQ(readFile(dir.file("other/keep.txt")), "mine");
    writeFileAtomic(dir.file("plain"), "a file");
    EXPECT_THROW(HtmlReportFolder{dir.file("plain")}, InputError);
    {
        HtmlReportFolder first(dir.file("html"));
        writeFileAtomic(first.staging() + "/report-data.js", "window.ohrefReport = {};\n");
        writeFileAtomic(first.staging() + "/old.txt", "old");
        first.commit();
    }
    {
        HtmlReportFolder second(dir.file("html/"));
        writeFileAtomic(second.staging() + "/report-data.js", "window.ohrefReport = {};\n");
        second.commit();
    }
    EXPECT_FALSE(fs::exists(dir.path() / "html" / "old.txt")) << "the earlier report is replaced whole";
    { HtmlReportFolder abandoned(dir.file("html")); }
    EXPECT_TRUE(fs::exists(dir.path() / "html" / "report-data.js"));
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"html", "other", "plain"}));
}

}  // namespace
}  // namespace ohref::ref
