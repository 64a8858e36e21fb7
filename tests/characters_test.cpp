// tests/characters_test.cpp: jobs of several characters end to end (docs/job.md `characters`):
// transforms applied, the draw and triangle-id order, a whole character culled, the shadow fit
// over the union, MSFT_lod selection and group culling, the export, the memory plan and the
// command line's errors.
#include "ref/frame/frame.h"
#include "ref/frame/memory_plan.h"
#include "ref/pose/cpu_phase.h"
#include "ref/scene/builtin/builtin_human.h"
#include "ref/scene/job.h"
#include "tests/support/gltf_test_util.h"
#include "tests/support/run_ohref.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

namespace ohref::ref {
namespace {

namespace fs = std::filesystem;

Job smallJob() {
    Job job = defaultJob();
    job.width = 320;
    job.height = 180;
    job.quality = Quality::Medium;
    return job;
}

CharacterDesc human(glm::vec3 translation = glm::vec3(0.0f)) {
    CharacterDesc c;
    c.transform.translation = translation;
    c.pose.clipsGiven = true;  // the rest pose
    return c;
}

template <class T>
bool sameBytes(const raster::Image<T>& a, const raster::Image<T>& b) {
    return a.width == b.width && a.height == b.height &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(T)) == 0;
}

// The mean x of the skin pixels.
double skinCentroidX(const Frame& frame) {
    const raster::Image<std::uint8_t>& skin = frame.buffers.skinMask;
    double sum = 0.0, count = 0.0;
    for (int y = 0; y < skin.height; ++y)
        for (int x = 0; x < skin.width; ++x)
            if (skin.pixels[static_cast<std::size_t>(y) * skin.width + x]) sum += x, count += 1.0;
    return count > 0.0 ? sum / count : -1.0;
}

TEST(Characters, TransformMovesEveryPosedVertex) {
    const Scene scene = builtinHuman();
    Job one = smallJob();
    one.pose.clipsGiven = true;
    Job moved = smallJob();
    CharacterDesc c = human({0.3f, -0.1f, 0.2f});
    moved.characters = {c};
    const CpuPhase a = runCpuPhase(scene, one);
    const CpuPhase b = runCpuPhase(std::span<const Scene>(&scene, 1), moved);
    ASSERT_EQ(a.posed.meshes.size(), b.posed.meshes.size());
    for (std::size_t m = 0; m < a.posed.meshes.size(); ++m)
        for (std::size_t p = 0; p < a.posed.meshes[m].primitives.size(); ++p) {
            const auto& x = a.posed.meshes[m].primitives[p].positions;
            const auto& y = b.posed.meshes[m].primitives[p].positions;
            ASSERT_EQ(x.size(), y.size());
            for (std::size_t v = 0; v < x.size(); ++v) {
                const glm::vec3 d = y[v] - x[v] - c.transform.translation;
                ASSERT_LT(std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}), 1e-5f) << "mesh " << m << " vertex " << v;
            }
        }
    // The identity transform changes no bit of the one-character form.
    Job same = smallJob();
    same.characters = {human()};
    const CpuPhase i = runCpuPhase(std::span<const Scene>(&scene, 1), same);
    for (std::size_t m = 0; m < a.posed.meshes.size(); ++m)
        for (std::size_t p = 0; p < a.posed.meshes[m].primitives.size(); ++p)
            EXPECT_EQ(a.posed.meshes[m].primitives[p].positions, i.posed.meshes[m].primitives[p].positions);
}

TEST(Characters, TranslatedCharacterRendersToTheRight) {
    const std::vector<Scene> scenes{builtinHuman()};
    Job left = smallJob(), right = smallJob();
    left.characters = {human()};
    right.characters = {human({0.1f, 0.0f, 0.0f})};
    const double x0 = skinCentroidX(renderFrame(scenes, left));
    const double x1 = skinCentroidX(renderFrame(scenes, right));
    ASSERT_GT(x0, 0.0);
    // 0.1 m at 0.75 m with a 30 degree fovY over 180 px: about 0.1 / (2 · 0.75 · tan 15°) · 180 = 45 px.
    EXPECT_NEAR(x1 - x0, 45.0, 8.0);
}

