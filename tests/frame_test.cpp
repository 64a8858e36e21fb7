// tests/frame_test.cpp: whole frames of the built-in human (docs/pipeline.md §5).
#include "ref/scene/builtin/builtin_human.h"
#include "ref/frame/frame.h"
#include "ref/scene/job.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstring>

namespace ohref::ref {
namespace {

Job smallJob() {
    Job job = defaultJob();
    job.width = 320;
    job.height = 180;
    return job;
}

Frame renderWithThreads(const Scene& scene, const Job& job, int threads) {
    Frame frame;
    tbb::task_arena(threads).execute([&] { frame = renderFrame(scene, job); });
    return frame;
}

template <class T>
bool sameBytes(const raster::Image<T>& a, const raster::Image<T>& b) {
    return a.width == b.width && a.height == b.height &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(T)) == 0;
}

// docs/architecture.md §7: the same frame for 1, 2 and 7 threads, bit for bit, in every buffer.
TEST(Frame, SameBitsForOneTwoAndSevenThreads) {
    const Scene scene = builtinHuman();
    const Job job = smallJob();
    const Frame one = renderWithThreads(scene, job, 1);
    for (int threads : {2, 7}) {
        const Frame many = renderWithThreads(scene, job, threads);
        EXPECT_EQ(many.buffers.visibility.triangle, one.buffers.visibility.triangle) << threads << " threads";
        EXPECT_EQ(many.buffers.visibility.depth, one.buffers.visibility.depth) << threads << " threads";
        EXPECT_TRUE(sameBytes(many.buffers.hdrColor, one.buffers.hdrColor)) << threads << " threads";
        EXPECT_TRUE(sameBytes(many.buffers.sssAccum, one.buffers.sssAccum)) << threads << " threads";
        EXPECT_TRUE(sameBytes(many.buffers.finalImage, one.buffers.finalImage)) << threads << " threads";
    }
}

// The default frame: the bust covers the centre, skin pixels write SSS_ACCUM and non-skin pixels
// do not, the backdrop fills the corners, the emissive lamp is brighter than the bloom threshold,
// and the canvas has alpha 1 everywhere.
TEST(Frame, DefaultFrameHasBustBackdropAndLamp) {
    const Scene scene = builtinHuman();
    ASSERT_TRUE(scene.materials[0].sss);
    const Job job = smallJob();
    const Frame frame = renderWithThreads(scene, job, 2);
    const FrameBuffers& fb = frame.buffers;
    const auto meshAt = [&](int x, int y) {
        const std::uint32_t id = fb.visibility.triangleAt(x, y);
        if (id == raster::kNoTriangle) return std::string("none");
        const DrawSource& src = frame.drawSources[fb.draws.drawOf(fb.draws.triangles[id].source)];
        return scene.nodes[frame.cpu.posed.meshes[src.posedMesh].node].name;
    };
    EXPECT_EQ(meshAt(160, 90), "bust");  // the face, centre of the frame
    EXPECT_EQ(meshAt(2, 2), "backdrop");
    EXPECT_EQ(meshAt(318, 178), "floor");
    // Skin writes its diffuse radiance to SSS_ACCUM; the backdrop writes 0.
    EXPECT_GT(fb.sssAccum(160, 90).r.toFloat(), 0.0f);
    EXPECT_EQ(fb.sssAccum(2, 2).r.toFloat(), 0.0f);
    float lampMax = 0.0f;
    for (int y = 0; y < job.height; ++y)
        for (int x = 0; x < job.width; ++x)
            if (meshAt(x, y) == "lamp") lampMax = std::max(lampMax, fb.hdrColor(x, y).r.toFloat());
    EXPECT_GT(lampMax, 0.9f) << "the lamp must reach the bloom threshold";
    for (const raster::Rgba8& p : fb.finalImage.pixels) ASSERT_EQ(p.a, 255);
    // At high with DoF off and no supersampling, every pass of kPasses but dof and resolve ran, in the table's order.
    std::vector<std::string> ran;
    for (const PassInfo& p : kPasses)
        if (p.name != "dof" && p.name != "resolve") ran.push_back(std::string(p.name));
    ASSERT_EQ(frame.timings.size(), ran.size());
    for (std::size_t i = 0; i < ran.size(); ++i) EXPECT_EQ(frame.timings[i].pass, ran[i]);
}

// docs/pipeline.md §5.1: looking up above the bust culls it, and culled meshes make no draw calls.
TEST(Frame, CulledMeshesAreNotDrawn) {
    const Scene scene = builtinHuman();
    Job job = smallJob();
    job.camera.position = {0.0f, 2.0f, 0.75f};
    job.camera.target = {0.0f, 2.2f, 0.0f};  // look up, above the bust: only the backdrop and maybe the lamp
    const Frame frame = renderWithThreads(scene, job, 2);
    EXPECT_GT(frame.cpu.culledMeshes, 0);
    for (const DrawSource& d : frame.drawSources) EXPECT_FALSE(frame.cpu.posed.meshes[d.posedMesh].culled);
}

}  // namespace
}  // namespace ohref::ref

