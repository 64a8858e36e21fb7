// ref/frame.h: one OpenHuman frame, PIPELINE.md "Passes, in order", as a short list of calls.
//
// The frame function is kPasses as calls: each pass reads named buffers and writes named
// buffers, and nothing else. A pass the quality preset disables (PIPELINE.md "Quality presets")
// is not run at all, and its buffers stay empty; `Frame::timings` lists the passes that ran.
#pragma once

#include "raster/draw.h"
#include "raster/formats.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "ref/cpu_phase.h"
#include "ref/job.h"
#include "ref/scene.h"
#include "post/bloom.h"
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
    std::string_view presets;  // "" when every preset runs it, else which presets do
};

// PIPELINE.md's passes in order.
inline constexpr std::array<PassInfo, 11> kPasses = {{
    {"cpu", "scene, job", "pose, posed meshes, culling", ""},
    {"shadow", "posed meshes", "shadow_depth", ""},
    {"textures", "scene textures", "mip chains", ""},
    {"raster", "posed meshes, camera, mip chains (alpha test)", "visibility (depth, triangle_id)", ""},
    {"forward", "visibility, materials, lights, shadow_depth, ibl", "hdr_color, sss_accum, skin_mask, view_depth", ""},
    {"sss", "hdr_color, sss_accum, skin_mask, view_depth", "sss_blurred, hdr_sss", "high, medium"},
    {"bloom", "hdr (latest)", "bloom levels, hdr_bloom", "high, medium"},
    {"dof", "hdr (latest), view_depth, background mask", "hdr_dof", "high, when dof.enabled"},
    {"tonemap", "hdr (latest)", "ldr_tonemap", ""},
    {"fxaa", "ldr_tonemap", "ldr_fxaa", "high (preset 29), medium (15)"},
    {"blit", "ldr (latest)", "final (canvas size)", ""},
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
    raster::Image<std::uint8_t> backgroundMask;  // 1: clear colour or a background mesh (DoF)
    raster::Image<raster::Rgb16f> sssBlurred;    // SSS_ACCUM after the separable blur
    raster::Image<raster::Rgba16f> hdrSss;       // HDR_COLOR after the SSS composite
    post::BloomScratch bloom;                    // bright pass and the 4 down / up levels
    raster::Image<raster::Rgba16f> hdrBloom;     // HDR after bloom
    raster::Image<raster::Rgba16f> hdrDof;       // HDR after DoF
    raster::Image<raster::Rgba8> ldrTonemap;
    raster::Image<raster::Rgba8> ldrFxaa;
    raster::Image<raster::Rgba8> finalImage;  // canvas size, alpha 1
};

struct Frame {
    CpuPhase cpu;
    std::vector<DrawSource> drawSources;
    FrameBuffers buffers;
    std::vector<PassTiming> timings;  // wall time of each pass that ran, in order
    int internalWidth = 0, internalHeight = 0;  // 50 % of the canvas at quality low
    bool ran(std::string_view pass) const;
};

// The preset's index as shading/shadow.h counts them: 0 high, 1 medium, 2 low.
int qualityIndex(Quality q);

// The internal resolution of a preset (PIPELINE.md "Quality presets").
void internalSize(Quality q, int canvasWidth, int canvasHeight, int& width, int& height);

// Renders the job's frame of `scene` lit by `ibl` (the job's environment, ref/ibl_cache.h; null:
// no image-based light). The job's width/height are the canvas; the internal size is the
// preset's. Runs in the caller's oneTBB arena; the result does not depend on its size.
Frame renderFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl = nullptr);

}  // namespace ohref::ref
