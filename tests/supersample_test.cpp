// tests/supersample_test.cpp: output.supersample (docs/post.md "Supersampling"): K = 1 is
// the plain pass list (and the golden set, whose hashes predate supersampling, checks that it is
// the plain frame bit for bit), the pass list changes as documented, the resolve is a box filter,
// and the built-in frame converges: its error against a K = 8 render falls as K goes 1, 2, 4.
#include "ref/scene/builtin/builtin_human.h"
#include "ref/verify/flip.h"
#include "ref/frame/frame.h"
#include "ref/scene/job.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ohref::ref {
namespace {

Job smallJob(int k, int width = 96, int height = 54) {
    Job job = defaultJob();
    job.width = width;
    job.height = height;
    job.supersample = k;
    return job;
}

std::vector<float> rgb(const raster::Image<raster::Rgba8>& image) {
    std::vector<float> out;
    for (const raster::Rgba8& p : image.pixels)
        for (std::uint8_t c : {p.r, p.g, p.b}) out.push_back(static_cast<float>(c) / 255.0f);
    return out;
}

double rmse(const std::vector<float>& a, const std::vector<float>& b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += (static_cast<double>(a[i]) - b[i]) * (static_cast<double>(a[i]) - b[i]);
    return std::sqrt(sum / static_cast<double>(a.size()));
}

TEST(Supersample, PassesAndSizes) {
    Job job = smallJob(3);
    job.dof.enabled = true;
    std::vector<std::string> names;
    for (const PassDesc& p : framePasses(job)) names.push_back(p.name);
    EXPECT_NE(std::find(names.begin(), names.end(), "resolve"), names.end());
    EXPECT_EQ(std::find(names.begin(), names.end(), "fxaa"), names.end()) << "FXAA is skipped when supersampled";
    const std::vector<BufferDesc> buffers = frameBufferDescs(job);
    EXPECT_EQ(findBuffer(buffers, "hdr_color")->width, 288);
    EXPECT_EQ(findBuffer(buffers, "hdr_color")->part, "supersampled");
    EXPECT_EQ(findBuffer(buffers, "hdr_resolved")->height, 54);
    EXPECT_EQ(findBuffer(buffers, "background_mask")->width, 96);
    // K = 1: the plain pass list, no resolve.
    names.clear();
    for (const PassDesc& p : framePasses(smallJob(1))) names.push_back(p.name);
    EXPECT_EQ(std::find(names.begin(), names.end(), "resolve"), names.end());
    EXPECT_NE(std::find(names.begin(), names.end(), "fxaa"), names.end());
}

TEST(Supersample, ResolveIsTheBlockMeanAndDofRunsAtTheOutputSize) {
    const Scene scene = builtinHuman();
    Job job = smallJob(2);
    job.dof.enabled = true;
    job.dof.focalDistance = 0.5f;
    job.dof.focalRange = 0.1f;
    const Frame frame = renderFrame(scene, job);
    const FrameBuffers& fb = frame.buffers;
    ASSERT_EQ(fb.hdrSss.width, 192);
    ASSERT_EQ(fb.hdrResolved.width, 96);
    for (int y = 0; y < 54; y += 7)
        for (int x = 0; x < 96; x += 5) {
            float sum = 0.0f;
            for (int j = 0; j < 2; ++j)
                for (int i = 0; i < 2; ++i) sum += fb.hdrSss(2 * x + i, 2 * y + j).g.toFloat();
            EXPECT_NEAR(fb.hdrResolved(x, y).g.toFloat(), sum / 4.0f, std::fabs(sum / 4.0f) * 1e-3f + 1e-7f) << x << ", " << y;
            EXPECT_EQ(fb.viewDepthResolved(x, y), fb.viewDepth(2 * x + 1, 2 * y + 1));
        }
    EXPECT_EQ(fb.hdrDof.width, 96);
    EXPECT_EQ(fb.finalImage.width, 96);
    EXPECT_TRUE(fb.ldrFxaa.empty());
}

// The error against K = 8 (RMSE of the final image's codes/255 and mean ꟻLIP) falls as K goes 1,
// 2, 4, at 320×180 (at 96×54 the face is so few pixels that K = 1's FXAA is as close as K = 2).
TEST(Supersample, TheBuiltinFrameConvergesAsKGrows) {
    const Scene scene = builtinHuman();
    const std::vector<float> truth = rgb(renderFrame(scene, smallJob(8, 320, 180)).buffers.finalImage);
    std::vector<double> errors, flips;
    for (int k : {1, 2, 4}) {
        const std::vector<float> image = rgb(renderFrame(scene, smallJob(k, 320, 180)).buffers.finalImage);
        errors.push_back(rmse(image, truth));
        flips.push_back(flipMean(flipErrorMap(FlipParams{}, image, truth, 320, 180)));
    }
    for (std::size_t i = 1; i < errors.size(); ++i) {
        EXPECT_LT(errors[i], errors[i - 1] * 0.85) << "RMSE at K = " << (1 << i);
        EXPECT_LT(flips[i], flips[i - 1] * 0.85) << "FLIP at K = " << (1 << i);
    }
    RecordProperty("rmse_k1_k2_k4", std::to_string(errors[0]) + " " + std::to_string(errors[1]) + " " + std::to_string(errors[2]));
    RecordProperty("flip_k1_k2_k4", std::to_string(flips[0]) + " " + std::to_string(flips[1]) + " " + std::to_string(flips[2]));
    std::printf("supersample convergence vs K=8: RMSE %.5f %.5f %.5f, FLIP %.5f %.5f %.5f\n", errors[0], errors[1], errors[2], flips[0],
                flips[1], flips[2]);
}

}  // namespace
}  // namespace ohref::ref
