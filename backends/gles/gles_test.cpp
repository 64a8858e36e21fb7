// backends/gles/gles_test.cpp: the GLES backend against ohref, in CTest.
//
// Rasterization: the built-in default job's triangle IDs through GLES (--mode ids) and with ohref
// at 320×180 must meet the bar, ≥ 99.9 % of the covered pixels agreeing and no
// disagreement off an edge (ids_check.h), and so must the two characters of the golden job
// two_humans. Skinning: the transform-feedback output of a job with
// active morph targets (jaw open, a blink) must match ohref's CPU skinning (ref::skinScene) to
// float rounding, in both morph orders. Every test skips, saying why, where no EGL display or
// ES 3.0 context can be created.
#include "backends/gles/egl_context.h"
#include "backends/gles/gpu_scene.h"
#include "backends/gles/gles_frame.h"
#include "backends/gles/ids_check.h"
#include "ref/pose/cpu_phase.h"
#include "ref/verify/id_agreement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

namespace ohref::gles {
namespace {

TEST(GlesIds, AgreesWithOhrefOnTheDefaultJob) {
    std::string why;
    if (!eglAvailable(&why)) GTEST_SKIP() << "no EGL display with OpenGL ES 3.0 here: " << why;
    ref::Job job = ref::defaultJob();
    job.width = 320;
    job.height = 180;
    const ref::LoadResult loaded = ref::loadScene(job.scene);
    EglContext context;
    GlesRenderer renderer;
    const ref::Frame gles = renderer.renderIds(loaded.scene, job);
    const ref::Frame reference = ref::renderFrame(loaded.scene, job);
    const IdsReport report = compareIds(ref::rasterSources(reference), {gles.buffers.visibility.triangle.begin(), gles.buffers.visibility.triangle.end()}, job.width, job.height);
    EXPECT_GT(report.coveredEither, 0u);
    EXPECT_GE(report.agreement(), 0.999) << report.summary();
    EXPECT_EQ(report.disagreeOffEdge, 0u) << report.summary();
}

// Several characters (docs/job.md "characters"): the golden job two_humans, its second character
// across the frustum's edge, gives ohref's triangle ids (character 0's draws, then character 1's)
// through GLES too.
TEST(GlesIds, AgreesWithOhrefOnTwoCharacters) {
    std::string why;
    if (!eglAvailable(&why)) GTEST_SKIP() << "no EGL display with OpenGL ES 3.0 here: " << why;
    const ref::Job job = ref::loadJob(OHREF_SOURCE_DIR "/golden/jobs/two_humans.json");
    const ref::JobScenes loaded = ref::loadJobScenes(job);
    ASSERT_EQ(loaded.characters.size(), 2u);
    EglContext context;
    GlesRenderer renderer;
    const ref::Frame gles = renderer.renderIds(loaded.characters, job);
    const ref::Frame reference = ref::renderFrame(loaded.characters, job);
    int w = 0, h = 0;
    ref::internalSize(job.quality, job.width, job.height, w, h);
    const std::vector<std::uint32_t> sources = ref::rasterSources(reference);
    const IdsReport report = compareIds(sources, {gles.buffers.visibility.triangle.begin(), gles.buffers.visibility.triangle.end()}, w, h);
    EXPECT_GE(report.agreement(), 0.999) << report.summary();
    EXPECT_EQ(report.disagreeOffEdge, 0u) << report.summary();
    // Both characters are drawn: some pixel shows a triangle of character 1.
    const std::uint32_t firstOfSecond = [&] {
        for (std::size_t d = 0; d < reference.drawSources.size(); ++d)
            if (reference.cpu.posed.meshes[reference.drawSources[d].posedMesh].character == 1) return reference.buffers.draws.drawBase[d];
        return raster::kNoTriangle;
    }();
    EXPECT_TRUE(std::any_of(sources.begin(), sources.end(), [&](std::uint32_t s) { return s != raster::kNoTriangle && s >= firstOfSecond; }));
}

// A "textures": "ktx2" job's textures go up as their BC7/BC5 blocks where the extensions exist
// (llvmpipe has both), one upload per (texture, colour space) slot pair; a PNG scene's none.
TEST(GlesTextures, Ktx2TexturesGoUpAsBlocks) {
    std::string why;
    if (!eglAvailable(&why)) GTEST_SKIP() << "no EGL display with OpenGL ES 3.0 here: " << why;
    ref::Job job = ref::defaultJob();
    job.width = 64;
    job.height = 36;
    ref::LoadResult png = ref::loadScene(job);
    job.textures = ref::TextureEncoding::Ktx2;
    const ref::LoadResult ktx2 = ref::loadScene(job);
    ASSERT_EQ(ktx2.scene.textures.size(), 4u);  // albedo, normal, ORM, eye: one format each
    EglContext context;
    const auto has = [](const char* name) {
        GLint n = 0;
        glGetIntegerv(GL_NUM_EXTENSIONS, &n);
        for (GLint i = 0; i < n; ++i)
            if (std::string(reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)))) == name)
                return true;
        return false;
    };
    if (!has("GL_EXT_texture_compression_bptc") || !has("GL_EXT_texture_compression_rgtc"))
        GTEST_SKIP() << "no BPTC/RGTC texture compression in this GL";
    {
        const GpuScene gpu(std::span<const ref::Scene>(&ktx2.scene, 1), ref::runCpuPhase(ktx2.scene, job), job, false);
        EXPECT_EQ(gpu.compressedUploads(), 4);
        EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    }
    const GpuScene gpu(std::span<const ref::Scene>(&png.scene, 1), ref::runCpuPhase(png.scene, job), job, false);
    EXPECT_EQ(gpu.compressedUploads(), 0);
}