TEST(Characters, DrawsAndTriangleIdsFollowTheCharacters) {
    const std::vector<Scene> scenes{builtinHuman(), builtinHuman()};
    Job job = smallJob();
    job.camera.position = {0.0f, 1.6f, 1.4f};
    job.characters = {human({-0.2f, 0.0f, 0.0f}), human({0.2f, 0.0f, -0.3f})};
    const Frame frame = renderFrame(scenes, job);
    const std::size_t perCharacter = scenes[0].meshes.size();
    ASSERT_EQ(frame.cpu.posed.meshes.size(), 2 * perCharacter);
    ASSERT_EQ(frame.cpu.poses.size(), 2u);
    for (std::size_t m = 0; m < frame.cpu.posed.meshes.size(); ++m)
        EXPECT_EQ(frame.cpu.posed.meshes[m].character, m < perCharacter ? 0 : 1);
    // Draws in character order: every draw of character 0 before any of character 1.
    int lastCharacter = 0;
    std::size_t firstOfSecond = frame.drawSources.size();
    for (std::size_t d = 0; d < frame.drawSources.size(); ++d) {
        const int c = frame.cpu.posed.meshes[frame.drawSources[d].posedMesh].character;
        EXPECT_GE(c, lastCharacter);
        if (c == 1 && lastCharacter == 0) firstOfSecond = d;
        lastCharacter = c;
    }
    ASSERT_LT(firstOfSecond, frame.drawSources.size());
    // Triangle ids: the left half shows character 0's triangles, below the first of character 1.
    const raster::AssembledDraws& draws = frame.buffers.draws;
    const std::uint32_t firstId = draws.drawBase[firstOfSecond];
    bool sawFirst = false, sawSecond = false;
    for (std::uint32_t id : frame.buffers.visibility.triangle) {
        if (id == raster::kNoTriangle) continue;
        const std::uint32_t source = draws.triangles[id].source;
        const int c = frame.cpu.posed.meshes[frame.drawSources[draws.drawOf(source)].posedMesh].character;
        EXPECT_EQ(c, source < firstId ? 0 : 1);
        (c == 0 ? sawFirst : sawSecond) = true;
    }
    EXPECT_TRUE(sawFirst);
    EXPECT_TRUE(sawSecond);
}

TEST(Characters, AWholeCharacterCulledLeavesTheOthersFrame) {
    const std::vector<Scene> scenes{builtinHuman(), builtinHuman()};
    Job one = smallJob();
    one.pose.clipsGiven = true;
    Job two = smallJob();
    CharacterDesc behind = human({0.0f, 0.0f, 3.0f});  // behind the camera at z = 0.75
    two.characters = {human(), behind};
    const Frame a = renderFrame(std::span<const Scene>(scenes.data(), 1), one);
    const Frame b = renderFrame(scenes, two);
    EXPECT_EQ(b.cpu.culledMeshes, a.cpu.culledMeshes + static_cast<int>(scenes[1].meshes.size()));
    for (std::size_t m = scenes[0].meshes.size(); m < b.cpu.posed.meshes.size(); ++m) EXPECT_TRUE(b.cpu.posed.meshes[m].culled);
    EXPECT_EQ(a.drawSources.size(), b.drawSources.size());
    EXPECT_EQ(a.buffers.shadowFit.radius, b.buffers.shadowFit.radius);
    EXPECT_EQ(a.buffers.shadowFit.centre, b.buffers.shadowFit.centre);
    EXPECT_EQ(a.buffers.shadowMap.depth, b.buffers.shadowMap.depth);
    EXPECT_EQ(a.buffers.visibility.triangle, b.buffers.visibility.triangle);
    EXPECT_EQ(a.buffers.visibility.depth, b.buffers.visibility.depth);
    EXPECT_TRUE(sameBytes(a.buffers.hdrColor, b.buffers.hdrColor));
    EXPECT_TRUE(sameBytes(a.buffers.finalImage, b.buffers.finalImage));
}

