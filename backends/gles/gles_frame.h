// backends/gles/gles_frame.h: the OpenHuman frame through GLES 3.0, pass by pass, read back
// into ohref's Frame so that ref::writeFrameExr writes the same layers and parts as `ohref render`.
//
// docs/pipeline.md's passes as GL work (docs/gles.md has the list and what each decides):
//   cpu      ohref's CPU phase (ref::runCpuPhase): pose, culling, camera — the same code path;
//   upload   the draws' bind-pose vertices, palette, morph deltas and material textures;
//   skin     docs/pipeline.md §5.2 by transform feedback (gpu_scene.h);
//   shadow   DEPTH_COMPONENT24 from the key light, no culling, then a shader copy into R32F;
//   forward  raster + PBR into RGBA16F hdr_color, sss_accum (RGBA16F: RGB16F is not
//            colour-renderable under EXT_color_buffer_float), and an RGBA32F surface target
//            (view depth, skin mask, background mask); its depth copied into R32F;
//   sss, bloom, dof, tonemap, fxaa, blit as post/*.h, each into its own target.
// Every pass writes a target of its own (no ping-pong reuse), so all buffers are read back after
// the frame and the timings (glFinish after each pass) contain no read-back.
//
// --mode ids renders unlit, flat triangle IDs instead (renderIds): ohref's source-triangle
// numbers (raster/draw.h: drawBase[d] + t) in an R32UI target, with the forward pass's culling,
// alpha test and depth test; the frame's `triangle_id` layer then holds those numbers, not ohref's
// rasterized-setup indices (ids_check.h compares them through ohref's setup → source map).
#pragma once

#include "backends/gles/gpu_ibl.h"
#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "ref/scene/scene.h"

#include <memory>
#include <string>
#include <vector>

namespace ohref::gles {

// Diagnostics that take one llvmpipe difference out of the comparison (docs/gles.md); both off
// renders as the engine does.
struct GlesOptions {
    bool snapVertices = false;  // window x, y rounded to 1/snapSteps pixel in the vertex shader
    float snapSteps = 256.0f;   // ohref's 8 sub-pixel bits; 16 reproduces SwiftShader's 4
    bool explicitLod = false;   // material textures at textureLod(log2 ρ) from dFdx/dFdy
    bool engineTextures = false;  // material textures as SRGB8/RGBA8 + glGenerateMipmap
};

class GlesRenderer {
  public:
    // Compiles every program; needs a current context (EglContext).
    explicit GlesRenderer(const GlesOptions& options = {});
    ~GlesRenderer();
    GlesRenderer(const GlesRenderer&) = delete;
    GlesRenderer& operator=(const GlesRenderer&) = delete;

    // The frame; frame.timings gets each pass's wall time, glFinish included.
    // `scenes`: one per character of the job, in order (ref::loadJobScenes).
    ref::Frame renderFrame(std::span<const ref::Scene> scenes, const ref::Job& job, const GpuIbl* ibl);
    ref::Frame renderFrame(const ref::Scene& scene, const ref::Job& job, const GpuIbl* ibl) {
        return renderFrame(std::span<const ref::Scene>(&scene, 1), job, ibl);
    }

    // --mode ids: depth and triangle_id (source numbers) at the internal size.
    ref::Frame renderIds(std::span<const ref::Scene> scenes, const ref::Job& job);
    ref::Frame renderIds(const ref::Scene& scene, const ref::Job& job) { return renderIds(std::span<const ref::Scene>(&scene, 1), job); }

    struct Programs;  // the compiled passes (gles_frame.cpp)

  private:
    GlesOptions options_;
    std::unique_ptr<Programs> programs_;
};

// The layers a GLES frame writes: every AOV of the frame except triangle_id (frame mode), or
// depth and triangle_id (ids mode).
std::vector<std::string> glesAovs(const ref::Frame& frame, bool idsMode);

}  // namespace ohref::gles
