#include "ref/golden.h"

#include "ref/atomic_file.h"
#include "ref/cpu_phase.h"
#include "ref/environment.h"
#include "ref/error.h"
#include "ref/frame_output.h"
#include "ref/ibl_cache.h"
#include "ref/job.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

namespace fs = std::filesystem;
using LayerHashes = std::vector<std::pair<std::string, std::string>>;

// A small high-preset job (SSS, bloom and FXAA run) that renders in well under a second.
constexpr const char* kSmallJob = R"({ "output": { "width": 96, "height": 54 }, "quality": "high", "pose": { "clips": [] } })";

// A temporary golden folder with jobs/small.json, removed at the end of the test.
struct TempGolden {
    fs::path dir;
    TempGolden() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = fs::temp_directory_path() / ("ohref-golden-" + std::to_string(::getpid()) + "-" + info->name());
        fs::remove_all(dir);
        fs::create_directories(dir / "jobs");
        writeFileAtomic((dir / "jobs" / "small.json").string(), kSmallJob);
    }
    ~TempGolden() { fs::remove_all(dir); }
    void writeManifest(const LayerHashes& layers, bool needsShared = false, const std::string& job = "jobs/small.json") const {
        GoldenManifest m;
        m.scenes.push_back({"small", job, needsShared, layers});
        writeFileAtomic((dir / "manifest.json").string(), goldenManifestToJson(m));
    }
    GoldenOptions options(std::vector<std::string>* lines = nullptr) const {
        GoldenOptions o;
        o.goldenDir = dir.string();
        o.reportDir = (dir / "report").string();
        o.print = [lines](const std::string& line) {
            if (lines) lines->push_back(line);
        };
        return o;
    }
};

// The small job's frame, rendered as goldenCheck renders it (same scene, same cached IBL).
const Frame& smallFrame() {
    static const Frame frame = [] {
        const Job job = parseJob(kSmallJob, "small.json");
        const LoadResult loaded = loadScene(job.scene);
        const auto ibl = iblForEnvironment(job.environment, loadEnvironment(job.environment)).maps;
        return renderFrame(loaded.scene, job, ibl.get());
    }();
    return frame;
}

// One half-float ulp up in the red channel of the centre pixel.
template <class Pixel>
void bumpOneUlp(raster::Image<Pixel>& image) {
    image(image.width / 2, image.height / 2).r.bits += 1;
}

// Every layer the frame writes belongs to a pass of kPasses (so a mismatch can always be named).
TEST(GoldenLayers, EveryFrameLayerHasAPassOfThePipeline) {
    const LayerHashes hashes = frameLayerHashes(smallFrame());
    ASSERT_FALSE(hashes.empty());
    for (const auto& [layer, hash] : hashes) {
        const std::string_view pass = goldenLayerPass(layer);
        EXPECT_TRUE(std::any_of(kPasses.begin(), kPasses.end(), [&](const PassInfo& p) { return p.name == pass; }))
            << layer << " -> \"" << pass << "\"";
        EXPECT_EQ(hash.size(), 64u) << layer;
    }
    const auto has = [&](const std::string& name) {
        return std::any_of(hashes.begin(), hashes.end(), [&](const auto& h) { return h.first == name; });
    };
    EXPECT_TRUE(has("shadow_depth"));
    EXPECT_TRUE(has("bloom_down_4"));
    EXPECT_TRUE(has("sss_blurred"));
    EXPECT_EQ(goldenLayerPass("hdr_color"), "forward");
    EXPECT_EQ(goldenLayerPass("triangle_id"), "raster");
    EXPECT_EQ(goldenLayerPass("hdr_bloom"), "bloom");
    EXPECT_EQ(goldenLayerPass("background_mask"), "dof");
    EXPECT_EQ(goldenLayerPass("final"), "blit");
}

// Hashes are of the pixel bytes: a one-ulp change in one buffer changes exactly that layer's hash.
TEST(GoldenLayers, OneUlpChangesOnlyThatLayersHash) {
    Frame changed = smallFrame();
    bumpOneUlp(changed.buffers.sssAccum);
    const GoldenDivergence d = compareGoldenLayers(frameLayerHashes(smallFrame()), frameLayerHashes(changed));
    EXPECT_EQ(d.changedLayers, std::vector<std::string>{"sss_accum"});
    EXPECT_EQ(d.firstPass, "forward");
}

