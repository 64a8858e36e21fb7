// tests/simd_frame_test.cpp: a whole frame (the built-in human at high, DoF on) with every
// Highway target this build compiled forced in turn (raster/simd_targets.h), the one-lane scalar fallback included: the
// post passes' buffers and the final image are the same bytes on each.
#include "raster/simd_targets.h"  // before Highway: the same target list as the passes

#include "ref/frame/frame.h"
#include "ref/frame/pass_table.h"
#include "ref/scene/builtin/builtin_human.h"
#include "ref/scene/job.h"

#include <gtest/gtest.h>
#include <hwy/highway.h>
#include <hwy/targets.h>

#include <cstring>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

template <class T>
bool sameBytes(const raster::Image<T>& a, const raster::Image<T>& b) {
    return a.width == b.width && a.height == b.height &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(T)) == 0;
}

// The post passes' buffers and the final image of `frame` are `reference`'s bytes.
void expectSamePostBuffers(const Frame& frame, const Frame& reference, const std::string& name) {
    const FrameBuffers &a = frame.buffers, &b = reference.buffers;
    EXPECT_TRUE(sameBytes(a.sssHorizontal, b.sssHorizontal)) << name;
    EXPECT_TRUE(sameBytes(a.sssBlurred, b.sssBlurred)) << name;
    EXPECT_TRUE(sameBytes(a.hdrSss, b.hdrSss)) << name;
    EXPECT_TRUE(sameBytes(a.hdrBloom, b.hdrBloom)) << name;
    EXPECT_TRUE(sameBytes(a.hdrDof, b.hdrDof)) << name;
    EXPECT_TRUE(sameBytes(a.ldrTonemap, b.ldrTonemap)) << name;
    EXPECT_TRUE(sameBytes(a.ldrFxaa, b.ldrFxaa)) << name;
    EXPECT_TRUE(sameBytes(a.finalImage, b.finalImage)) << name;
}

// The built-in job at 192×108 with DoF on, so every vectorized pass runs.
Job smallDofJob() {
    Job job = defaultJob();
    job.width = 192;
    job.height = 108;
    job.dof.enabled = true;
    return job;
}

// docs/post.md "Vector forms": the same frame bytes whatever target the dispatch picks.
TEST(SimdFrame, SameBitsOnEveryCompiledTarget) {
    const Scene scene = builtinHuman();
    const Job job = smallDofJob();
    const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
    ASSERT_GE(targets.size(), 2u) << "the scalar fallback and at least one x86 target";
    hwy::SetSupportedTargetsForTest(targets.back());  // the lowest: the scalar fallback
    const Frame reference = renderFrame(scene, job);
    ASSERT_FALSE(reference.buffers.hdrDof.empty()) << "DoF ran";
    for (std::int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        const Frame frame = renderFrame(scene, job);
        expectSamePostBuffers(frame, reference, hwy::TargetName(target));
    }
    hwy::SetSupportedTargetsForTest(0);
}

// ref/frame/frame.h FrameScratch: one scratch kept across frames (first a larger canvas, then the
// small frame on every target, its planes stale from the previous frame) gives the bytes of
// frames that each make their own.
TEST(SimdFrame, ScratchKeptAcrossFramesSameBits) {
    const Scene scene = builtinHuman();
    const Job job = smallDofJob();
    const Frame reference = renderFrame(scene, job);
    FrameScratch scratch;
    Job larger = job;
    larger.width = 256;
    larger.height = 144;
    ASSERT_FALSE(renderFrame(scene, larger, nullptr, scratch).buffers.hdrDof.empty()) << "DoF ran";
    for (std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
        hwy::SetSupportedTargetsForTest(target);
        const Frame frame = renderFrame(scene, job, nullptr, scratch);
        expectSamePostBuffers(frame, reference, hwy::TargetName(target));
    }
    hwy::SetSupportedTargetsForTest(0);
}

// Every buffer of `frame` holds `reference`'s bytes, and a buffer the reference did not produce is
// empty (nothing of a recycled frame leaks into one that did not run the pass).
void expectSameBuffers(const Frame& frame, const Frame& reference, const std::string& name) {
    for (int b = 0; b < kBufferCount; ++b) {
        const std::string_view buffer = bufferName(static_cast<BufferId>(b));
        const std::span<const std::byte> got = frameBufferBytes(frame, buffer), want = frameBufferBytes(reference, buffer);
        EXPECT_TRUE(got.size() == want.size() && (got.empty() || std::memcmp(got.data(), want.data(), got.size()) == 0))
            << name << ": " << buffer << " (" << got.size() << " vs " << want.size() << " bytes)";
    }
}

// FrameScratch::recycle: a frame rendered on the buffers of a recycled one (of the same size, of
// another size, with and without DoF) has the bytes of a frame rendered on new buffers.
TEST(SimdFrame, RecycledBuffersSameBits) {
    const Scene scene = builtinHuman();
    const Job dofJob = smallDofJob();
    Job plainJob = dofJob;
    plainJob.dof.enabled = false;
    Job moved = dofJob;  // another view: no pixel of the recycled buffers may survive
    moved.camera.position.x += 0.05f;
    moved.camera.position.z += 0.1f;
    Job larger = dofJob;
    larger.width = 256;
    larger.height = 144;
    const Frame dofReference = renderFrame(scene, dofJob), plainReference = renderFrame(scene, plainJob),
                movedReference = renderFrame(scene, moved);
    FrameScratch scratch;
    scratch.recycle(renderFrame(scene, larger, nullptr, scratch));
    const std::pair<const Job*, const Frame*> sequence[] = {
        {&dofJob, &dofReference}, {&moved, &movedReference}, {&plainJob, &plainReference}, {&dofJob, &dofReference}};
    int i = 0;
    for (const auto& [job, reference] : sequence) {
        Frame frame = renderFrame(scene, *job, nullptr, scratch);
        expectSameBuffers(frame, *reference, "frame " + std::to_string(i++));
        scratch.recycle(std::move(frame));
    }
}

}  // namespace
}  // namespace ohref::ref
