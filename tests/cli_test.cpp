// tests/cli_test.cpp: the `ohref` command line end to end (docs/cli.md): the default job,
// export-scene's round trip, pose files, and bad input ending in exit code 2 with no output.
#include "ref/scene/builtin/builtin_human.h"
#include "ref/scene/facs.h"
#include "ref/scene/gltf_export.h"
#include "ref/scene/gltf_loader.h"
#include "ref/scene/job.h"
#include "ref/io/output.h"
#include "ref/pose/cpu_phase.h"
#include "ref/pose/pose.h"
#include "ref/pose/pose_file.h"
#include "tests/support/run_ohref.h"

#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace ohref {
namespace {

namespace fs = std::filesystem;

using testing::RunResult;
using testing::runOhref;

fs::path freshDir(const std::string& name) {
    return ref::testing::processTestDir("ohref_cli_" + name);
}

void writeText(const fs::path& path, const std::string& text) {
    std::ofstream(path) << text;
}

// The issue's round trip: export-scene writes human.glb, studio.exr and job.json; loading the
// .glb back gives the built-in human's geometry bit for bit, and job.json loads as a job that
// names them.
TEST(Cli, ExportSceneRoundTripsTheBuiltinHuman) {
    const fs::path dir = freshDir("export");
    const RunResult r = runOhref("export-scene builtin:human -o " + dir.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    ASSERT_TRUE(fs::exists(dir / "human.glb"));
    ASSERT_TRUE(fs::exists(dir / "studio.exr"));
    ASSERT_TRUE(fs::exists(dir / "job.json"));

    const ref::LoadResult loaded = ref::loadGltf((dir / "human.glb").string());
    std::string difference;
    EXPECT_TRUE(ref::sameGeometry(ref::builtinHuman(), loaded.scene, &difference)) << difference;
    EXPECT_TRUE(loaded.warnings.empty()) << loaded.warnings.front();

    const ref::Job job = ref::loadJob((dir / "job.json").string());
    EXPECT_EQ(fs::path(job.scene), dir / "human.glb");
    EXPECT_EQ(fs::path(job.environment), dir / "studio.exr");
}

// `export-scene --ktx2`: the GLB loads as the built-in human with its textures as the job key
// "textures": "ktx2" makes them (ref/scene/texture_file.h compressSceneTextures), every one a
// KTX2 of its slot's format.
TEST(Cli, ExportSceneKtx2WritesTheSlotFormats) {
    const fs::path dir = freshDir("export_ktx2");
    const RunResult r = runOhref("export-scene builtin:human -o " + dir.string() + " --ktx2");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const ref::LoadResult loaded = ref::loadGltf((dir / "human.glb").string());
    ref::Job job = ref::defaultJob();
    job.textures = ref::TextureEncoding::Ktx2;
    const ref::LoadResult expected = ref::loadScene(job);
    std::string difference;
    EXPECT_TRUE(ref::sameGeometry(expected.scene, loaded.scene, &difference)) << difference;
    std::vector<std::string> formats;
    for (const ref::Texture& t : loaded.scene.textures) formats.push_back(t.format);
    EXPECT_EQ(formats, (std::vector<std::string>{"KTX2 BC7_SRGB", "KTX2 BC5_UNORM", "KTX2 BC7_UNORM", "KTX2 BC7_SRGB"}));
}

// The exported human skins to the same bits as the built-in one, though JOINTS_0 now has joint 0
// in every zero-weight slot (ref/scene/gltf_export.h): every posed position, normal and tangent of
// the CPU phase, mid-animation and with a jaw and a smile weight set.
TEST(Cli, ExportedHumanSkinsToTheSameBits) {
    const fs::path dir = freshDir("export_skin");
    const RunResult r = runOhref("export-scene builtin:human -o " + dir.string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    ref::Job job = ref::defaultJob();
    job.pose.time = 0.7f;
    job.pose.morphWeights = {{ref::facsIndex("jawOpen"), 0.6f}, {ref::facsIndex("mouthSmileLeft"), 0.8f}};
    const ref::Scene human = ref::builtinHuman();
    const ref::Scene exported = ref::loadGltf((dir / "human.glb").string()).scene;
    const ref::PosedScene a = ref::runCpuPhase(human, job).posed, b = ref::runCpuPhase(exported, job).posed;
    ASSERT_EQ(a.meshes.size(), b.meshes.size());
    int zeroWeightSlots = 0;
    for (std::size_t m = 0; m < a.meshes.size(); ++m) {
        ASSERT_EQ(a.meshes[m].primitives.size(), b.meshes[m].primitives.size());
        for (std::size_t p = 0; p < a.meshes[m].primitives.size(); ++p) {
            const ref::PosedPrimitive &x = a.meshes[m].primitives[p], &y = b.meshes[m].primitives[p];
            SCOPED_TRACE("mesh " + std::to_string(m) + " primitive " + std::to_string(p));
            ASSERT_EQ(x.positions.size(), y.positions.size());
            EXPECT_EQ(std::memcmp(x.positions.data(), y.positions.data(), x.positions.size() * sizeof(glm::vec3)), 0);
            EXPECT_EQ(std::memcmp(x.normals.data(), y.normals.data(), x.normals.size() * sizeof(glm::vec3)), 0);
            EXPECT_EQ(std::memcmp(x.tangents.data(), y.tangents.data(), x.tangents.size() * sizeof(glm::vec4)), 0);
            const ref::Primitive& source = human.meshes[m].primitives[p];
            for (std::size_t v = 0; v < source.joints.size(); ++v)
                for (int k = 0; k < 4; ++k)
                    if (source.weights[v][k] == 0.0f && source.joints[v][k] != 0) ++zeroWeightSlots;
        }
    }
    // The built-in human has such slots to rewrite (the validator counted 46 234).
    EXPECT_GT(zeroWeightSlots, 0);
}

// `ohref pose` with no job writes the default job's PoseFrame; a job that reads that file gives
// the same pose, bit for bit.
TEST(Cli, PoseOfTheDefaultJobReadsBackAsTheSamePose) {
    const fs::path dir = freshDir("pose");
    const RunResult r = runOhref("pose -o " + (dir / "pose.json").string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const ref::Scene human = ref::builtinHuman();
    const ref::PoseFrame fromFile = ref::loadPoseFile((dir / "pose.json").string(), human);
    const ref::PoseFrame evaluated = ref::evaluatePose(human, ref::defaultJob().pose, "builtin:default");
    ASSERT_EQ(fromFile.joints.size(), evaluated.joints.size());
    for (std::size_t j = 0; j < evaluated.joints.size(); ++j)
        EXPECT_EQ(fromFile.joints[j], evaluated.joints[j]) << "joint " << j;
    EXPECT_EQ(fromFile.morphWeights, evaluated.morphWeights);

    writeText(dir / "job.json", "{\"pose\": {\"file\": \"pose.json\"}}");
    const RunResult again = runOhref("pose " + (dir / "job.json").string() + " -o " + (dir / "again.json").string());
    ASSERT_EQ(again.exitCode, 0) << again.output;
    std::ifstream a(dir / "pose.json"), b(dir / "again.json");
    std::stringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    EXPECT_EQ(sa.str(), sb.str());
}

// docs/architecture.md §5: bad input ends with "ohref: <file>: <place>: <problem>", exit code 2, and no
// output file.
TEST(Cli, BadJobIsExitTwoWithNoOutput) {
    const fs::path dir = freshDir("badjob");
    writeText(dir / "job.json", "{\"bloom\": {\"treshold\": 1}}");
    const RunResult r = runOhref("pose " + (dir / "job.json").string() + " -o " + (dir / "pose.json").string());
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.output.find("job.json: /bloom/treshold: unknown key"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "pose.json"));
    for (const auto& entry : fs::directory_iterator(dir))
        EXPECT_EQ(entry.path().filename(), "job.json") << "left behind: " << entry.path();
}

TEST(Cli, MissingSceneIsExitTwoNamingIt) {
    const fs::path dir = freshDir("missing");
    writeText(dir / "job.json", "{\"scene\": \"nobody.glb\"}");
    const RunResult r = runOhref("info " + (dir / "job.json").string());
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.output.find("nobody.glb"), std::string::npos) << r.output;
}

// `ohref info` runs the CPU phase of the default job: nothing of the bust is culled.
TEST(Cli, InfoRunsTheCpuPhaseOfTheDefaultJob) {
    const RunResult r = runOhref("info");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("builtin:human"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("52 carry FACS weights"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("\"bust\""), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("\"bust\"                   culled"), std::string::npos) << r.output;
}

// The original facecap.glb (EXT_meshopt_compression, KHR_mesh_quantization, a KTX2 base colour):
// info and the skinning pass work, and the posed vertices equal those of its decoded copy
// (`ohref diff`, exit 0 at a tolerance of 0 mm); a render, which shades the KTX2 texture, is exit 2
// naming the image and the way out, and writes nothing.
TEST(Cli, FacecapMeshoptSkinsAndRefusesToShadeItsKtx2Texture) {
    const std::string assets = std::string(OHREF_SHARED_DIR) + "/assets/facecap_arkit52/";
    if (!fs::exists(assets + "facecap.glb")) GTEST_SKIP() << "../shared/assets is absent: " << assets;
    const fs::path dir = freshDir("facecap");
    const RunResult info = runOhref("info " + assets + "facecap.glb");
    EXPECT_EQ(info.exitCode, 0) << info.output;
    EXPECT_NE(info.output.find("textures     1 (1 not decodable by ohref"), std::string::npos) << info.output;
    for (const char* name : {"facecap", "facecap_decoded"}) {
        writeText(dir / (std::string(name) + ".json"),
                  "{\"scene\": \"" + assets + name + ".glb\", \"pose\": {\"time\": 3.2}}");
        const RunResult r = runOhref("pass skinning --quiet " + (dir / (std::string(name) + ".json")).string() + " -o " +
                                     (dir / (std::string(name) + ".ohpv")).string());
        ASSERT_EQ(r.exitCode, 0) << r.output;
    }
    const RunResult diff = runOhref("diff " + (dir / "facecap.ohpv").string() + " " + (dir / "facecap_decoded.ohpv").string());
    EXPECT_EQ(diff.exitCode, 0) << diff.output;
    EXPECT_NE(diff.output.find("position max 0 mm"), std::string::npos) << diff.output;
    const RunResult render = runOhref("render --width 32 --height 18 --quality low " + (dir / "facecap.json").string() +
                                      " -o " + (dir / "frame.exr").string());
    EXPECT_EQ(render.exitCode, 2) << render.output;
    EXPECT_NE(render.output.find("facecap.glb: image 0 (\"\"): supercompressionScheme 1 (BasisLZ): Basis Universal "
                                 "data; ohref has no Basis Universal transcoder: transcode it to BC7/BC5 KTX2 offline"),
              std::string::npos)
        << render.output;
    EXPECT_FALSE(fs::exists(dir / "frame.exr"));
    EXPECT_FALSE(fs::exists(dir / "frame.png"));
}

// `ohref render` writes the EXR (every buffer a layer, the job in the header) and the
// PNG; an unwritable output is exit 2 before any rendering, and leaves nothing.
TEST(Cli, RenderWritesExrAndPngAndRefusesUnwritablePaths) {
    const fs::path dir = freshDir("render");
    const RunResult r = runOhref("render --width 64 --height 36 --quiet -o " + (dir / "frame.exr").string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_TRUE(r.output.empty()) << r.output;
    EXPECT_TRUE(fs::exists(dir / "frame.exr"));
    EXPECT_TRUE(fs::exists(dir / "frame.png"));

    const RunResult bad = runOhref("render --width 64 --height 36 -o " + (dir / "missing" / "frame.exr").string());
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.output.find("no such folder"), std::string::npos) << bad.output;
    EXPECT_FALSE(fs::exists(dir / "missing"));
}

}  // namespace
}  // namespace ohref

namespace ohref {
namespace {

// `ohref check-visibility` compares the rasterizer's triangle IDs with Embree's camera
// rays and exits 0 when they agree on at least 99.9 % of covered pixels, all others on edges.
TEST(Cli, CheckVisibilityAgreesOnTheDefaultFrame) {
    const RunResult r = runOhref("check-visibility --width 320 --height 180");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("agree"), std::string::npos) << r.output;
}

TEST(Cli, HelpAndVersionExitZero) {
    const RunResult help = runOhref("--help");
    EXPECT_EQ(help.exitCode, 0);
    for (const char* cmd : {"render", "bench", "pose", "export-scene", "info", "check-visibility"})
        EXPECT_NE(help.output.find(cmd), std::string::npos) << cmd << " missing from --help:\n" << help.output;
    const RunResult version = runOhref("--version");
    EXPECT_EQ(version.exitCode, 0);
    EXPECT_NE(version.output.find("ohref 0."), std::string::npos) << version.output;
    EXPECT_EQ(runOhref("render --threads 0").exitCode, 2);
    EXPECT_EQ(runOhref("frobnicate").exitCode, 2);
}

}  // namespace
}  // namespace ohref