// A layer the manifest lists but the render lacks (or the reverse) is a change of its pass.
TEST(GoldenLayers, MissingAndNewLayersCountAsChanges) {
    const LayerHashes expected = {{"hdr_color", std::string(64, 'a')}, {"ldr_fxaa", std::string(64, 'b')}};
    const LayerHashes actual = {{"hdr_color", std::string(64, 'a')}, {"shadow_depth", std::string(64, 'c')}};
    const GoldenDivergence d = compareGoldenLayers(expected, actual);
    EXPECT_EQ(d.changedLayers, (std::vector<std::string>{"shadow_depth", "ldr_fxaa"}));
    EXPECT_EQ(d.firstPass, "shadow");
}

// The manifest's JSON is deterministic and reads back as written.
TEST(GoldenManifestJson, RoundTripsAndIsStable) {
    GoldenManifest m;
    m.scenes.push_back({"b", "jobs/b.json", true, {{"hdr_color", std::string(64, '1')}, {"final", std::string(64, '2')}}});
    m.scenes.push_back({"a", "jobs/a.json", false, {}});
    const std::string text = goldenManifestToJson(m);
    const GoldenManifest back = parseGoldenManifest(text, "manifest.json");
    ASSERT_EQ(back.scenes.size(), 2u);
    EXPECT_EQ(back.scenes[0].name, "b");
    EXPECT_TRUE(back.scenes[0].needsShared);
    EXPECT_EQ(back.scenes[0].layers, m.scenes[0].layers);
    EXPECT_EQ(goldenManifestToJson(back), text);
    EXPECT_NE(text.find("\n  \"scenes\": [\n    {\n      \"name\": \"b\""), std::string::npos) << text;
}

// Bad manifests are errors naming the place.
TEST(GoldenManifestJson, RejectsBadEntries) {
    EXPECT_THROW(parseGoldenManifest("[]", "m.json"), InputError);
    EXPECT_THROW(parseGoldenManifest(R"({"scenes": [{"name": "a"}]})", "m.json"), InputError);
    EXPECT_THROW(parseGoldenManifest(R"({"scenes": [{"name": "a", "job": "j", "colour": 1}]})", "m.json"), InputError);
    EXPECT_THROW(parseGoldenManifest(R"({"scenes": [{"name": "a", "job": "j", "layers": {"final": "12"}}]})", "m.json"),
                 InputError);
    EXPECT_THROW(parseGoldenManifest(R"({"scenes": [{"name": "a", "job": "j"}, {"name": "a", "job": "k"}]})", "m.json"),
                 InputError);
}

// goldenUpdate writes hashes and the references, and a check right after it matches.
TEST(GoldenCheck, UpdateThenCheckMatches) {
    const TempGolden g;
    g.writeManifest({});
    std::vector<std::string> lines;
    EXPECT_EQ(goldenUpdate(g.options(&lines)), 0);
    EXPECT_TRUE(fs::exists(g.dir / "refs" / "small.exr"));
    EXPECT_TRUE(fs::exists(g.dir / "refs" / "small.png"));
    const GoldenManifest m = parseGoldenManifest(readFile((g.dir / "manifest.json").string()), "manifest.json");
    ASSERT_EQ(m.scenes.size(), 1u);
    EXPECT_EQ(m.scenes[0].layers, frameLayerHashes(smallFrame()));
    lines.clear();
    EXPECT_EQ(goldenCheck(g.options(&lines)), 0);
    ASSERT_FALSE(lines.empty());
    EXPECT_NE(lines.front().find("small: ok"), std::string::npos) << lines.front();
    EXPECT_FALSE(fs::exists(g.dir / "report"));
}

// Issue 6: a one-ulp change in sss_blurred alone is found, and the first divergent pass is sss.
TEST(GoldenCheck, OneUlpInSssBlurredNamesSss) {
    const TempGolden g;
    Frame changed = smallFrame();
    bumpOneUlp(changed.buffers.sssBlurred);
    g.writeManifest(frameLayerHashes(changed));
    std::vector<std::string> lines;
    EXPECT_EQ(goldenCheck(g.options(&lines)), 1);
    const std::vector<GoldenSceneResult> r = goldenCheckScenes(g.options());
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].status, GoldenStatus::Mismatch);
    EXPECT_EQ(r[0].divergence.firstPass, "sss");
    EXPECT_EQ(r[0].divergence.changedLayers, std::vector<std::string>{"sss_blurred"});
    EXPECT_NE(r[0].message.find("first divergent pass: sss"), std::string::npos) << r[0].message;
    EXPECT_TRUE(fs::exists(g.dir / "report" / "small.exr"));
    EXPECT_TRUE(fs::exists(g.dir / "report" / "small.json"));
}

