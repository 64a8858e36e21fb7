// ref/frame.h: one OpenHuman frame, PIPELINE.md "Passes, in order", as a short list of calls.
//
// The frame function is kPasses as calls: each pass reads named buffers and writes named
// buffers, and nothing else. Passes that later issues add (shadow map, IBL, SSS, bloom, DoF,
// FXAA, upscale) are listed with the issue that brings them, so the table says what this build
// renders and what it does not yet.
#pragma once

#include "raster/draw.h"
#include "raster/formats.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "ref/cpu_phase.h"
#include "ref/job.h"
#include "ref/scene.h"
#include "shading/ibl.h"
#include "shading/shadow.h"

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace ohref::ref {

struct PassInfo {
    std::string_view name;     // the CLI's, the stats' and the EXR layer's name
    std::string_view inputs;
    std::string_view outputs;
    std::string_view status;   // "" when this build runs it, else the issue that brings it
};

// PIPELINE.md's passes in order.
inline constexpr std::array<PassInfo, 11> kPasses = {{
    {"cpu", "scene, job", "pose, posed meshes, culling", ""},
    {"shadow", "posed meshes", "shadow_depth", ""},
    {"textures", "scene textures", "mip chains", ""},
    {"raster", "posed meshes, camera, mip chains (alpha test)", "visibility (depth, triangle_id)", ""},
    {"forward", "visibility, materials, lights, shadow_depth, ibl", "hdr_color, sss_accum, skin_mask, view_depth", ""},
    {"sss", "hdr_color, sss_accum, depth", "hdr_color", "issue 5"},
    {"bloom", "hdr_color", "hdr_color, bloom levels", "issue 5"},
    {"dof", "hdr_color, depth", "hdr_color", "issue 5"},
    {"tonemap", "hdr_color", "ldr_tonemap", ""},
    {"fxaa", "ldr_tonemap", "ldr_fxaa", "issue 5"},
    {"blit", "ldr_tonemap", "final", ""},
}};

struct PassTiming {
    std::string pass;
    double ms = 0.0;
};

// Which posed primitive each draw call of the frame is (culled meshes make no draws).
struct DrawSource {
    int posedMesh = -1;
    int primitive = -1;
};

struct FrameBuffers {
    shading::ShadowFit shadowFit;         // the key light's orthographic fit (PIPELINE.md step 3)
    shading::ShadowMap shadowMap;         // DEPTH_COMPONENT24, the preset's size
    raster::AssembledDraws draws;        // the rasterized triangles, in submission order
    raster::VisibilityBuffer visibility;  // depth (DEPTH_COMPONENT24) and triangle_id
    raster::Image<raster::Rgba16f> hdrColor;
    raster::Image<raster::Rgb16f> sssAccum;
    raster::Image<std::uint8_t> skinMask;  // 1 where a skin material won the pixel
    raster::Image<float> viewDepth;        // linear view depth, metres (0: nothing drawn)
    raster::Image<raster::Rgba8> ldrTonemap;
    raster::Image<raster::Rgba8> finalImage;  // canvas size, alpha 1
};

struct Frame {
    CpuPhase cpu;
    std::vector<DrawSource> drawSources;
    FrameBuffers buffers;
    std::vector<PassTiming> timings;  // wall time of each pass that ran, in order
};

// Renders the job's frame of `scene` lit by `ibl` (the job's environment, ref/ibl_cache.h; null:
// no image-based light). The job's width/height are the canvas (and, for now, the internal)
// size. Runs in the caller's oneTBB arena; the result does not depend on its size.
Frame renderFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl = nullptr);

}  // namespace ohref::ref
