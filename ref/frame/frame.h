// ref/frame/frame.h: one OpenHuman frame, docs/pipeline.md §5 "Passes, in order", as a short list of calls.
//
// The frame is framePasses(job): each pass reads named buffers and writes named buffers, and
// nothing else (docs/passes.md). Which passes and buffers exist, what each reads and writes, and
// which presets run it are one table, ref/frame/pass_table.h; this header is the frame as the
// command line sees it (names), and runFrame runs it. A pass the quality preset disables
// (docs/pipeline.md §4 "Quality presets") is not in the list, and its buffers stay empty. kPasses is the
// coarse view the timings, `--stats`, `ohref bench` and the golden set use: every pass belongs to
// one of its groups (sss_blur_h to sss, bloom_down_2 to bloom); `Frame::timings` lists the
// groups that ran, in order.
//
// Pass isolation: runFrame runs a range of the passes with some of their input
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
#include "ref/frame/pass_table.h"
#include "ref/pose/cpu_phase.h"
#include "ref/scene/job.h"
#include "ref/pose/posed_vertices.h"
#include "ref/scene/scene.h"
#include "post/bloom.h"
#include "post/dof.h"
#include "post/sss.h"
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
    shading::ShadowFit shadowFit;         // the key light's orthographic fit (docs/pipeline.md §5.3)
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
    bool ran(GroupId group) const;
};

// Whether the frame's raster pass ran and covered no pixel: nothing of the scene is in view (a
// camera looking away, a near/far range that clips it all). Not an error; `render` warns.
bool drewNoTriangle(const Frame& frame);

// Where the frame keeps each buffer (the table's BufferId): an image of FrameBuffers, or for
// depth, triangle_id and shadow_depth the DEPTH_COMPONENT24 / R32UI codes of the visibility buffer
// and the shadow map. posed_vertices is the CPU phase's posed meshes (neither).
using ImageSlot = std::variant<std::monostate, raster::Image<raster::Rgba16f>*, raster::Image<raster::Rgb16f>*,
                               raster::Image<raster::Rgba8>*, raster::Image<float>*, raster::Image<std::uint8_t>*>;
using ConstImageSlot =
    std::variant<std::monostate, const raster::Image<raster::Rgba16f>*, const raster::Image<raster::Rgb16f>*,
                 const raster::Image<raster::Rgba8>*, const raster::Image<float>*, const raster::Image<std::uint8_t>*>;
// The image of buffer `id`; monostate for the code buffers and posed_vertices.
ImageSlot imageSlot(FrameBuffers& fb, BufferId id);
ConstImageSlot imageSlot(const FrameBuffers& fb, BufferId id);

struct CodePlane {
    const raster::PixelVector<std::uint32_t>* codes = nullptr;  // null: not a code buffer
    int width = 0, height = 0;
};
// The codes of depth, triangle_id and shadow_depth (empty when not produced).
CodePlane codePlane(const FrameBuffers& fb, BufferId id);

// The internal resolution of a preset (docs/pipeline.md §4 "Quality presets").
void internalSize(Quality q, int canvasWidth, int canvasHeight, int& width, int& height);

struct BufferDesc {
    std::string name;  // the EXR layer's name, the --input name
    BufferFormat format = BufferFormat::Rgba16f;
    int width = 0, height = 0;  // 0 × 0 for posed_vertices (its size is the scene's)
    std::string part;           // the EXR part `ohref render` writes it in ("" for posed_vertices)
};

// Every buffer of the job's frame, whether or not its preset produces it, in pipeline order: the
// table's buffers with their sizes and parts for the job.
std::vector<BufferDesc> frameBufferDescs(const Job& job);
// The description of `name`; null when there is no such buffer.
const BufferDesc* findBuffer(const std::vector<BufferDesc>& buffers, std::string_view name);

struct PassDesc {
    std::string name;   // `ohref pass NAME`
    std::string group;  // its kPasses entry
    std::vector<std::string> inputs, outputs;  // buffer names, for this job
};

// The passes the job's preset runs, in pipeline order, with the buffers each reads and writes
// (framePassList, by name).
std::vector<PassDesc> framePasses(const Job& job);

// The index of the pass called `name`, or of the first pass of the kPasses group `name`
// (`bloom` → `bloom_bright`, `cpu` → `skinning`); −1 when neither.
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

// Scratch a caller may keep across frames of one size (bench renders the job again and again): the
// float planes the SSS blur and then DoF decode their inputs into, one allocation that moves to
// the pass running (ref/frame/frame_passes.cpp), and the buffers of a frame given back with
// recycle(), whose allocations the next frame's passes take instead of new ones (an image of the
// same size, cleared as a new one is), with the shadow pass's rasterizer buffer. A frame given none makes its own, whose fresh pages the
// kernel zeroes as the passes first touch them (at 1080p, a sixth of a frame's time). Never
// changes the output.
struct FrameScratch {
    post::SssPlanes sssDecoded;
    post::DofScratch dof;
    FrameBuffers spare;  // only allocations: a pass that takes one clears it first
    raster::VisibilityBuffer shadowVisibility;  // the shadow pass's, kept by a caller's scratch only

    void recycle(Frame&& frame) { spare = std::move(frame.buffers); }
};

struct FrameRequest {
    int first = 0;   // framePasses index of the first pass of the range
    int last = -1;   // one past the last; −1: to the end
    const GivenBuffers* given = nullptr;
    std::function<void(int ordinal)> onPass;  // called before each pass that runs, 0, 1, …, in order
    FrameScratch* scratch = nullptr;          // null: the frame's own
};

// Runs passesToRun of the request (ibl: as renderFrame; it is read only by the forward pass).
// Throws InputError when a given buffer does not fit the frame (posed_vertices for other
// primitives, a triangle_id naming no triangle, a skin pixel without a positive view depth).
Frame runFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl, const FrameRequest& request);
// The same for a job of several characters: `scenes` holds one per character (jobCharacters), in
// order (ref/pose/cpu_phase.h loadJobScenes). Draws, triangle ids and posed vertices follow the
// characters' order, then nodes, meshes and primitives as for one character.
Frame runFrame(std::span<const Scene> scenes, const Job& job, const shading::IblMaps* ibl, const FrameRequest& request);

// The bytes a frame holds for buffer `name` (empty when it was not produced; depth codes for
// depth and shadow_depth; null for posed_vertices): what the golden set hashes.
std::span<const std::byte> frameBufferBytes(const Frame& frame, std::string_view name);

// Renders the job's frame of `scene` lit by `ibl` (the job's environment, ref/frame/ibl_cache.h; null:
// no image-based light). The job's width/height are the canvas; the internal size is the
// preset's. Runs in the caller's oneTBB arena; the result does not depend on its size.
Frame renderFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl = nullptr);
// The same with the caller's scratch (FrameScratch), kept from one call to the next.
Frame renderFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl, FrameScratch& scratch);
// Both for a job of several characters (one scene each, in order).
Frame renderFrame(std::span<const Scene> scenes, const Job& job, const shading::IblMaps* ibl = nullptr);
Frame renderFrame(std::span<const Scene> scenes, const Job& job, const shading::IblMaps* ibl, FrameScratch& scratch);

}  // namespace ohref::ref
