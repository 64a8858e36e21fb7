// backends/gles/gles_test.cpp: the GLES backend's rasterization agreement with ohref, in CTest.
//
// Renders the built-in default job's triangle IDs through GLES (--mode ids) and with ohref at
// 320×180 and asserts the bar: ≥ 99.9 % of the covered pixels agree and no disagreement
// lies off an edge (ids_check.h). Skips, saying why, where no EGL display or ES 3.0 context can
// be created.
#include "backends/gles/egl_context.h"
#include "backends/gles/gles_frame.h"
#include "backends/gles/ids_check.h"
#include "ref/cpu_phase.h"
#include "ref/visibility_check.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ohref::gles
