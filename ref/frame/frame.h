// ref/frame/frame.h: one OpenHuman frame, PIPELINE.md "Passes, in order", as a short list of calls.
//
// The frame is framePasses(job): each pass reads named buffers and writes named buffers, and
// nothing else (docs/passes.md). A pass the quality preset disables (PIPELINE.md "Quality
// presets") is not in the list, and its buffers stay empty. kPasses is the coarse view the
// timings, `--stats`, `ohref bench` and the golden set use: every pass of framePasses belongs to
// one of its groups ("sss_blur_h" to "sss", "bloom_down_2" to "bloom"); `Frame::timings` lists the
// groups that ran, in order.
//
// Pass isolation (issue 8): runFrame runs a range of the passes with some of their input
// buffers given (GivenBuffers, read from a backend's files by ref/frame/pass_inputs.h); every other
// buffer a pass of the range needs is produced by running the earlier passes that write it
// (passesToRun). A given buffer always wins: it replaces the reference's own wherever that is
// produced as a by-product. The CPU phase always runs (the camera, the culling and the posed
// meshes' structure come from it; it takes about a millisecond), and so do the texture
// uploads a rasterizing or shading pass needs; they are no buffers.
#pragma once

#include "raster/draw.h"
#include "raster/formats.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "ref/pose/cpu_phase.h"
#include "ref/scene/job.h"
#include "ref/pose/posed_vertices.h"
#include "ref/scene/scene.h"
#include "post/bloom.h"
#include "shading/ibl.h"
#include "shading/shadow.h"

#include <array>
#include <cstddef>
#include <functional>
#include <map>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace ohref::ref {

struct PassInfo {
    std::string_view name;     // the CLI's, the stats' and the EXR layer's name
    std::string_view inputs;
    std::string_view outputs;
    std::string_view presets;  // "" when every preset runs it, else which presets do
};

