#include "ref/frame/pass_table.h"

#include "ref/frame/frame_passes.h"

#include <algorithm>

namespace ohref::ref {

namespace {

using B = BufferId;
using F = BufferFormat;
using S = BufferSize;
using P = PassId;
using G = GroupId;

// ---- Buffers, in pipeline order ------------------------------------------------------------------

constexpr std::array<BufferRow, kBufferCount> kBuffers = {{
    // id                 name                   format      size           level part            chain
    {B::PosedVertices,     "posed_vertices",      F::Vertices, S::Scene,      0, "",              Chain::None},
    {B::ShadowDepth,       "shadow_depth",        F::Depth24,  S::ShadowMap,  0, "shadow",        Chain::None},
    {B::Depth,             "depth",               F::Depth24,  S::Shading,    0, "supersampled",  Chain::None},
    {B::TriangleId,        "triangle_id",         F::R32ui,    S::Shading,    0, "supersampled",  Chain::None},
    {B::HdrColor,          "hdr_color",           F::Rgba16f,  S::Shading,    0, "supersampled",  Chain::Hdr},
    {B::SssAccum,          "sss_accum",           F::Rgb16f,   S::Shading,    0, "supersampled",  Chain::None},
    {B::SkinMask,          "skin_mask",           F::Mask8,    S::Shading,    0, "supersampled",  Chain::None},
    {B::ViewDepth,         "view_depth",          F::R32f,     S::Shading,    0, "supersampled",  Chain::ViewDepth},
    {B::SssHorizontal,     "sss_horizontal",      F::Rgb16f,   S::Shading,    0, "supersampled",  Chain::None},
    {B::SssBlurred,        "sss_blurred",         F::Rgb16f,   S::Shading,    0, "supersampled",  Chain::None},
    {B::HdrSss,            "hdr_sss",             F::Rgba16f,  S::Shading,    0, "supersampled",  Chain::Hdr},
    {B::HdrResolved,       "hdr_resolved",        F::Rgba16f,  S::Internal,   0, kFramePart,      Chain::Hdr},
    {B::ViewDepthResolved, "view_depth_resolved", F::R32f,     S::Internal,   0, kFramePart,      Chain::ViewDepth},
    {B::BloomBright,       "bloom_bright",        F::Rgba16f,  S::Internal,   0, kFramePart,      Chain::None},
    {B::BloomDown1,        "bloom_down_1",        F::Rgba16f,  S::BloomLevel, 1, "bloom_1",       Chain::None},
    {B::BloomDown2,        "bloom_down_2",        F::Rgba16f,  S::BloomLevel, 2, "bloom_2",       Chain::None},
    {B::BloomDown3,        "bloom_down_3",        F::Rgba16f,  S::BloomLevel, 3, "bloom_3",       Chain::None},
    {B::BloomDown4,        "bloom_down_4",        F::Rgba16f,  S::BloomLevel, 4, "bloom_4",       Chain::None},
    {B::BloomUp4,          "bloom_up_4",          F::Rgba16f,  S::BloomLevel, 4, "bloom_4",       Chain::None},
    {B::BloomUp3,          "bloom_up_3",          F::Rgba16f,  S::BloomLevel, 3, "bloom_3",       Chain::None},
    {B::BloomUp2,          "bloom_up_2",          F::Rgba16f,  S::BloomLevel, 2, "bloom_2",       Chain::None},
    {B::BloomUp1,          "bloom_up_1",          F::Rgba16f,  S::BloomLevel, 1, "bloom_1",       Chain::None},
    {B::Bloom,             "bloom",               F::Rgba16f,  S::Internal,   0, kFramePart,      Chain::None},
    {B::HdrBloom,          "hdr_bloom",           F::Rgba16f,  S::Internal,   0, kFramePart,      Chain::Hdr},
    {B::BackgroundMask,    "background_mask",     F::Mask8,    S::Internal,   0, kFramePart,      Chain::None},
    {B::HdrDof,            "hdr_dof",             F::Rgba16f,  S::Internal,   0, kFramePart,      Chain::Hdr},
    {B::LdrTonemap,        "ldr_tonemap",         F::Rgba8,    S::Internal,   0, kFramePart,      Chain::Ldr},
    {B::LdrFxaa,           "ldr_fxaa",            F::Rgba8,    S::Internal,   0, kFramePart,      Chain::Ldr},
    {B::Final,             "final",               F::Rgba8,    S::Canvas,     0, "canvas",        Chain::None},
}};

// The EXR's layer order (ref/frame/frame_output.h): the shading buffers, the post stack's
// internal-size ones, the canvas, then the shadow map and the bloom chain level by level.
constexpr std::array<BufferId, kBufferCount - 1> kExrLayers = {
    B::HdrColor,   B::SssAccum,   B::SkinMask,   B::ViewDepth,   B::Depth,       B::TriangleId, B::SssHorizontal,
    B::SssBlurred, B::HdrSss,     B::HdrResolved, B::ViewDepthResolved, B::HdrBloom, B::BackgroundMask, B::HdrDof,
    B::LdrTonemap, B::LdrFxaa,    B::Final,      B::ShadowDepth, B::BloomBright, B::BloomDown1, B::BloomUp1,
    B::BloomDown2, B::BloomUp2,   B::BloomDown3, B::BloomUp3,    B::BloomDown4,  B::BloomUp4,   B::Bloom,
};

// ---- Groups (kPasses) -------------------------------------------------------------------------

// docs/pipeline.md §5's passes in order; costs from docs/forward.md (cpu and textures: a nominal 0.5).
constexpr std::array<PassInfo, kGroupCount> kGroups = {{
    {"cpu", 0.5},
    {"shadow", 2.6},
    {"textures", 0.5},
    {"raster", 5.3},
    {"forward", 130.0},
    {"sss", 55.0},
    {"resolve", 5.0},
    {"bloom", 138.0},
    {"dof", 140.0},
    {"tonemap", 22.0},
    {"fxaa", 39.0},
    {"blit", 0.7},
}};

// ---- Passes, in pipeline order ---------------------------------------------------------------

constexpr std::uint8_t kAll = kEveryPreset, kHighMedium = kHigh | kMedium;

constexpr std::array<PassRow, kPassCount> kPassRows = {{
    // id, name, group, presets, condition;
    //     reads, writes, bloom level, needs the materials, the function that runs it
    {P::Skinning, "skinning", G::Cpu, kAll, When::Always,
     {}, {B::PosedVertices}, 0, false, runSkinning},
    {P::Shadow, "shadow", G::Shadow, kAll, When::Always,
     {B::PosedVertices}, {B::ShadowDepth}, 0, false, runShadow},
    {P::Raster, "raster", G::Raster, kAll, When::Always,
     {B::PosedVertices}, {B::Depth, B::TriangleId}, 0, true, runRaster},
    {P::Forward, "forward", G::Forward, kAll, When::Always,
     {B::PosedVertices, B::TriangleId, B::ShadowDepth}, {B::HdrColor, B::SssAccum, B::SkinMask, B::ViewDepth}, 0, true, runForward},
    {P::SssBlurH, "sss_blur_h", G::Sss, kHighMedium, When::Always,
     {B::SssAccum, B::SkinMask, B::ViewDepth}, {B::SssHorizontal}, 0, false, runSssBlur},
    {P::SssBlurV, "sss_blur_v", G::Sss, kHighMedium, When::Always,
     {B::SssHorizontal, B::SkinMask, B::ViewDepth}, {B::SssBlurred}, 0, false, runSssBlur},
    {P::SssComposite, "sss_composite", G::Sss, kHighMedium, When::Always,
     {Chain::Hdr, B::SssAccum, B::SssBlurred, B::SkinMask}, {B::HdrSss}, 0, false, runSssComposite},
    // Supersampled: down to the internal size before the post stack.
    {P::Resolve, "resolve", G::Resolve, kAll, When::Supersampled,
     {Chain::Hdr, B::ViewDepth}, {B::HdrResolved, B::ViewDepthResolved}, 0, false, runResolve},
    {P::BloomBright, "bloom_bright", G::Bloom, kHighMedium, When::Always,
     {Chain::Hdr}, {B::BloomBright}, 0, false, runBloomBright},
    {P::BloomDown1, "bloom_down_1", G::Bloom, kHighMedium, When::Always,
     {B::BloomBright}, {B::BloomDown1}, 1, false, runBloomDown},
    {P::BloomDown2, "bloom_down_2", G::Bloom, kHighMedium, When::Always,
     {B::BloomDown1}, {B::BloomDown2}, 2, false, runBloomDown},
    {P::BloomDown3, "bloom_down_3", G::Bloom, kHighMedium, When::Always,
     {B::BloomDown2}, {B::BloomDown3}, 3, false, runBloomDown},
    {P::BloomDown4, "bloom_down_4", G::Bloom, kHighMedium, When::Always,
     {B::BloomDown3}, {B::BloomDown4}, 4, false, runBloomDown},
    {P::BloomUp4, "bloom_up_4", G::Bloom, kHighMedium, When::Always,
     {B::BloomDown4}, {B::BloomUp4}, 4, false, runBloomUp},
    {P::BloomUp3, "bloom_up_3", G::Bloom, kHighMedium, When::Always,
     {B::BloomUp4, B::BloomDown3}, {B::BloomUp3}, 3, false, runBloomUp},
    {P::BloomUp2, "bloom_up_2", G::Bloom, kHighMedium, When::Always,
     {B::BloomUp3, B::BloomDown2}, {B::BloomUp2}, 2, false, runBloomUp},
    {P::BloomUp1, "bloom_up_1", G::Bloom, kHighMedium, When::Always,
     {B::BloomUp2, B::BloomDown1}, {B::BloomUp1}, 1, false, runBloomUp},
    {P::BloomUpsample, "bloom_upsample", G::Bloom, kHighMedium, When::Always,
     {B::BloomUp1}, {B::Bloom}, 0, false, runBloomUpsample},
    {P::BloomComposite, "bloom_composite", G::Bloom, kHighMedium, When::Always,
     {Chain::Hdr, B::Bloom}, {B::HdrBloom}, 0, false, runBloomComposite},
    {P::DofMask, "dof_mask", G::Dof, kHigh, When::DofEnabled,
     {B::PosedVertices, B::TriangleId}, {B::BackgroundMask}, 0, false, runDofMask},
    {P::Dof, "dof", G::Dof, kHigh, When::DofEnabled,
     {Chain::Hdr, Chain::ViewDepth, B::BackgroundMask}, {B::HdrDof}, 0, false, runDof},
    {P::Tonemap, "tonemap", G::Tonemap, kAll, When::Always,
     {Chain::Hdr}, {B::LdrTonemap}, 0, false, runTonemap},
    // A supersampled image needs no post-process anti-aliasing.
    {P::Fxaa, "fxaa", G::Fxaa, kHighMedium, When::NotSupersampled,
     {Chain::Ldr}, {B::LdrFxaa}, 0, false, runFxaa},
    {P::Blit, "blit", G::Blit, kAll, When::Always,
     {Chain::Ldr}, {B::Final}, 0, false, runBlit},
}};

// Rows are in id order, so that a table is indexed by its id.
template <class Row, std::size_t N>
constexpr bool inIdOrder(const std::array<Row, N>& rows) {
    for (std::size_t i = 0; i < N; ++i)
        if (static_cast<std::size_t>(rows[i].id) != i) return false;
    return true;
}
static_assert(inIdOrder(kBuffers) && inIdOrder(kPassRows), "the table's rows are in id order");

bool conditionHolds(When when, const Job& job) {
    switch (when) {
        case When::Always: return true;
        case When::Supersampled: return job.supersample > 1;
        case When::NotSupersampled: return job.supersample <= 1;
        case When::DofEnabled: return job.dof.enabled;
    }
    return false;
}

}  // namespace

const std::array<PassInfo, kGroupCount> kPasses = kGroups;

std::string_view formatName(BufferFormat format) {
    switch (format) {
        case BufferFormat::Rgba16f: return "RGBA16F";
        case BufferFormat::Rgb16f: return "RGB16F";
        case BufferFormat::R32f: return "R32F";
        case BufferFormat::Mask8: return "R8 mask (0/1)";
        case BufferFormat::Depth24: return "DEPTH_COMPONENT24";
        case BufferFormat::R32ui: return "R32UI";
        case BufferFormat::Rgba8: return "RGBA8";
        case BufferFormat::Vertices: return "posed vertices";
    }
    return "?";
}

std::span<const BufferRow> bufferTable() { return kBuffers; }
std::span<const PassRow> passTable() { return kPassRows; }
const BufferRow& bufferRow(BufferId id) { return kBuffers[toIndex(id)]; }
const PassRow& passRow(PassId id) { return kPassRows[toIndex(id)]; }
std::string_view bufferName(BufferId id) { return bufferRow(id).name; }
std::string_view passName(PassId id) { return passRow(id).name; }
std::string_view groupName(GroupId id) { return kGroups[toIndex(id)].name; }

std::optional<BufferId> findBufferId(std::string_view name) {
    for (const BufferRow& b : kBuffers)
        if (b.name == name) return b.id;
    return std::nullopt;
}

std::optional<PassId> findPassId(std::string_view name) {
    for (const PassRow& p : kPassRows)
        if (p.name == name) return p.id;
    return std::nullopt;
}

std::optional<GroupId> findGroupId(std::string_view name) {
    for (int g = 0; g < kGroupCount; ++g)
        if (kGroups[g].name == name) return static_cast<GroupId>(g);
    return std::nullopt;
}

PassId bufferWriter(BufferId id) {
    for (const PassRow& p : kPassRows)
        if (std::find(p.outputs.begin(), p.outputs.end(), id) != p.outputs.end()) return p.id;
    return PassId::Skinning;  // not reached: every buffer has a writer (tested)
}

std::vector<PassId> bufferReaders(BufferId id) {
    const Chain chain = bufferRow(id).chain;
    std::vector<PassId> readers;
    for (const PassRow& p : kPassRows)
        if (std::any_of(p.inputs.begin(), p.inputs.end(), [&](const Read& r) {
                return r.chain == Chain::None ? r.buffer == id : r.chain == chain;
            }))
            readers.push_back(p.id);
    return readers;
}

std::string_view bufferPart(BufferId id, bool supersampled, bool canvasIsInternal) {
    const BufferRow& b = bufferRow(id);
    if (b.size == BufferSize::Shading && !supersampled) return kFramePart;
    if (b.size == BufferSize::Canvas && canvasIsInternal) return kFramePart;
    return b.part;
}

std::span<const BufferId> exrLayerOrder() { return kExrLayers; }

int qualityIndex(Quality q) { return q == Quality::High ? 0 : q == Quality::Medium ? 1 : 2; }

std::uint8_t presetBit(Quality q) { return static_cast<std::uint8_t>(1 << qualityIndex(q)); }

bool passRuns(PassId id, const Job& job) {
    const PassRow& p = passRow(id);
    return (p.presets & presetBit(job.quality)) != 0 && conditionHolds(p.when, job);
}

bool groupRuns(GroupId id, const Job& job) {
    return std::any_of(kPassRows.begin(), kPassRows.end(), [&](const PassRow& p) { return p.group == id && passRuns(p.id, job); });
}

std::vector<FramePass> framePassList(const Job& job) {
    // The latest buffer of each chain, as the passes that run write them.
    std::array<BufferId, 4> latest{};
    std::vector<FramePass> out;
    for (const PassRow& p : kPassRows) {
        if (!passRuns(p.id, job)) continue;
        FramePass pass{p.id, {}, p.outputs};
        for (const Read& r : p.inputs) pass.inputs.push_back(r.chain == Chain::None ? r.buffer : latest[static_cast<int>(r.chain)]);
        for (BufferId b : p.outputs)
            if (bufferRow(b).chain != Chain::None) latest[static_cast<int>(bufferRow(b).chain)] = b;
        out.push_back(pass);
    }
    return out;
}

}  // namespace ohref::ref