// The largest |GPU − CPU| over every posed position, normal and tangent component of the job.
float maxSkinningDifference(const ref::Scene& scene, const ref::Job& job) {
    const ref::CpuPhase cpu = ref::runCpuPhase(scene, job);
    GpuScene gpu(std::span<const ref::Scene>(&scene, 1), cpu, job, /*deindexed=*/false);
    gpu.skin();
    float worst = 0.0f;
    for (GpuDraw& d : gpu.draws()) {
        const ref::PosedPrimitive& want = cpu.posed.meshes[d.posedMesh].primitives[d.primitive];
        glBindBuffer(GL_ARRAY_BUFFER, d.posed.id());
        const auto* got = static_cast<const float*>(glMapBufferRange(GL_ARRAY_BUFFER, 0, d.vertices * 10 * sizeof(float), GL_MAP_READ_BIT));
        EXPECT_NE(got, nullptr);
        if (!got) return INFINITY;
        for (GLsizei v = 0; v < d.vertices; ++v)
            for (int c = 0; c < 3; ++c) {
                worst = std::max(worst, std::fabs(got[v * 10 + c] - want.positions[v][c]));
                worst = std::max(worst, std::fabs(got[v * 10 + 3 + c] - want.normals[v][c]));
                worst = std::max(worst, std::fabs(got[v * 10 + 6 + c] - want.tangents[v][c]));
            }
        glUnmapBuffer(GL_ARRAY_BUFFER);
    }
    return worst;
}

TEST(GlesSkinning, TransformFeedbackMatchesOhrefWithMorphs) {
    std::string why;
    if (!eglAvailable(&why)) GTEST_SKIP() << "no EGL display with OpenGL ES 3.0 here: " << why;
    const ref::Job blink = ref::loadJob(OHREF_SOURCE_DIR "/golden/jobs/human_pose_jaw_blink.json");
    const ref::LoadResult loaded = ref::loadScene(blink.scene);
    EglContext context;
    for (ref::MorphOrder order : {ref::MorphOrder::AfterSkinning, ref::MorphOrder::BeforeSkinning}) {
        ref::Job job = blink;
        job.morphOrder = order;
        // Metres and unit vectors: a few float ulps (the GPU may contract a·b + c into an FMA).
        EXPECT_LE(maxSkinningDifference(loaded.scene, job), 1e-6f);
    }
}

// Targets that carry no FACS weight are added after the FACS weights, as ohref adds them
// (ref::activeMorphs): RobotExpressive's face with a job's "Angry" and "Sad", over its Idle clip.
TEST(GlesSkinning, TargetsWithWeightsOfTheirOwnMatchOhref) {
    const std::string robot = OHREF_SHARED_DIR "/assets/RobotExpressive/RobotExpressive.glb";
    if (!std::filesystem::exists(robot)) GTEST_SKIP() << "needs ../shared/assets: no " << robot;
    std::string why;
    if (!eglAvailable(&why)) GTEST_SKIP() << "no EGL display with OpenGL ES 3.0 here: " << why;
    ref::Job job = ref::defaultJob();
    job.scene = robot;
    job.pose.time = 0.7f;
    job.pose.clipsGiven = true;
    job.pose.clips = {ref::ClipDesc{"Idle"}};
    job.pose.morphWeights = {{"Angry", 1.0f}, {"Sad", 0.5f}};
    const ref::LoadResult loaded = ref::loadScene(job);
    const ref::CpuPhase cpu = ref::runCpuPhase(loaded.scene, job);
    std::size_t own = 0;
    for (const ref::PosedMesh& m : cpu.posed.meshes)
        for (const ref::Primitive& p : loaded.scene.meshes[m.mesh].primitives)
            own += ref::activeMorphs(loaded.scene, cpu.pose, m.node, p).size();
    EXPECT_EQ(own, 6u);  // the Head's three primitives, two targets each
    EglContext context;
    // Positions up to 5 units: a few float ulps.
    EXPECT_LE(maxSkinningDifference(loaded.scene, job), 4e-6f);
}

}  // namespace
}  // namespace ohref::gles