TEST(Characters, ShadowFitCoversTheUnionOfTheDrawnCharacters) {
    const std::vector<Scene> scenes{builtinHuman(), builtinHuman()};
    Job job = smallJob();
    job.camera.position = {0.0f, 1.8f, 4.0f};
    job.characters = {human({-1.0f, 0.0f, 0.0f}), human({1.0f, 0.0f, 0.0f})};
    const CpuPhase cpu = runCpuPhase(scenes, job);
    EXPECT_EQ(cpu.culledMeshes, 0);
    Aabb first, second;
    for (const PosedMesh& m : cpu.posed.meshes) (m.character == 0 ? first : second).extend(m.worldBounds);
    const Aabb all = shadowCasterBounds(cpu.posed);
    EXPECT_EQ(all.min, glm::min(first.min, second.min));
    EXPECT_EQ(all.max, glm::max(first.max, second.max));
    EXPECT_LT(all.min.x, first.max.x);
    EXPECT_GT(all.max.x, second.min.x);
    const Frame frame = renderFrame(scenes, job);
    Job alone = job;
    alone.characters = {human({-1.0f, 0.0f, 0.0f})};
    const Frame single = renderFrame(std::span<const Scene>(scenes.data(), 1), alone);
    EXPECT_GT(frame.buffers.shadowFit.radius, single.buffers.shadowFit.radius + 0.5f);
}

// A glTF whose node 0 is an LOD group: level 0 one triangle at the origin; level 1 node 1 with two
// triangle meshes, node 1 at the origin and its child node 2 at x = 50, far outside the view.
std::string lodScene(const testutil::TempDir& dir) {
    testutil::GltfBuilder b = testutil::triangle();
    b.json["nodes"] = {{{"name", "group"}, {"mesh", 0}, {"extensions", {{"MSFT_lod", {{"ids", {1}}}}}}},
                       {{"name", "lod1"}, {"mesh", 0}, {"children", {2}}},
                       {{"name", "lod1_far"}, {"mesh", 0}, {"translation", {50, 0, 0}}},
                       {{"name", "plain_far"}, {"mesh", 0}, {"translation", {50, 0, 0}}}};
    b.json["scenes"] = {{{"nodes", {0, 3}}}};
    return b.writeGltf(dir, "lod.gltf");
}

TEST(Characters, LodLevelIsSelectedAndCulledAsOneGroup) {
    const testutil::TempDir dir;
    Job job = smallJob();
    job.scene = lodScene(dir);
    job.camera = {{0.3f, 0.3f, 2.0f}, {0.3f, 0.3f, 0.0f}, {0, 1, 0}, 30.0f, 0.05f, 20.0f};
    const auto drawn = [&](int lod) {
        job.lod = lod;
        const LoadResult loaded = loadScene(job);
        const CpuPhase cpu = runCpuPhase(loaded.scene, job);
        std::vector<std::pair<int, bool>> out;  // node, culled
        for (const PosedMesh& m : cpu.posed.meshes) out.push_back({m.node, m.culled});
        return out;
    };
    // Level 0: the group's triangle; the plain far mesh is culled on its own.
    EXPECT_EQ(drawn(0), (std::vector<std::pair<int, bool>>{{0, false}, {3, true}}));
    // Level 1: its two meshes are tested as one box, which the view touches: neither is culled.
    EXPECT_EQ(drawn(1), (std::vector<std::pair<int, bool>>{{1, false}, {2, false}, {3, true}}));
    // The same through a multi-character job: each character its own level.
    Job two = job;
    two.lod = 0;
    CharacterDesc c0, c1;
    c0.scene = c1.scene = job.scene;
    c1.lod = 1;
    two.characters = {c0, c1};
    const JobScenes scenes = loadJobScenes(two);
    const CpuPhase cpu = runCpuPhase(scenes.characters, two);
    ASSERT_EQ(cpu.posed.meshes.size(), 5u);
    EXPECT_EQ(cpu.posed.meshes[0].node, 0);
    EXPECT_EQ(cpu.posed.meshes[2].node, 1);
    EXPECT_EQ(cpu.posed.meshes[2].character, 1);
    EXPECT_FALSE(cpu.posed.meshes[3].culled);
}

