#include "ref/verify/golden.h"

#include "ref/io/atomic_file.h"
#include "ref/pose/cpu_phase.h"
#include "ref/scene/environment.h"
#include "ref/io/error.h"
#include "ref/frame/frame_output.h"
#include "ref/frame/ibl_cache.h"
#include "ref/scene/job.h"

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

// A temporary golden folder with jobs/small.json, removed at the end of the test. It lies two
// levels below the test's own folder, as golden/ lies in a checkout, so that the default shared
// folder <golden>/../../shared is inside the test's folder too (and absent), wherever the
// temporary directory is.
struct TempGolden {
    fs::path root, dir;
    TempGolden() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        root = fs::temp_directory_path() / ("ohref-golden-" + std::to_string(::getpid()) + "-" + info->name());
        dir = root / "checkout" / "golden";
        fs::remove_all(root);
        fs::create_directories(dir / "jobs");
        writeFileAtomic((dir / "jobs" / "small.json").string(), kSmallJob);
    }
    ~TempGolden() { fs::remove_all(root); }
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

// Two scenes on the same file, one with "textures": "ktx2", in one run: each gets its own loaded
// scene (the renderer keeps one per file and load setting), so the KTX2 one has the hashes of its
// own frame, not the PNG scene's.
TEST(GoldenCheck, TheTexturesKeyGetsItsOwnLoadedScene) {
    const TempGolden g;
    const std::string ktx2Job =
        R"({ "output": { "width": 96, "height": 54 }, "quality": "high", "pose": { "clips": [] }, "textures": "ktx2" })";
    writeFileAtomic((g.dir / "jobs" / "small_ktx2.json").string(), ktx2Job);
    GoldenManifest m;
    m.scenes.push_back({"small", "jobs/small.json", false, {}});
    m.scenes.push_back({"small_ktx2", "jobs/small_ktx2.json", false, {}});
    writeFileAtomic((g.dir / "manifest.json").string(), goldenManifestToJson(m));
    EXPECT_EQ(goldenUpdate(g.options()), 0);
    const GoldenManifest written = parseGoldenManifest(readFile((g.dir / "manifest.json").string()), "manifest.json");
    ASSERT_EQ(written.scenes.size(), 2u);
    EXPECT_EQ(written.scenes[0].layers, frameLayerHashes(smallFrame()));
    const Job job = parseJob(ktx2Job, "small_ktx2.json");
    const LoadResult loaded = loadScene(job);
    const auto ibl = iblForEnvironment(job.environment, loadEnvironment(job.environment)).maps;
    EXPECT_EQ(written.scenes[1].layers, frameLayerHashes(renderFrame(loaded.scene, job, ibl.get())));
    EXPECT_NE(written.scenes[1].layers, written.scenes[0].layers);
}

// a one-ulp change in sss_blurred alone is found, and the first divergent pass is sss.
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

// when hdr_color and later layers differ, the earliest pass (forward) is named.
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