namespace ohref {
namespace {

// `ohref check-shadows` compares the shadow map's hard term with Embree shadow rays and
// exits 0 when they agree on at least 99 % of the lit pixels away from shadow edges.
TEST(Cli, CheckShadowsAgreesOnTheDefaultFrame) {
    const RunResult r = runOhref("check-shadows --width 320 --height 180");
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("edges"), std::string::npos) << r.output;
}

// The EXR of `ohref render` holds every buffer of docs/pipeline.md §5.4 as a layer, the job in its
// header, and the shadow map in a second part.
TEST(Cli, RenderExrHasTheForwardPassLayers) {
    const fs::path dir = freshDir("layers");
    const RunResult r = runOhref("render --width 48 --height 27 --quiet -o " + (dir / "f.exr").string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const ref::ExrContents exr = ref::readExrHeader((dir / "f.exr").string());
    EXPECT_EQ(exr.width, 48);
    for (const char* channel : {"hdr_color.R", "sss_accum.G", "skin_mask.Y", "view_depth.Y", "depth.Y", "triangle_id.Y",
                                "ldr_tonemap.A", "final.B"})
        EXPECT_NE(std::find(exr.channelNames.begin(), exr.channelNames.end(), channel), exr.channelNames.end()) << channel;
    bool hasJob = false;
    for (const auto& [key, value] : exr.stringMetadata) hasJob |= key == "ohref:job" && value.find("\"lighting\"") != std::string::npos;
    EXPECT_TRUE(hasJob);
    const std::vector<float> skin = ref::readExrChannels((dir / "f.exr").string(), "skin_mask", 1);
    EXPECT_GT(*std::max_element(skin.begin(), skin.end()), 0.5f);  // the face is skin
}

}  // namespace
}  // namespace ohref

