#include "ref/verify/golden_html.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "tests/support/report_data.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

namespace ohref::ref {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;


// Two scenes of one small high-preset job, recorded by `golden update`; then the manifest's
// sss_blurred hash of the first is spoilt, so that scene differs from the sss pass on.
struct SpoiltGolden {
    testing::TempDir dir{"golden_html"};
    fs::path golden = dir.path() / "checkout" / "golden";
    SpoiltGolden() {
        fs::create_directories(golden / "jobs");
        writeFileAtomic((golden / "jobs/small.json").string(),
                        R"({ "output": { "width": 64, "height": 36 }, "quality": "high", "pose": { "clips": [] } })");
        GoldenManifest m{{{"first", "jobs/small.json", false, {}}, {"second", "jobs/small.json", false, {}}}};
        writeFileAtomic((golden / "manifest.json").string(), goldenManifestToJson(m));
        EXPECT_EQ(goldenUpdate(options()), 0);
        m = parseGoldenManifest(readFile((golden / "manifest.json").string()), "manifest.json");
        for (auto& [layer, hash] : m.scenes[0].layers)
            if (layer == "sss_blurred") hash = std::string(64, '0');
        writeFileAtomic((golden / "manifest.json").string(), goldenManifestToJson(m));
    }
    GoldenOptions options() const {
        GoldenOptions o;
        o.goldenDir = golden.string();
        o.print = [](const std::string&) {};
        return o;
    }
};

// Without --report the page keeps the render; the differing scene shows its first pass, the
// matching one is one line (no passes).
TEST(GoldenHtml, CheckWritesThePageWithTheRenderBesideIt) {
    const SpoiltGolden g;
    GoldenOptions o = g.options();
    o.htmlDir = g.dir.file("html");
    EXPECT_EQ(goldenCheck(o), 1);
    EXPECT_TRUE(fs::is_regular_file(g.dir.path() / "html" / "first.exr"));
    EXPECT_FALSE(fs::exists(g.dir.path() / "html" / "second.exr"));
    const Json page = testing::reportData(g.dir.path() / "html");
    ASSERT_EQ(page["scenes"].size(), 2u);
    EXPECT_EQ(page["summary"], "golden: 1 match, 1 differ, 0 skipped");
    const Json& first = page["scenes"][0];
    EXPECT_EQ(first["status"], "mismatch");
    EXPECT_EQ(first["firstPass"], "sss");
    EXPECT_EQ(first["firstLayer"], "sss_blurred");
    EXPECT_EQ(first["link"], "first.exr");
    for (const Json& pass : first["passes"])
        for (const Json& layer : pass["layers"]) {
            EXPECT_EQ(layer["verdict"], layer["name"] == "sss_blurred" ? "changed" : "unchanged") << layer["name"];
            EXPECT_EQ(layer["tolerance"]["rule"], "hash");
        }
    EXPECT_EQ(page["scenes"][1]["status"], "match");
    EXPECT_TRUE(page["scenes"][1]["passes"].empty());
}

// Merge: one page for the shards, each shard's render found beside its report (the report's "exr").
TEST(GoldenHtml, MergeWritesOnePageForAllShards) {
    const SpoiltGolden g;
    std::vector<std::string> reports;
    for (int i = 0; i < 2; ++i) {
        GoldenOptions o = g.options();
        o.shard = {i, 2};
        o.reportDir = g.dir.file("shard" + std::to_string(i) + "/report.json");
        goldenCheck(o);
        reports.push_back(o.reportDir);
    }
    EXPECT_NE(readFile(reports[0]).find("\"exr\": \"first.exr\""), std::string::npos);
    GoldenOptions merge = g.options();
    merge.htmlDir = g.dir.file("html");
    EXPECT_EQ(goldenMerge(reports, merge), 1);
    const Json page = testing::reportData(g.dir.path() / "html");
    ASSERT_EQ(page["scenes"].size(), 2u);
    EXPECT_EQ(page["scenes"][0]["test"], g.dir.file("shard0/first.exr"));
    EXPECT_EQ(page["scenes"][0]["link"], "../shard0/first.exr");
    EXPECT_EQ(page["scenes"][0]["firstPass"], "sss");
    EXPECT_EQ(page["scenes"][1]["status"], "match");
}

// A report's "exr" is a file name beside it, never a path that leads elsewhere.
TEST(GoldenHtml, ReportExrMustBeAFileNameBesideIt) {
    const std::string report = R"({"manifest": "m", "manifestSha256": "x", "shard": {"index": 0, "count": 1}, "selectedCount": 1,
        "selected": ["a"], "scenes": [{"name": "a", "position": 0, "status": "mismatch", "firstPass": "sss",
        "changedLayers": ["sss_blurred"], "message": "m", "exr": "../elsewhere/a.exr"}]})";
    EXPECT_THROW(parseGoldenReport(report, "out/report.json"), InputError);
}

}  // namespace
}  // namespace ohref::ref
