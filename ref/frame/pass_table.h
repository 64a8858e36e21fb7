// ref/frame/pass_table.h: the frame in one table — every pass and every buffer (docs/passes.md).
//
// "CLI name = function = EXR layer": a buffer's name is its `--input` name, its EXR layer and its
// name in `ohref passes`; a pass's name is `ohref pass NAME`. Each has one row in
// ref/frame/pass_table.cpp and is spelled nowhere else: code names entries by id (BufferId,
// PassId, GroupId) and asks the table for names, formats, sizes, EXR parts, writers and readers.
// What reads the table: the frame's pass list and buffer list (framePasses, frameBufferDescs,
// ref/frame/frame.h), pass isolation (runFrame), the EXR writer's layers and parts
// (ref/frame/frame_output.h), the memory plan, the golden set's first divergent pass, the
// progress line's cost model and the GLES backend.
//
//   buffers  name, format, size rule, EXR part, ping-pong chain (the "latest HDR" a later pass reads);
//            its writer and readers are derived from the passes (bufferWriter, bufferReaders);
//   passes   name, group (kPasses), the presets and the condition it runs under, what it reads and
//            writes, its bloom level, whether it needs the materials' mip chains, and the function
//            of ref/frame/frame_passes.cpp that runs it;
//   groups   kPasses: the coarse view that `--stats`, `ohref bench` and the golden set use, with
//            the progress line's cost per pixel.
//
// A pass reads either a fixed buffer or the latest buffer of a chain: after the forward pass the
// HDR colour is `hdr_color`, and each later pass that writes an HDR buffer (hdr_sss, hdr_resolved,
// hdr_bloom, hdr_dof) becomes the one the next HDR reader gets, as the engine's ping-pong targets
// are; likewise the view depth (view_depth, then view_depth_resolved) and the LDR image
// (ldr_tonemap, then ldr_fxaa). A pass the job's preset does not run is skipped and its outputs
// never become the latest.
#pragma once