namespace ohref {
namespace {

// `--aov` writes only the named buffers (an unknown one is exit 2 naming the available
// ones, and no file); `--passes-sheet` writes a PNG of every pass's buffer; bloom levels and the
// shadow map are parts of their own.
TEST(Cli, AovSelectionAndPassesSheet) {
    const fs::path dir = freshDir("aov");
    const RunResult r = runOhref("render --width 64 --height 36 --quiet --aov hdr_bloom,final -o " +
                                 (dir / "a.exr").string() + " --passes-sheet " + (dir / "sheet.png").string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const ref::ExrContents exr = ref::readExrHeader((dir / "a.exr").string());
    std::vector<std::string> layers;
    for (const std::string& c : exr.channelNames) layers.push_back(c.substr(0, c.find('.')));
    layers.erase(std::unique(layers.begin(), layers.end()), layers.end());
    EXPECT_EQ(layers, (std::vector<std::string>{"final", "hdr_bloom"}));
    EXPECT_TRUE(fs::exists(dir / "sheet.png"));
    EXPECT_GT(fs::file_size(dir / "sheet.png"), 1000u);

    const RunResult bad = runOhref("render --width 64 --height 36 --quiet --aov hdr_colour -o " + (dir / "b.exr").string());
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.output.find("hdr_colour"), std::string::npos) << bad.output;
    EXPECT_NE(bad.output.find("hdr_color"), std::string::npos) << bad.output;
    EXPECT_FALSE(fs::exists(dir / "b.exr"));
}

}  // namespace
}  // namespace ohref