// A needsShared scene is skipped, saying so, when the shared folder is absent. Here it is the
// only scene, so nothing is rendered and the check fails (exit 1), saying why.
TEST(GoldenCheck, NeedsSharedSceneSkippedWhenSharedAbsent) {
    const TempGolden g;
    writeFileAtomic((g.dir / "jobs" / "cesium.json").string(),
                    R"({ "scene": "../../../shared/assets/CesiumMan/CesiumMan.glb", "output": { "width": 96, "height": 54 } })");
    g.writeManifest({{"final", std::string(64, '0')}}, true, "jobs/cesium.json");
    GoldenOptions o = g.options();
    o.sharedDir = (g.dir / "no-such-shared").string();
    std::vector<std::string> lines;
    o.print = [&](const std::string& line) { lines.push_back(line); };
    EXPECT_EQ(goldenCheck(o), 1);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_NE(lines[0].find("small: skipped (needs ../shared"), std::string::npos) << lines[0];
    EXPECT_NE(lines[1].find("golden: 0 match, 0 differ, 1 skipped (needs ../shared: " +
                            (g.dir / "no-such-shared" / "assets").string() + " is absent) ("),
              std::string::npos)
        << lines[1];
    EXPECT_EQ(lines[2], "golden: FAIL: no scene was rendered (its one scene was skipped): a check that compares nothing does not pass");

    // The default shared folder, <golden>/../../shared, is absent beside a temporary folder too.
    lines.clear();
    o.sharedDir.clear();
    EXPECT_EQ(goldenCheck(o), 1);
    ASSERT_GE(lines.size(), 1u);
    EXPECT_NE(lines[0].find("skipped"), std::string::npos) << lines[0];

    // update keeps a skipped scene's hashes and writes no reference for it.
    EXPECT_EQ(goldenUpdate(o), 0);
    const GoldenManifest m = parseGoldenManifest(readFile((g.dir / "manifest.json").string()), "manifest.json");
    ASSERT_EQ(m.scenes.size(), 1u);
    EXPECT_EQ(m.scenes[0].layers, (LayerHashes{{"final", std::string(64, '0')}}));
    EXPECT_FALSE(fs::exists(g.dir / "refs" / "small.exr"));
}

// When some scenes are skipped and the others match, the check passes (CI without ../shared),
// and the summary says how many were skipped and why.
TEST(GoldenCheck, SkippedScenesBesideMatchingOnesPass) {
    const TempGolden g;
    writeFileAtomic((g.dir / "jobs" / "cesium.json").string(),
                    R"({ "scene": "../../../shared/assets/CesiumMan/CesiumMan.glb", "output": { "width": 96, "height": 54 } })");
    GoldenManifest m;
    m.scenes.push_back({"small", "jobs/small.json", false, frameLayerHashes(smallFrame())});
    m.scenes.push_back({"cesium", "jobs/cesium.json", true, {{"final", std::string(64, '0')}}});
    writeFileAtomic((g.dir / "manifest.json").string(), goldenManifestToJson(m));
    std::vector<std::string> lines;
    GoldenOptions o = g.options(&lines);
    o.sharedDir = (g.dir / "no-such-shared").string();
    EXPECT_EQ(goldenCheck(o), 0);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_NE(lines[2].find("golden: 1 match, 0 differ, 1 skipped (needs ../shared: " +
                            (g.dir / "no-such-shared" / "assets").string() + " is absent) ("),
              std::string::npos)
        << lines[2];
    // Selecting only the skipped scene renders nothing: that fails.
    o.scenes = {"cesium"};
    EXPECT_EQ(goldenCheck(o), 1);
}

// A manifest without scenes is an error (exit 2) for check and update: a check of nothing would
// pass without checking anything.
TEST(GoldenCheck, EmptyManifestIsAnError) {
    const TempGolden g;
    writeFileAtomic((g.dir / "manifest.json").string(), goldenManifestToJson(GoldenManifest{}));
    try {
        goldenCheck(g.options());
        ADD_FAILURE() << "an empty manifest was checked";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("manifest.json: lists no scene"), std::string::npos) << e.what();
    }
    EXPECT_THROW(goldenUpdate(g.options()), InputError);
    GoldenOptions sharded = g.options();
    sharded.shard = Shard{0, 2};
    EXPECT_THROW(goldenCheck(sharded), InputError) << "an empty manifest is an error in every shard";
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

