// ref/frame/frame_passes.h: the reference's implementation of each pass of the table
// (ref/frame/pass_table.h's `run` column), and what they share while a frame runs. Private to
// ref/frame: runFrame (ref/frame/frame.cpp) makes the context and calls the passes.
//
// A pass reads the buffers its FramePass lists as inputs and writes those it lists as outputs,
// each through imageSlot; the kernels are post/'s, shading/'s and raster/'s. What is no buffer
// (the draw calls, the materials' mip chains, the rasterized triangle list) is built on first use
// by the ensure* functions, in the same order whichever range of passes runs.
#pragma once

#include "ref/frame/frame.h"
#include "post/sss.h"
#include "raster/check.h"
#include "ref/frame/materials.h"
#include "shading/forward.h"

#include <span>
#include <string_view>
#include <vector>

namespace ohref::ref {

struct FrameContext {
    std::span<const Scene> scenes;  // one per character of the job
    const Scene& scene;             // the first character's
    const Job& job;
    const shading::IblMaps* ibl;
    const GivenBuffers* given;
    Frame& frame;
    std::vector<TextureSet> textures;  // one per character
    int quality = 0;  // qualityIndex
    bool drawsBuilt = false, forwardDrawsBuilt = false, assembled = false;
    std::vector<raster::DrawCall> draws;
    std::vector<shading::ForwardDraw> forwardDraws;
    FrameScratch& scratch;  // the SSS blur's float planes (shared by both directions), then DoF's
    bool scratchKept = false;  // the caller's: kept across frames (else the frame's own)

    FrameContext(std::span<const Scene> s, const Job& j, const shading::IblMaps* i, const GivenBuffers* g, Frame& f, FrameScratch& sc)
        : scenes(s), scene(s.front()), job(j), ibl(i), given(g), frame(f), quality(qualityIndex(j.quality)), scratch(sc) {
        textures.reserve(s.size());
        for (const Scene& scene : s) textures.emplace_back(scene);
    }
    bool isGiven(BufferId id) const { return given && given->count(std::string(bufferName(id))); }
    FrameBuffers& fb() { return frame.buffers; }
};

// Draw calls: every primitive of every mesh the CPU phase did not cull, in character order, then
// node order. Built
// once the posed meshes are final (after the CPU phase and a given posed_vertices).
void ensureDraws(FrameContext& c);
// The mip chains the drawn materials use ("textures" in the timings) and the forward pass's
// view of each draw.
void ensureForwardDraws(FrameContext& c);

// The image of buffer `id`, which a pass reads or writes as a T (checked).
template <class T>
raster::Image<T>& imageOf(FrameBuffers& fb, BufferId id) {
    const ImageSlot slot = imageSlot(fb, id);
    raster::Image<T>* const* image = std::get_if<raster::Image<T>*>(&slot);
    OHREF_CHECK(image != nullptr, "a pass names an image buffer of its own type");
    return **image;
}

// The passes (the table's `run` column).
void runSkinning(FrameContext& c, const FramePass& p);
void runShadow(FrameContext& c, const FramePass& p);
void runRaster(FrameContext& c, const FramePass& p);
void runForward(FrameContext& c, const FramePass& p);
void runSssBlur(FrameContext& c, const FramePass& p);
void runSssComposite(FrameContext& c, const FramePass& p);
void runResolve(FrameContext& c, const FramePass& p);
void runBloomBright(FrameContext& c, const FramePass& p);
void runBloomDown(FrameContext& c, const FramePass& p);
void runBloomUp(FrameContext& c, const FramePass& p);
void runBloomUpsample(FrameContext& c, const FramePass& p);
void runBloomComposite(FrameContext& c, const FramePass& p);
void runDofMask(FrameContext& c, const FramePass& p);
void runDof(FrameContext& c, const FramePass& p);
void runTonemap(FrameContext& c, const FramePass& p);
void runFxaa(FrameContext& c, const FramePass& p);
void runBlit(FrameContext& c, const FramePass& p);

}  // namespace ohref::ref