#include "ref/scene/job.h"

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace ohref::ref {

// Every buffer, in pipeline order (the order of frameBufferDescs and `ohref passes`).
enum class BufferId : std::uint8_t {
    PosedVertices, ShadowDepth, Depth, TriangleId, HdrColor, SssAccum, SkinMask, ViewDepth, SssHorizontal, SssBlurred, HdrSss,
    HdrResolved, ViewDepthResolved, BloomBright, BloomDown1, BloomDown2, BloomDown3, BloomDown4, BloomUp4, BloomUp3, BloomUp2,
    BloomUp1, Bloom, HdrBloom, BackgroundMask, HdrDof, LdrTonemap, LdrFxaa, Final,
};
inline constexpr int kBufferCount = static_cast<int>(BufferId::Final) + 1;

// Every pass, in pipeline order.
enum class PassId : std::uint8_t {
    Skinning, Shadow, Raster, Forward, SssBlurH, SssBlurV, SssComposite, Resolve, BloomBright, BloomDown1, BloomDown2, BloomDown3,
    BloomDown4, BloomUp4, BloomUp3, BloomUp2, BloomUp1, BloomUpsample, BloomComposite, DofMask, Dof, Tonemap, Fxaa, Blit,
};
inline constexpr int kPassCount = static_cast<int>(PassId::Blit) + 1;

// kPasses' groups, in order. "textures" (the mip chains the drawn materials use) is timed but is no
// pass: it runs before the first pass that needs the materials.
enum class GroupId : std::uint8_t { Cpu, Shadow, Textures, Raster, Forward, Sss, Resolve, Bloom, Dof, Tonemap, Fxaa, Blit };
inline constexpr int kGroupCount = static_cast<int>(GroupId::Blit) + 1;

constexpr int toIndex(BufferId id) { return static_cast<int>(id); }
constexpr int toIndex(PassId id) { return static_cast<int>(id); }
constexpr int toIndex(GroupId id) { return static_cast<int>(id); }

// How a buffer is stored (docs/pipeline.md §6 "Buffers"; docs/passes.md lists how
// each is read from and written to files).
enum class BufferFormat { Rgba16f, Rgb16f, R32f, Mask8, Depth24, R32ui, Rgba8, Vertices };
std::string_view formatName(BufferFormat format);

// A buffer's size for a job: the scene's (posed_vertices, no image), the preset's shadow map, the
// shading size (K × the internal size, K = output.supersample), the internal size, bloom level k
// (max(1, floor(size/2)) k times from the internal size) or the canvas.
enum class BufferSize : std::uint8_t { Scene, ShadowMap, Shading, Internal, BloomLevel, Canvas };

// The ping-pong chains a pass may read the latest buffer of.
enum class Chain : std::uint8_t { None, Hdr, ViewDepth, Ldr };

struct BufferRow {
    BufferId id;
    std::string_view name;  // the CLI's, the EXR layer's and `ohref passes`' name
    BufferFormat format;
    BufferSize size;
    int level;              // the bloom level, 1..4, of a BloomLevel buffer; 0 otherwise
    // The EXR part `ohref render` writes it in; "" for posed_vertices (its own file). A Shading
    // buffer is in part "frame" unless the frame is supersampled, the canvas-size buffer unless
    // the canvas differs from the internal size (bufferPart).
    std::string_view part;
    Chain chain;            // the chain whose latest buffer it becomes when written
};

// The part of the buffers of the internal size; the EXR writer puts it first.
inline constexpr std::string_view kFramePart = "frame";

// What a pass reads: a buffer, or the latest buffer of a chain.
struct Read {
    BufferId buffer = BufferId::PosedVertices;
    Chain chain = Chain::None;
    constexpr Read() = default;
    constexpr Read(BufferId b) : buffer(b) {}
    constexpr Read(Chain c) : chain(c) {}
};

// A short list (a pass reads at most four buffers and writes at most four).
template <class T>
struct ShortList {
    std::array<T, 4> items{};
    int count = 0;
    constexpr ShortList() = default;
    constexpr ShortList(std::initializer_list<T> list) {
        for (const T& t : list) items[count++] = t;
    }
    constexpr void push_back(T t) { items[count++] = t; }
    constexpr const T* begin() const { return items.data(); }
    constexpr const T* end() const { return items.data() + count; }
    constexpr int size() const { return count; }
    constexpr const T& operator[](int i) const { return items[i]; }
};

// The presets a pass runs at, as a mask of presetBit(quality).
enum PresetMask : std::uint8_t { kHigh = 1, kMedium = 2, kLow = 4, kEveryPreset = kHigh | kMedium | kLow };
// Besides its presets, the condition a pass runs under.
enum class When : std::uint8_t { Always, Supersampled, NotSupersampled, DofEnabled };

struct FrameContext;  // ref/frame/frame_passes.h
struct FramePass;
using RunFn = void (*)(FrameContext&, const FramePass&);

struct PassRow {
    PassId id;
    std::string_view name;  // `ohref pass NAME`
    GroupId group;
    std::uint8_t presets;   // PresetMask
    When when;
    ShortList<Read> inputs;
    ShortList<BufferId> outputs;
    int level;              // bloom_down_k, bloom_up_k: k; 0 otherwise
    bool materials;         // needs the materials' mip chains and the forward draws (built, and timed as
                            // "textures", before the pass)
    RunFn run;              // ref/frame/frame_passes.cpp
};

// kPasses: the coarse view of the frame, by GroupId.
struct PassInfo {
    std::string_view name;  // `--stats`, `ohref bench`, the golden set; `ohref pass NAME` runs the group
    // The progress line's cost model (ref/app/progress.h): milliseconds per million pixels of the
    // size the group's passes write, on 2 threads at 1080p (docs/forward.md's figures); the shadow
    // pass per million texels of its map.
    double costMsPerMpx;
};
extern const std::array<PassInfo, kGroupCount> kPasses;

// The tables.
std::span<const BufferRow> bufferTable();
std::span<const PassRow> passTable();
const BufferRow& bufferRow(BufferId id);
const PassRow& passRow(PassId id);
std::string_view bufferName(BufferId id);
std::string_view passName(PassId id);
std::string_view groupName(GroupId id);
std::optional<BufferId> findBufferId(std::string_view name);
std::optional<PassId> findPassId(std::string_view name);
std::optional<GroupId> findGroupId(std::string_view name);

// The pass that writes `id` (every buffer has exactly one), and the passes that may read it
// (a chain read counts for every buffer of the chain), in pipeline order.
PassId bufferWriter(BufferId id);
std::vector<PassId> bufferReaders(BufferId id);

// The EXR part of `id` (see BufferRow::part); "" for posed_vertices.
std::string_view bufferPart(BufferId id, bool supersampled, bool canvasIsInternal);

// The EXR layers in the order `ohref render` writes them (every buffer but posed_vertices).
std::span<const BufferId> exrLayerOrder();

// The preset's index as shading/shadow.h counts them: 0 high, 1 medium, 2 low.
int qualityIndex(Quality q);
// The preset's bit of PresetMask.
std::uint8_t presetBit(Quality q);

// Whether the job runs pass `id` (its preset and its condition), and any pass of group `id`.
bool passRuns(PassId id, const Job& job);
bool groupRuns(GroupId id, const Job& job);

// A pass of a job's frame: what it reads and writes, with the chains resolved for the job.
struct FramePass {
    PassId pass;
    ShortList<BufferId> inputs, outputs;
};

// The passes the job runs, in pipeline order.
std::vector<FramePass> framePassList(const Job& job);

}  // namespace ohref::ref