// six scenes whose statuses interleave (so each shard of 2 sees another mix): a, c
// and e match or skip, b, d and f differ in sss, forward and blit.
struct ShardedGolden {
    TempGolden g;
    ShardedGolden() {
        writeFileAtomic((g.dir / "jobs" / "cesium.json").string(),
                        R"({ "scene": "../../../shared/assets/CesiumMan/CesiumMan.glb", "output": { "width": 96, "height": 54 } })");
        Frame sss = smallFrame(), forward = smallFrame(), blit = smallFrame();
        bumpOneUlp(sss.buffers.sssBlurred);
        bumpOneUlp(forward.buffers.hdrColor);
        blit.buffers.finalImage.pixels[0].g ^= 1;
        GoldenManifest m;
        m.scenes.push_back({"a", "jobs/small.json", false, frameLayerHashes(smallFrame())});
        m.scenes.push_back({"b", "jobs/small.json", false, frameLayerHashes(sss)});
        m.scenes.push_back({"c", "jobs/cesium.json", true, {{"final", std::string(64, '0')}}});
        m.scenes.push_back({"d", "jobs/small.json", false, frameLayerHashes(forward)});
        m.scenes.push_back({"e", "jobs/small.json", false, frameLayerHashes(smallFrame())});
        m.scenes.push_back({"f", "jobs/small.json", false, frameLayerHashes(blit)});
        writeFileAtomic((g.dir / "manifest.json").string(), goldenManifestToJson(m));
    }
    // A check of shard `shard` writing its JSON report to `report` (relative to the golden folder).
    GoldenOptions options(const std::string& report, Shard shard = {}, std::vector<std::string>* lines = nullptr) const {
        GoldenOptions o = g.options(lines);
        o.sharedDir = (g.dir / "no-such-shared").string();
        o.reportDir = (g.dir / report).string();
        o.shard = shard;
        return o;
    }
    std::string path(const std::string& file) const { return (g.dir / file).string(); }
};

std::vector<std::string> mergeLines(const std::vector<std::string>& files, int* exitCode) {
    std::vector<std::string> lines;
    *exitCode = goldenMerge(files, [&](const std::string& line) { lines.push_back(line); });
    return lines;
}