namespace ohref {
namespace {

// `ohref diff` exits like diff(1): 0 within tolerance, 1 out of it or sizes differ, 2 trouble.
TEST(Cli, DiffExitCodes) {
    const fs::path dir = freshDir("diff");
    ASSERT_EQ(runOhref("render --width 48 --height 27 --quiet -o " + (dir / "a.exr").string()).exitCode, 0);
    ASSERT_EQ(runOhref("render --width 48 --height 27 --quiet -o " + (dir / "b.exr").string() +
                       " --png " + (dir / "b.png").string()).exitCode, 0);
    ASSERT_EQ(runOhref("render --width 50 --height 27 --quiet -o " + (dir / "c.exr").string()).exitCode, 0);
    const std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string(), c = (dir / "c.exr").string();
    const RunResult same = runOhref("diff " + a + " " + b + " --layer final --layer hdr_color");
    EXPECT_EQ(same.exitCode, 0) << same.output;
    EXPECT_NE(same.output.find("final: PASS"), std::string::npos) << same.output;
    const RunResult sizes = runOhref("diff " + a + " " + c + " --layer final");
    EXPECT_EQ(sizes.exitCode, 1) << sizes.output;
    EXPECT_NE(sizes.output.find("size"), std::string::npos) << sizes.output;
    EXPECT_EQ(runOhref("diff " + a + " " + (dir / "b.png").string() + " --layer final").exitCode, 0);
    EXPECT_EQ(runOhref("diff " + a + " " + b + " --layer no_such_layer").exitCode, 2);
    EXPECT_EQ(runOhref("diff " + a + " " + (dir / "missing.exr").string()).exitCode, 2);
}

}  // namespace
}  // namespace ohref