// Issue 6: when hdr_color and later layers differ, the earliest pass (forward) is named.
TEST(GoldenCheck, OneUlpInHdrColorNamesForwardBeforeLaterPasses) {
    const TempGolden g;
    Frame changed = smallFrame();
    bumpOneUlp(changed.buffers.hdrColor);
    bumpOneUlp(changed.buffers.hdrSss);
    changed.buffers.finalImage.pixels[0].g ^= 1;
    g.writeManifest(frameLayerHashes(changed));
    const std::vector<GoldenSceneResult> r = goldenCheckScenes(g.options());
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].status, GoldenStatus::Mismatch);
    EXPECT_EQ(r[0].divergence.firstPass, "forward");
    EXPECT_EQ(r[0].divergence.changedLayers, (std::vector<std::string>{"hdr_color", "hdr_sss", "final"}));
}

// A needsShared scene is skipped, saying so, when the shared folder is absent; the check passes.
TEST(GoldenCheck, NeedsSharedSceneSkippedWhenSharedAbsent) {
    const TempGolden g;
    writeFileAtomic((g.dir / "jobs" / "cesium.json").string(),
                    R"({ "scene": "../../../shared/assets/CesiumMan/CesiumMan.glb", "output": { "width": 96, "height": 54 } })");
    g.writeManifest({{"final", std::string(64, '0')}}, true, "jobs/cesium.json");
    GoldenOptions o = g.options();
    o.sharedDir = (g.dir / "no-such-shared").string();
    std::vector<std::string> lines;
    o.print = [&](const std::string& line) { lines.push_back(line); };
    EXPECT_EQ(goldenCheck(o), 0);
    ASSERT_GE(lines.size(), 1u);
    EXPECT_NE(lines[0].find("small: skipped (needs ../shared"), std::string::npos) << lines[0];
    EXPECT_NE(lines.back().find("1 skipped"), std::string::npos) << lines.back();

    // The default shared folder, <golden>/../../shared, is absent beside a temporary folder too.
    lines.clear();
    o.sharedDir.clear();
    EXPECT_EQ(goldenCheck(o), 0);
    ASSERT_GE(lines.size(), 1u);
    EXPECT_NE(lines[0].find("skipped"), std::string::npos) << lines[0];

    // update keeps a skipped scene's hashes and writes no reference for it.
    EXPECT_EQ(goldenUpdate(o), 0);
    const GoldenManifest m = parseGoldenManifest(readFile((g.dir / "manifest.json").string()), "manifest.json");
    ASSERT_EQ(m.scenes.size(), 1u);
    EXPECT_EQ(m.scenes[0].layers, (LayerHashes{{"final", std::string(64, '0')}}));
    EXPECT_FALSE(fs::exists(g.dir / "refs" / "small.exr"));
}

// An unknown scene name is an error listing the manifest's scenes.
TEST(GoldenCheck, UnknownSceneIsAnError) {
    const TempGolden g;
    g.writeManifest({});
    GoldenOptions o = g.options();
    o.scenes = {"nope"};
    EXPECT_THROW(goldenCheck(o), InputError);
}

// The committed golden/manifest.json parses and every job it names loads (no rendering).
TEST(GoldenSet, CommittedManifestAndJobsLoad) {
    std::string shared = OHREF_SHARED_DIR;
    const fs::path source = fs::path(shared).parent_path().parent_path();  // "<src>/../shared" -> "<src>"
    const fs::path golden = source / "golden";
    if (!fs::exists(golden / "manifest.json")) GTEST_SKIP() << "no " << (golden / "manifest.json");
    const GoldenManifest m = parseGoldenManifest(readFile((golden / "manifest.json").string()), "manifest.json");
    EXPECT_GE(m.scenes.size(), 10u);
    for (const GoldenScene& s : m.scenes) {
        EXPECT_NO_THROW(loadJob((golden / s.job).string())) << s.name;
        EXPECT_FALSE(s.layers.empty()) << s.name;
        if (!s.needsShared) {
            EXPECT_TRUE(fs::exists(golden / "refs" / (s.name + ".exr"))) << s.name;
            EXPECT_TRUE(fs::exists(golden / "refs" / (s.name + ".png"))) << s.name;
        }
    }
}

}  // namespace
}  // namespace ohref::ref