std::string mergeError(const std::vector<std::string>& files) {
    try {
        goldenMerge(files, [](const std::string&) {});
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

// for N = 2, 4 and 7 (7 > 6 scenes: one shard is empty), the shard reports are disjoint,
// and merging them gives byte for byte the unsharded check's report, and the same lines and
// verdict from `golden merge`.
TEST(GoldenShard, MergeOfShardReportsIsTheUnshardedReport) {
    const ShardedGolden s;
    const std::vector<GoldenSceneResult> all = goldenCheckScenes(s.options("all.json"));
    ASSERT_EQ(all.size(), 6u);
    EXPECT_EQ(goldenSummary(all), "golden: 2 match, 3 differ, 1 skipped (needs ../shared: " +
                                      (s.g.dir / "no-such-shared" / "assets").string() + " is absent)");
    const std::string unsharded = readFile(s.path("all.json"));
    const GoldenReport allReport = parseGoldenReport(unsharded, "all.json");
    EXPECT_EQ(allReport.shard.count, 1);
    EXPECT_EQ(allReport.selectedCount, 6u);
    EXPECT_EQ(allReport.manifest, s.path("manifest.json"));
    ASSERT_EQ(allReport.scenes.size(), 6u);
    EXPECT_EQ(allReport.scenes[2].status, GoldenStatus::Skipped);
    EXPECT_EQ(allReport.scenes[3].divergence.firstPass, "forward");
    EXPECT_EQ(allReport.scenes[5].divergence.changedLayers, std::vector<std::string>{"final"});
    EXPECT_EQ(allReport.scenes[0].message, all[0].message);
    EXPECT_EQ(unsharded.find(" s)"), std::string::npos) << "the report holds no times:\n" << unsharded;
    // The mismatch EXRs go into the report file's folder.
    EXPECT_TRUE(fs::exists(s.g.dir / "b.exr"));
    EXPECT_TRUE(fs::exists(s.g.dir / "b.json"));
    int exitAll = -1;
    const std::vector<std::string> linesAll = mergeLines({s.path("all.json")}, &exitAll);
    EXPECT_EQ(exitAll, 1);
    ASSERT_EQ(linesAll.size(), 7u);
    EXPECT_EQ(linesAll.back(), goldenSummary(all));

    for (int count : {2, 4, 7}) {
        std::vector<GoldenReport> reports;
        std::vector<std::string> files;
        std::vector<std::string> seen;
        for (int index = count - 1; index >= 0; --index) {  // any order of files merges the same
            files.push_back(s.path("shard-" + std::to_string(index) + "-of-" + std::to_string(count) + ".json"));
            goldenCheckScenes(s.options(fs::path(files.back()).filename().string(), Shard{index, count}));
            reports.push_back(parseGoldenReport(readFile(files.back()), files.back()));
            for (const GoldenSceneResult& r : reports.back().scenes) seen.push_back(r.name);
        }
        std::sort(seen.begin(), seen.end());
        EXPECT_EQ(seen, (std::vector<std::string>{"a", "b", "c", "d", "e", "f"})) << count << " shards";
        EXPECT_EQ(goldenReportToJson(mergeGoldenReports(reports, files)), unsharded) << count << " shards";
        int exitCode = -1;
        EXPECT_EQ(mergeLines(files, &exitCode), linesAll) << count << " shards";
        EXPECT_EQ(exitCode, 1);
    }
}

// A shard checks only its scenes: shard 0/2 is a, c, e (match, skip, match) and passes, though
// shard 1/2 (b, d, f) differs; its report lists what it selected.
TEST(GoldenShard, ShardChecksOnlyItsScenes) {
    const ShardedGolden s;
    std::vector<std::string> lines;
    EXPECT_EQ(goldenCheck(s.options("s0.json", Shard{0, 2}, &lines)), 0);
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_NE(lines[0].find("golden: a: ok"), std::string::npos) << lines[0];
    EXPECT_NE(lines[1].find("golden: c: skipped"), std::string::npos) << lines[1];
    EXPECT_NE(lines.back().find("golden: 2 match, 0 differ, 1 skipped ("), std::string::npos) << lines.back();
    const GoldenReport r = parseGoldenReport(readFile(s.path("s0.json")), "s0.json");
    EXPECT_EQ(r.shard.index, 0);
    EXPECT_EQ(r.shard.count, 2);
    ASSERT_EQ(r.scenes.size(), 3u);
    EXPECT_EQ(r.scenes[2].name, "e");
    EXPECT_EQ(r.scenes[2].position, 4u);
    EXPECT_NE(readFile(s.path("s0.json")).find("\"selected\": [\n    \"a\",\n    \"c\",\n    \"e\"\n  ]"), std::string::npos);
    EXPECT_EQ(goldenCheck(s.options("s1.json", Shard{1, 2})), 1);
    int exitCode = -1;
    const std::vector<std::string> merged = mergeLines({s.path("s1.json"), s.path("s0.json")}, &exitCode);
    EXPECT_EQ(exitCode, 1);
    EXPECT_EQ(merged.back().rfind("golden: 2 match, 3 differ, 1 skipped (needs ../shared: ", 0), 0u) << merged.back();
    EXPECT_NE(mergeError({s.path("s0.json")}).find("no report of shard 1/2"), std::string::npos);
}

// An empty shard (7 shards of 6 scenes) passes on its own, saying so; so does a shard whose
// scenes were all skipped. The merge judges them together.
TEST(GoldenShard, EmptyShardPassesOnItsOwn) {
    const ShardedGolden s;
    std::vector<std::string> lines;
    EXPECT_EQ(goldenCheck(s.options("s6.json", Shard{6, 7}, &lines)), 0);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[1], "golden: shard 6/7 rendered no scene (no scene); `golden merge` of all the shards' reports gives the verdict");
    lines.clear();
    EXPECT_EQ(goldenCheck(s.options("s2.json", Shard{2, 7}, &lines)), 0) << "shard 2/7 holds only c, which is skipped";
    EXPECT_NE(lines.back().find("rendered no scene (its one scene was skipped)"), std::string::npos) << lines.back();
}

// Shards that together rendered no scene (every scene skipped) each pass, but their merge fails,
// saying why; an unsharded check of the same fails too.
TEST(GoldenShard, MergeOfShardsThatRenderedNothingFails) {
    const TempGolden g;
    writeFileAtomic((g.dir / "jobs" / "cesium.json").string(),
                    R"({ "scene": "../../../shared/assets/CesiumMan/CesiumMan.glb", "output": { "width": 96, "height": 54 } })");
    GoldenManifest m;
    m.scenes.push_back({"cesium", "jobs/cesium.json", true, {{"final", std::string(64, '0')}}});
    m.scenes.push_back({"fox", "jobs/cesium.json", true, {{"final", std::string(64, '1')}}});
    m.scenes.push_back({"robot", "jobs/cesium.json", true, {{"final", std::string(64, '2')}}});
    writeFileAtomic((g.dir / "manifest.json").string(), goldenManifestToJson(m));
    std::vector<std::string> files;
    for (int index = 0; index < 4; ++index) {  // shard 3/4 is empty
        GoldenOptions o = g.options();
        o.sharedDir = (g.dir / "no-such-shared").string();
        o.reportDir = (g.dir / ("s" + std::to_string(index) + ".json")).string();
        o.shard = Shard{index, 4};
        EXPECT_EQ(goldenCheck(o), 0) << "shard " << index;
        files.push_back(o.reportDir);
    }
    int exitCode = -1;
    const std::vector<std::string> lines = mergeLines(files, &exitCode);
    EXPECT_EQ(exitCode, 1);
    ASSERT_EQ(lines.size(), 5u);
    EXPECT_NE(lines[3].find("golden: 0 match, 0 differ, 3 skipped (needs ../shared: "), std::string::npos) << lines[3];
    EXPECT_EQ(lines[4], "golden: FAIL: the 4 shards together rendered no scene (all 3 scenes were skipped): a check that "
                        "compares nothing does not pass");
    const GoldenReport r = parseGoldenReport(readFile(files[0]), files[0]);
    ASSERT_EQ(r.scenes.size(), 1u);
    EXPECT_NE(r.scenes[0].skipReason.find("needs ../shared: "), std::string::npos) << "the report keeps the reason";

    GoldenOptions whole = g.options();
    whole.sharedDir = (g.dir / "no-such-shared").string();
    EXPECT_EQ(goldenCheck(whole), 1);
}

// Merge refuses an incomplete or inconsistent set of reports, naming the problem.
TEST(GoldenShard, MergeRejectsMissingRepeatedAndForeignReports) {
    const ShardedGolden s;
    for (int index = 0; index < 3; ++index)
        goldenCheckScenes(s.options("s" + std::to_string(index) + ".json", Shard{index, 3}));
    goldenCheckScenes(s.options("half.json", Shard{0, 2}));
    const std::string s0 = s.path("s0.json"), s1 = s.path("s1.json"), s2 = s.path("s2.json");

    EXPECT_NE(mergeError({s0, s2}).find("no report of shard 1/3"), std::string::npos) << mergeError({s0, s2});
    EXPECT_NE(mergeError({s0, s1, s1, s2}).find("shard 1/3 is given twice"), std::string::npos) << mergeError({s0, s1, s1, s2});
    EXPECT_NE(mergeError({s0, s1, s.path("half.json")}).find("disagree on the shard count"), std::string::npos);
    EXPECT_NE(mergeError({s0, s1, s.path("nope.json")}).find("nope.json: cannot read"), std::string::npos);
    EXPECT_NE(mergeError({}).find("no report files"), std::string::npos);
    writeFileAtomic(s.path("bad.json"), "{\"manifest\": ");
    EXPECT_NE(mergeError({s.path("bad.json")}).find("bad.json: malformed JSON"), std::string::npos);
    writeFileAtomic(s.path("manifest.json"), readFile(s.path("manifest.json")) + " ");
    goldenCheckScenes(s.options("s2-new.json", Shard{2, 3}));
    EXPECT_NE(mergeError({s0, s1, s.path("s2-new.json")}).find("must check one manifest"), std::string::npos);
}

// A report parses back as written, and a hand-edited one is checked: the scenes must be the
// shard's positions, and a scene may not be in two shards.
TEST(GoldenShard, ReportRoundTripsAndIsChecked) {
    const std::string sha(64, 'f');
    GoldenReport r0{"golden/manifest.json", sha, Shard{0, 2}, 3, {}};
    r0.scenes.push_back({"a", GoldenStatus::Match, {}, "golden: a: ok, 31 layers", 0, {}, {}});
    r0.scenes.push_back({"c", GoldenStatus::Mismatch, {"sss", {"sss_blurred", "final"}}, "golden: c: MISMATCH", 2, {}, {}});
    const std::string text = goldenReportToJson(r0);
    const GoldenReport back = parseGoldenReport(text, "r0.json");
    EXPECT_EQ(goldenReportToJson(back), text);
    EXPECT_EQ(back.scenes[1].divergence.changedLayers, (std::vector<std::string>{"sss_blurred", "final"}));
    EXPECT_EQ(back.scenes[1].status, GoldenStatus::Mismatch);

    // Position 1 belongs to shard 1/2, not 0/2.
    std::string moved = text;
    moved.replace(moved.find("\"position\": 2"), 13, "\"position\": 1");
    EXPECT_THROW(parseGoldenReport(moved, "r0.json"), InputError);
    std::string badStatus = text;
    badStatus.replace(badStatus.find("\"mismatch\""), 10, "\"updated\"");
    EXPECT_THROW(parseGoldenReport(badStatus, "r0.json"), InputError);
    EXPECT_THROW(parseGoldenReport("[]", "r0.json"), InputError);

    GoldenReport r1{"golden/manifest.json", sha, Shard{1, 2}, 3, {}};
    r1.scenes.push_back({"a", GoldenStatus::Match, {}, "golden: a: ok, 31 layers", 1, {}, {}});
    try {
        mergeGoldenReports({r0, r1}, {"r0.json", "r1.json"});
        ADD_FAILURE() << "a scene in two shards merged";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("r1.json (shard 1/2): scene a is also in r0.json (shard 0/2)"), std::string::npos)
            << e.what();
    }
    r1.scenes[0].name = "b";
    const GoldenReport merged = mergeGoldenReports({r1, r0}, {"r1.json", "r0.json"});
    ASSERT_EQ(merged.scenes.size(), 3u);
    EXPECT_EQ(merged.scenes[0].name, "a");
    EXPECT_EQ(merged.scenes[1].name, "b");
    EXPECT_EQ(merged.scenes[2].name, "c");
    EXPECT_EQ(merged.shard.count, 1);
}

// With --report DIR (a folder), a mismatch also writes DIR/report.json; a match still writes nothing.
TEST(GoldenShard, FolderReportGetsReportJsonOnMismatch) {
    const ShardedGolden s;
    goldenCheckScenes(s.options("out", Shard{0, 2}));
    EXPECT_FALSE(fs::exists(s.g.dir / "out"));
    goldenCheckScenes(s.options("out", Shard{1, 2}));
    EXPECT_TRUE(fs::exists(s.g.dir / "out" / "b.exr"));
    const GoldenReport r = parseGoldenReport(readFile(s.path("out/report.json")), "report.json");
    EXPECT_EQ(r.shard.index, 1);
    ASSERT_EQ(r.scenes.size(), 3u);
    EXPECT_EQ(r.scenes[0].name, "b");
    EXPECT_NE(r.scenes[0].message.find("wrote " + s.path("out/b.exr")), std::string::npos) << r.scenes[0].message;
}

}  // namespace
}  // namespace ohref::ref