namespace ohref {
namespace {

// `ohref diff` never passes silently: a layer of the reference the test lacks is exit 1 naming it
// (--allow-missing skips it, saying so), a chosen layer the test lacks is exit 1, one the
// reference lacks exit 2; layers only in the test are reported and pass. The JSON lists them.
TEST(Cli, DiffOfATestMissingLayers) {
    const fs::path dir = freshDir("diff_missing");
    ASSERT_EQ(runOhref("render --width 48 --height 27 --quiet -o " + (dir / "all.exr").string()).exitCode, 0);
    ASSERT_EQ(runOhref("render --width 48 --height 27 --quiet --aov hdr_color,final -o " + (dir / "two.exr").string()).exitCode, 0);
    const std::string all = (dir / "all.exr").string(), two = (dir / "two.exr").string(), json = (dir / "d.json").string();
    const RunResult missing = runOhref("diff " + two + " " + all + " --json " + json);
    EXPECT_EQ(missing.exitCode, 1) << missing.output;
    EXPECT_NE(missing.output.find("final: PASS"), std::string::npos) << missing.output;
    EXPECT_NE(missing.output.find("depth: FAIL: missing from the test"), std::string::npos) << missing.output;
    EXPECT_NE(missing.output.find("diff: FAIL: 2 layers compared, all within tolerance; "), std::string::npos) << missing.output;
    std::ifstream in(json);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("\"missingLayers\": [\n"), std::string::npos) << text.str();
    EXPECT_NE(text.str().find("\"depth\""), std::string::npos) << text.str();

    const RunResult allowed = runOhref("diff " + two + " " + all + " --allow-missing");
    EXPECT_EQ(allowed.exitCode, 0) << allowed.output;
    EXPECT_NE(allowed.output.find("depth: SKIPPED: missing from the test (allowed)"), std::string::npos) << allowed.output;
    EXPECT_NE(allowed.output.find("diff: PASS: 2 layers compared"), std::string::npos) << allowed.output;