TEST(Characters, MemoryPlanCountsEveryCharacter) {
    const std::vector<Scene> scenes{builtinHuman(), builtinHuman()};
    Job one = smallJob(), two = smallJob();
    two.characters = {human(), human()};
    const std::vector<PassDesc> passes = framePasses(one);
    std::vector<int> all;
    for (std::size_t i = 0; i < passes.size(); ++i) all.push_back(static_cast<int>(i));
    const auto posedBytes = [&](const MemoryPlan& plan) {
        for (const MemoryItem& i : plan.items)
            if (i.what == "posed vertices") return i.bytes;
        return std::uint64_t{0};
    };
    const MemoryPlan a = planMemory(std::span<const Scene>(scenes.data(), 1), one, passes, all, 0);
    const MemoryPlan b = planMemory(scenes, two, passes, all, 0);
    EXPECT_EQ(posedBytes(b), 2 * posedBytes(a));
    EXPECT_GT(b.total(), a.total());
}

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(Characters, ExportSceneWritesOneGlbPerCharacter) {
    const fs::path dir = testing::processTestDir("ohref_characters_export");
    writeText(dir / "job.json", R"({"output": {"width": 64, "height": 36}, "characters": [
        {"pose": {"clips": [], "morphWeights": {"jawOpen": 0.5}}},
        {"transform": {"translation": [0.3, 0, -0.2], "rotation": [0, 0.3826834, 0, 0.9238795]}, "pose": {"time": 0.7}}]})");
    const ohref::testing::RunResult r = ohref::testing::runOhref("export-scene --job " + (dir / "job.json").string() + " -o " + (dir / "out").string());
    ASSERT_EQ(r.exitCode, 0) << r.output;
    ASSERT_TRUE(fs::exists(dir / "out/character0_human.glb"));
    ASSERT_TRUE(fs::exists(dir / "out/character1_human.glb"));
    const Job original = loadJob((dir / "job.json").string());
    const Job exported = loadJob((dir / "out/job.json").string());
    ASSERT_EQ(exported.characters.size(), 2u);
    EXPECT_EQ(fs::path(exported.characters[1].scene), dir / "out/character1_human.glb");
    EXPECT_EQ(exported.characters[1].transform.rotation, original.characters[1].transform.rotation);
    EXPECT_EQ(exported.characters[0].pose.morphWeights, original.characters[0].pose.morphWeights);
    // The exported characters pose to the same bits as the built-in ones.
    const JobScenes a = loadJobScenes(original), b = loadJobScenes(exported);
    const CpuPhase x = runCpuPhase(a.characters, original), y = runCpuPhase(b.characters, exported);
    ASSERT_EQ(x.posed.meshes.size(), y.posed.meshes.size());
    for (std::size_t m = 0; m < x.posed.meshes.size(); ++m)
        for (std::size_t p = 0; p < x.posed.meshes[m].primitives.size(); ++p)
            EXPECT_EQ(x.posed.meshes[m].primitives[p].positions, y.posed.meshes[m].primitives[p].positions) << "mesh " << m;
}

TEST(Characters, CommandLineErrorsNameTheCharacter) {
    const fs::path dir = testing::processTestDir("ohref_characters_errors");
    writeText(dir / "bad.json", R"({"characters": [{}, {"transform": {"rotation": [0, 0, 0.5, 0.5]}}]})");
    const ohref::testing::RunResult r = ohref::testing::runOhref("render " + (dir / "bad.json").string() + " -o " + (dir / "bad.exr").string());
    EXPECT_EQ(r.exitCode, 2) << r.output;
    EXPECT_NE(r.output.find("/characters/1/transform/rotation"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "bad.exr"));
    writeText(dir / "clip.json", R"({"characters": [{}, {"pose": {"clips": [{"name": "walk"}]}}]})");
    const ohref::testing::RunResult c = ohref::testing::runOhref("render " + (dir / "clip.json").string() + " -o " + (dir / "clip.exr").string());
    EXPECT_EQ(c.exitCode, 2) << c.output;
    EXPECT_NE(c.output.find("clip.json: /characters/1/pose/clips/0/name: no animation \"walk\""), std::string::npos) << c.output;
    EXPECT_FALSE(fs::exists(dir / "clip.exr"));
    writeText(dir / "two.json", R"({"characters": [{}, {}]})");
    const ohref::testing::RunResult p = ohref::testing::runOhref("pose " + (dir / "two.json").string() + " -o " + (dir / "pose.json").string());
    EXPECT_EQ(p.exitCode, 2) << p.output;
    EXPECT_NE(p.output.find("has 2 characters: --character NAME|INDEX picks whose pose to write (0, 1)"), std::string::npos) << p.output;
}

}  // namespace
}  // namespace ohref::ref