namespace ohref::ref {
namespace {

// docs/pipeline.md §4: low renders at 50 % and upscales, with no SSS, bloom or FXAA;
// medium runs no DoF and FXAA preset 15; high with dof.enabled runs DoF. Skipped passes do not
// run at all (their buffers stay empty).
TEST(Frame, PresetsRunTheirPasses) {
    const Scene scene = builtinHuman();
    Job job = smallJob();
    job.dof.enabled = true;
    job.quality = Quality::Low;
    const Frame low = renderWithThreads(scene, job, 2);
    EXPECT_EQ(low.internalWidth, 160);
    EXPECT_EQ(low.internalHeight, 90);
    EXPECT_EQ(low.buffers.hdrColor.width, 160);
    EXPECT_EQ(low.buffers.finalImage.width, 320);
    EXPECT_EQ(low.buffers.shadowMap.size, 512);
    for (const char* pass : {"sss", "bloom", "dof", "fxaa"}) EXPECT_FALSE(low.ran(pass)) << pass;
    EXPECT_TRUE(low.buffers.hdrSss.empty());
    EXPECT_TRUE(low.buffers.ldrFxaa.empty());
    EXPECT_TRUE(low.ran("blit"));

    job.quality = Quality::Medium;
    const Frame medium = renderWithThreads(scene, job, 2);
    EXPECT_EQ(medium.internalWidth, 320);
    EXPECT_EQ(medium.buffers.shadowMap.size, 1024);
    EXPECT_TRUE(medium.ran("sss") && medium.ran("bloom") && medium.ran("fxaa"));
    EXPECT_FALSE(medium.ran("dof"));

    job.quality = Quality::High;
    job.dof.focalDistance = 0.75f;  // the face; the backdrop (1.35 m) is out of focus
    job.dof.focalRange = 0.1f;
    const Frame high = renderWithThreads(scene, job, 2);
    EXPECT_TRUE(high.ran("dof"));
    // DoF never changes a character pixel (the face), and does change some background pixel.
    int changed = 0;
    for (int y = 0; y < job.height; ++y)
        for (int x = 0; x < job.width; ++x) {
            const bool background = high.buffers.backgroundMask(x, y) == 1;
            const bool same = high.buffers.hdrDof(x, y) == high.buffers.hdrBloom(x, y);
            if (!background) {
                ASSERT_TRUE(same) << "character pixel (" << x << ", " << y << ") changed by DoF";
            }
            changed += background && !same;
        }
    EXPECT_GT(changed, 100);
}

// docs/architecture.md §7: the whole frame, every preset, 1, 2 and 7 threads: the same bytes.
TEST(Frame, EveryPresetGivesTheSameBytesForOneTwoAndSevenThreads) {
    const Scene scene = builtinHuman();
    for (Quality q : {Quality::High, Quality::Medium, Quality::Low}) {
        Job job = smallJob();
        job.quality = q;
        job.dof.enabled = true;
        const Frame one = renderWithThreads(scene, job, 1);
        for (int threads : {2, 7}) {
            const Frame many = renderWithThreads(scene, job, threads);
            EXPECT_TRUE(sameBytes(many.buffers.finalImage, one.buffers.finalImage)) << threads << " threads";
            EXPECT_TRUE(sameBytes(many.buffers.ldrTonemap, one.buffers.ldrTonemap)) << threads << " threads";
            if (q != Quality::Low) {
                EXPECT_TRUE(sameBytes(many.buffers.hdrBloom, one.buffers.hdrBloom)) << threads << " threads";
                EXPECT_TRUE(sameBytes(many.buffers.sssBlurred, one.buffers.sssBlurred)) << threads << " threads";
            }
        }
    }
}

}  // namespace
}  // namespace ohref::ref