    const RunResult extra = runOhref("diff " + all + " " + two);
    EXPECT_EQ(extra.exitCode, 0) << extra.output;
    EXPECT_NE(extra.output.find("depth: only in the test, not compared"), std::string::npos) << extra.output;
    EXPECT_EQ(runOhref("diff " + two + " " + all + " --layer final").exitCode, 0);
    EXPECT_EQ(runOhref("diff " + two + " " + all + " --layer final --layer depth").exitCode, 1);
    const RunResult noRef = runOhref("diff " + all + " " + two + " --layer depth");
    EXPECT_EQ(noRef.exitCode, 2) << noRef.output;
    EXPECT_NE(noRef.output.find("the reference has no layer 'depth'"), std::string::npos) << noRef.output;
}

// `ohref golden check` never passes silently: an empty manifest is exit 2; a check whose every
// scene is skipped is exit 1 saying why; an empty or all-skipped shard is exit 0, and the merge
// of shards that together rendered nothing is exit 1.
TEST(Cli, GoldenCheckOfNothingFails) {
    const fs::path dir = freshDir("golden_nothing");
    fs::create_directories(dir / "jobs");
    writeText(dir / "manifest.json", "{\"scenes\": []}");
    const std::string golden = " --golden " + dir.string() + " --shared " + (dir / "no-shared").string();
    const RunResult empty = runOhref("golden check" + golden);
    EXPECT_EQ(empty.exitCode, 2) << empty.output;
    EXPECT_NE(empty.output.find("lists no scene"), std::string::npos) << empty.output;

    writeText(dir / "jobs" / "cesium.json", "{\"scene\": \"../../../shared/assets/CesiumMan/CesiumMan.glb\"}");
    writeText(dir / "manifest.json", "{\"scenes\": [{\"name\": \"cesium\", \"job\": \"jobs/cesium.json\", \"needsShared\": true}]}");
    const RunResult skipped = runOhref("golden check" + golden);
    EXPECT_EQ(skipped.exitCode, 1) << skipped.output;
    EXPECT_NE(skipped.output.find("1 skipped (needs ../shared: "), std::string::npos) << skipped.output;
    EXPECT_NE(skipped.output.find("golden: FAIL: no scene was rendered"), std::string::npos) << skipped.output;

    const std::string s0 = (dir / "s0.json").string(), s1 = (dir / "s1.json").string();
    EXPECT_EQ(runOhref("golden check" + golden + " --shard 0/2 --report " + s0).exitCode, 0);
    const RunResult emptyShard = runOhref("golden check" + golden + " --shard 1/2 --report " + s1);
    EXPECT_EQ(emptyShard.exitCode, 0) << emptyShard.output;
    EXPECT_NE(emptyShard.output.find("shard 1/2 rendered no scene"), std::string::npos) << emptyShard.output;
    const RunResult merged = runOhref("golden merge " + s0 + " " + s1);
    EXPECT_EQ(merged.exitCode, 1) << merged.output;
    EXPECT_NE(merged.output.find("shards together rendered no scene"), std::string::npos) << merged.output;
}

}  // namespace
}  // namespace ohref

namespace ohref::ref {
namespace {

// --profile renders as the implementation decides: SwiftShader's profile changes the fp16 stores
// (hdr_color differs bit for bit) but not what a pixel covers in the interior (skin_mask within a
// pixel's shift); an unknown profile is exit 2 naming the built-in ones, and writes nothing.
TEST(Cli, ProfileChangesTheStoresAndAnUnknownOneIsRefused) {
    const fs::path dir = freshDir("profile");
    const std::string ref = (dir / "ref.exr").string(), sw = (dir / "sw.exr").string();
    ASSERT_EQ(runOhref("render --width 96 --height 54 --quiet -o " + ref).exitCode, 0);
    ASSERT_EQ(runOhref("render --width 96 --height 54 --quiet --profile swiftshader -o " + sw).exitCode, 0);
    const RunResult hdr = runOhref("diff " + sw + " " + ref + " --layer hdr_color --raw");
    EXPECT_EQ(hdr.exitCode, 1) << hdr.output;
    const RunResult mask = runOhref("diff " + sw + " " + ref + " --layer skin_mask --shift 1");
    EXPECT_EQ(mask.exitCode, 0) << mask.output;
    const RunResult same = runOhref("render --width 96 --height 54 --quiet --profile reference -o " + (dir / "r2.exr").string());
    ASSERT_EQ(same.exitCode, 0) << same.output;
    EXPECT_EQ(runOhref("diff " + (dir / "r2.exr").string() + " " + ref + " --layer all --raw").exitCode, 0);

    const RunResult bad = runOhref("render --quiet --profile radeon -o " + (dir / "bad.exr").string());
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.output.find("--profile: unknown profile \"radeon\" (the built-in profiles are \"reference\", \"llvmpipe\", "
                              "\"swiftshader\""),
              std::string::npos)
        << bad.output;
    EXPECT_FALSE(fs::exists(dir / "bad.exr"));
}

}  // namespace
}  // namespace ohref::ref