// PIPELINE.md's passes in order.
inline constexpr std::array<PassInfo, 12> kPasses = {{
    {"cpu", "scene, job", "pose, posed meshes, culling", ""},
    {"shadow", "posed meshes", "shadow_depth", ""},
    {"textures", "scene textures", "mip chains", ""},
    {"raster", "posed meshes, camera, mip chains (alpha test)", "visibility (depth, triangle_id)", ""},
    {"forward", "visibility, materials, lights, shadow_depth, ibl", "hdr_color, sss_accum, skin_mask, view_depth", ""},
    {"sss", "hdr_color, sss_accum, skin_mask, view_depth", "sss_horizontal, sss_blurred, hdr_sss", "high, medium"},
    {"resolve", "hdr (latest), view_depth", "hdr_resolved, view_depth_resolved", "with output.supersample > 1"},
    {"bloom", "hdr (latest)", "bloom levels, hdr_bloom", "high, medium"},
    {"dof", "hdr (latest), view_depth, triangle_id", "background_mask, hdr_dof", "high, when dof.enabled"},
    {"tonemap", "hdr (latest)", "ldr_tonemap", ""},
    {"fxaa", "ldr_tonemap", "ldr_fxaa", "high (preset 29), medium (15); not when supersampled"},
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
    raster::Image<raster::Rgb16f> sssHorizontal; // SSS_ACCUM after the horizontal blur (the temp RT)
    raster::Image<raster::Rgb16f> sssBlurred;    // SSS_ACCUM after the separable blur
    raster::Image<raster::Rgba16f> hdrSss;       // HDR_COLOR after the SSS composite
    raster::Image<raster::Rgba16f> hdrResolved;  // supersampled: the HDR box-filtered to the internal size
    raster::Image<float> viewDepthResolved;      // supersampled: view_depth of each block's centre sample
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
    int supersample = 1;                          // K: output.supersample
    int shadingWidth = 0, shadingHeight = 0;      // K × the internal size: raster, forward, SSS
    std::vector<std::string> passesRun;  // framePasses names, in order
    bool ran(std::string_view pass) const;  // a kPasses group
};

// The preset's index as shading/shadow.h counts them: 0 high, 1 medium, 2 low.
int qualityIndex(Quality q);

// The internal resolution of a preset (PIPELINE.md "Quality presets").
void internalSize(Quality q, int canvasWidth, int canvasHeight, int& width, int& height);

// How a buffer is stored (PIPELINE.md "Buffers the reference keeps"; docs/passes.md lists how
// each is read from and written to files).
enum class BufferFormat { Rgba16f, Rgb16f, R32f, Mask8, Depth24, R32ui, Rgba8, Vertices };
std::string_view formatName(BufferFormat format);

struct BufferDesc {
    std::string name;  // the EXR layer's name, the --input name
    BufferFormat format = BufferFormat::Rgba16f;
    int width = 0, height = 0;  // 0 × 0 for posed_vertices (its size is the scene's)
    std::string part;           // the EXR part `ohref render` writes it in ("" for posed_vertices)
};

// Every buffer of the job's frame, whether or not its preset produces it, in pipeline order.
std::vector<BufferDesc> frameBufferDescs(const Job& job);
// The description of `name`; null when there is no such buffer.
const BufferDesc* findBuffer(const std::vector<BufferDesc>& buffers, std::string_view name);

struct PassDesc {
    std::string name;   // `ohref pass NAME`
    std::string group;  // its kPasses entry
    std::vector<std::string> inputs, outputs;  // buffer names, for this job
};

// The passes the job's preset runs, in pipeline order, with the buffers each reads and writes.
std::vector<PassDesc> framePasses(const Job& job);

// The index of the pass called `name`, or of the first pass of the kPasses group `name`
// ("bloom" → "bloom_bright", "cpu" → "skinning"); −1 when neither.
int findPass(const std::vector<PassDesc>& passes, std::string_view name);
// The index one past the last pass of `name`'s group, or index + 1 for a single pass.
int passRangeEnd(const std::vector<PassDesc>& passes, std::string_view name);

// The passes that produce passes [first, last) given the buffers in `given`: those of the
// range and every earlier one that writes a buffer the range needs (transitively) and that is
// not given, plus the CPU phase; indices in pipeline order.
std::vector<int> passesToRun(const std::vector<PassDesc>& passes, int first, int last, const std::set<std::string>& given);

// A buffer handed to runFrame: its contents in the frame's own pixel types (depth and
// shadow_depth as DEPTH_COMPONENT24 codes in an Image<uint32_t>, masks as 0/1 bytes) and where it
// came from ("file.exr:layer", for messages).
using BufferData = std::variant<raster::Image<raster::Rgba16f>, raster::Image<raster::Rgb16f>, raster::Image<raster::Rgba8>,
                                raster::Image<float>, raster::Image<std::uint8_t>, raster::Image<std::uint32_t>, PosedVertexFile>;
struct GivenBuffer {
    std::string source;
    BufferData data;
};
using GivenBuffers = std::map<std::string, GivenBuffer>;

struct FrameRequest {
    int first = 0;   // framePasses index of the first pass of the range
    int last = -1;   // one past the last; −1: to the end
    const GivenBuffers* given = nullptr;
    std::function<void(int ordinal)> onPass;  // called before each pass that runs, 0, 1, …, in order
};

// Runs passesToRun of the request (ibl: as renderFrame; it is read only by the forward pass).
// Throws InputError when a given buffer does not fit the frame (posed_vertices for other
// primitives, a triangle_id naming no triangle, a skin pixel without a positive view depth).
Frame runFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl, const FrameRequest& request);

// The bytes a frame holds for buffer `name` (empty when it was not produced; depth codes for
// depth and shadow_depth; null for posed_vertices): what the golden set hashes.
std::span<const std::byte> frameBufferBytes(const Frame& frame, std::string_view name);

// Renders the job's frame of `scene` lit by `ibl` (the job's environment, ref/frame/ibl_cache.h; null:
// no image-based light). The job's width/height are the canvas; the internal size is the
// preset's. Runs in the caller's oneTBB arena; the result does not depend on its size.
Frame renderFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl = nullptr);

}  // namespace ohref::ref
