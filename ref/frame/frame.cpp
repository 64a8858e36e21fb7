#include "ref/frame/frame.h"

#include "ref/frame/frame_passes.h"

#include <algorithm>
#include <chrono>
#include <optional>

namespace ohref::ref {

namespace {

template <class T>
std::span<const std::byte> bytesOf(const raster::PixelVector<T>& v) {
    return std::as_bytes(std::span<const T>(v.data(), v.size()));
}

std::string nameOf(BufferId id) { return std::string(bufferName(id)); }

std::vector<std::string> namesOf(const ShortList<BufferId>& ids) {
    std::vector<std::string> names;
    for (BufferId id : ids) names.push_back(nameOf(id));
    return names;
}

PassDesc describe(const FramePass& p) {
    const PassRow& row = passRow(p.pass);
    return {std::string(row.name), std::string(groupName(row.group)), namesOf(p.inputs), namesOf(p.outputs)};
}

// Puts a given buffer into the frame.
void install(FrameContext& c, BufferId id, const GivenBuffer& given) {
    FrameBuffers& fb = c.fb();
    switch (id) {
        case BufferId::PosedVertices:
            c.frame.cpu.culledMeshes =
                installPosedVertices(std::get<PosedVertexFile>(given.data), given.source, c.frame.cpu.posed, c.frame.cpu.camera);
            return;
        case BufferId::ShadowDepth: {
            const auto& codes = std::get<raster::Image<std::uint32_t>>(given.data);
            fb.shadowMap.size = codes.width;
            fb.shadowMap.depth = codes.pixels;
            return;
        }
        case BufferId::Depth:
        case BufferId::TriangleId: {
            const auto& codes = std::get<raster::Image<std::uint32_t>>(given.data);
            raster::VisibilityBuffer& vis = fb.visibility;
            vis.width = codes.width;
            vis.height = codes.height;
            (id == BufferId::Depth ? vis.depth : vis.triangle) = codes.pixels;
            return;
        }
        default: break;
    }
    std::visit(
        [&](auto image) {
            if constexpr (std::is_same_v<decltype(image), std::monostate>) {
                OHREF_CHECK(false, "a given buffer has a name of the frame");
            } else {
                *image = std::get<std::remove_pointer_t<decltype(image)>>(given.data);
            }
        },
        imageSlot(fb, id));
}

// The image of an image buffer, for FrameBuffers or const FrameBuffers (Slot: ImageSlot or ConstImageSlot).
template <class Slot, class Buffers>
Slot slotOf(Buffers& fb, BufferId id) {
    switch (id) {
        case BufferId::HdrColor: return &fb.hdrColor;
        case BufferId::SssAccum: return &fb.sssAccum;
        case BufferId::SkinMask: return &fb.skinMask;
        case BufferId::ViewDepth: return &fb.viewDepth;
        case BufferId::SssHorizontal: return &fb.sssHorizontal;
        case BufferId::SssBlurred: return &fb.sssBlurred;
        case BufferId::HdrSss: return &fb.hdrSss;
        case BufferId::HdrResolved: return &fb.hdrResolved;
        case BufferId::ViewDepthResolved: return &fb.viewDepthResolved;
        case BufferId::BloomBright: return &fb.bloom.bright;
        case BufferId::BloomDown1:
        case BufferId::BloomDown2:
        case BufferId::BloomDown3:
        case BufferId::BloomDown4: return &fb.bloom.down[bufferRow(id).level - 1];
        case BufferId::BloomUp4:
        case BufferId::BloomUp3:
        case BufferId::BloomUp2:
        case BufferId::BloomUp1: return &fb.bloom.up[bufferRow(id).level - 1];
        case BufferId::Bloom: return &fb.bloom.bloom;
        case BufferId::HdrBloom: return &fb.hdrBloom;
        case BufferId::BackgroundMask: return &fb.backgroundMask;
        case BufferId::HdrDof: return &fb.hdrDof;
        case BufferId::LdrTonemap: return &fb.ldrTonemap;
        case BufferId::LdrFxaa: return &fb.ldrFxaa;
        case BufferId::Final: return &fb.finalImage;
        case BufferId::PosedVertices:
        case BufferId::ShadowDepth:
        case BufferId::Depth:
        case BufferId::TriangleId: break;
    }
    return {};
}

}  // namespace

ImageSlot imageSlot(FrameBuffers& fb, BufferId id) { return slotOf<ImageSlot>(fb, id); }
ConstImageSlot imageSlot(const FrameBuffers& fb, BufferId id) { return slotOf<ConstImageSlot>(fb, id); }

CodePlane codePlane(const FrameBuffers& fb, BufferId id) {
    switch (id) {
        case BufferId::ShadowDepth: return {&fb.shadowMap.depth, fb.shadowMap.size, fb.shadowMap.size};
        case BufferId::Depth: return {&fb.visibility.depth, fb.visibility.width, fb.visibility.height};
        case BufferId::TriangleId: return {&fb.visibility.triangle, fb.visibility.width, fb.visibility.height};
        default: return {};
    }
}

bool Frame::ran(std::string_view pass) const {
    for (const PassTiming& t : timings)
        if (t.pass == pass) return true;
    return false;
}

bool Frame::ran(GroupId group) const { return ran(groupName(group)); }

bool drewNoTriangle(const Frame& frame) {
    if (!frame.ran(passName(PassId::Raster))) return false;
    const auto& triangles = frame.buffers.visibility.triangle;
    return std::all_of(triangles.begin(), triangles.end(), [](std::uint32_t t) { return t == raster::kNoTriangle; });
}

void internalSize(Quality q, int canvasWidth, int canvasHeight, int& width, int& height) {
    const bool half = q == Quality::Low;
    width = half ? std::max(1, canvasWidth / 2) : canvasWidth;
    height = half ? std::max(1, canvasHeight / 2) : canvasHeight;
}

std::vector<BufferDesc> frameBufferDescs(const Job& job) {
    int w = 0, h = 0;
    internalSize(job.quality, job.width, job.height, w, h);
    const int shadow = shading::shadowMapSize(qualityIndex(job.quality));
    // Supersampled, the raster, forward and SSS buffers are K× the internal size, in a part of their own.
    const int k = job.supersample;
    const bool canvasIsInternal = job.width == w && job.height == h;
    std::vector<BufferDesc> out;
    for (const BufferRow& b : bufferTable()) {
        int width = 0, height = 0;
        switch (b.size) {
            case BufferSize::Scene: break;
            case BufferSize::ShadowMap: width = height = shadow; break;
            case BufferSize::Shading: width = w * k, height = h * k; break;
            case BufferSize::Internal: width = w, height = h; break;
            case BufferSize::BloomLevel:
                width = w, height = h;
                for (int level = 0; level < b.level; ++level) width = post::bloomLevelSize(width), height = post::bloomLevelSize(height);
                break;
            case BufferSize::Canvas: width = job.width, height = job.height; break;
        }
        out.push_back({std::string(b.name), b.format, width, height, std::string(bufferPart(b.id, k > 1, canvasIsInternal))});
    }
    return out;
}

const BufferDesc* findBuffer(const std::vector<BufferDesc>& buffers, std::string_view name) {
    for (const BufferDesc& b : buffers)
        if (b.name == name) return &b;
    return nullptr;
}

std::vector<PassDesc> framePasses(const Job& job) {
    std::vector<PassDesc> out;
    for (const FramePass& p : framePassList(job)) out.push_back(describe(p));
    return out;
}

int findPass(const std::vector<PassDesc>& passes, std::string_view name) {
    for (std::size_t i = 0; i < passes.size(); ++i)
        if (passes[i].name == name) return static_cast<int>(i);
    for (std::size_t i = 0; i < passes.size(); ++i)
        if (passes[i].group == name) return static_cast<int>(i);
    return -1;
}

int passRangeEnd(const std::vector<PassDesc>& passes, std::string_view name) {
    const int first = findPass(passes, name);
    if (first < 0) return -1;
    if (passes[first].name == name) return first + 1;
    int end = first;
    while (end < static_cast<int>(passes.size()) && passes[end].group == name) ++end;
    return end;
}

std::vector<int> passesToRun(const std::vector<PassDesc>& passes, int first, int last, const std::set<std::string>& given) {
    const int n = static_cast<int>(passes.size());
    if (last < 0 || last > n) last = n;
    std::vector<bool> run(passes.size(), false);
    std::set<std::string> needed, produced;
    for (int i = first; i < last; ++i) {
        run[i] = true;
        for (const std::string& b : passes[i].inputs)
            if (!produced.count(b) && !given.count(b)) needed.insert(b);
        produced.insert(passes[i].outputs.begin(), passes[i].outputs.end());
    }
    for (int i = first - 1; i >= 0; --i) {
        bool writesNeeded = false;
        for (const std::string& b : passes[i].outputs) writesNeeded = writesNeeded || needed.erase(b) > 0;
        if (!writesNeeded) continue;
        run[i] = true;
        for (const std::string& b : passes[i].inputs)
            if (!given.count(b)) needed.insert(b);
    }
    run[0] = true;  // the CPU phase: camera, culling, the posed meshes
    std::vector<int> order;
    for (int i = 0; i < n; ++i)
        if (run[i]) order.push_back(i);
    return order;
}

Frame runFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl, const FrameRequest& request) {
    return runFrame(std::span<const Scene>(&scene, 1), job, ibl, request);
}

Frame runFrame(std::span<const Scene> scenes, const Job& job, const shading::IblMaps* ibl, const FrameRequest& request) {
    OHREF_CHECK(scenes.size() == jobCharacters(job).size(), "one scene per character of the job");
    Frame frame;
    internalSize(job.quality, job.width, job.height, frame.internalWidth, frame.internalHeight);
    frame.supersample = job.supersample;
    frame.shadingWidth = frame.internalWidth * job.supersample;
    frame.shadingHeight = frame.internalHeight * job.supersample;
    FrameScratch ownScratch;
    FrameContext c(scenes, job, ibl, request.given, frame, request.scratch ? *request.scratch : ownScratch);
    c.scratchKept = request.scratch != nullptr;
    const std::vector<FramePass> passes = framePassList(job);
    std::vector<PassDesc> descs;
    for (const FramePass& p : passes) descs.push_back(describe(p));
    std::set<std::string> givenNames;
    if (request.given)
        for (const auto& [name, buffer] : *request.given) givenNames.insert(name);

    // Given buffers go in first (posed_vertices once the CPU phase has made the meshes) and
    // again after any pass that writes them as a by-product.
    const auto installOutputs = [&](const ShortList<BufferId>* outputs) {
        if (!request.given) return;
        for (const auto& [name, buffer] : *request.given) {
            const std::optional<BufferId> id = findBufferId(name);
            OHREF_CHECK(id.has_value(), "a given buffer has a name of the frame");
            const bool wanted = outputs ? std::find(outputs->begin(), outputs->end(), *id) != outputs->end()
                                          : *id != BufferId::PosedVertices;
            if (wanted) install(c, *id, buffer);
        }
    };
    installOutputs(nullptr);
    int ordinal = 0;
    for (int i : passesToRun(descs, request.first, request.last, givenNames)) {
        const FramePass& pass = passes[i];
        const PassRow& row = passRow(pass.pass);
        if (request.onPass) request.onPass(ordinal++);
        if (row.materials) ensureForwardDraws(c);  // before the pass's timer starts
        if (pass.pass != PassId::Skinning) ensureDraws(c);
        const auto start = std::chrono::steady_clock::now();
        row.run(c, pass);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        const std::string_view group = groupName(row.group);
        if (!frame.timings.empty() && frame.timings.back().pass == group)
            frame.timings.back().ms += ms;
        else
            frame.timings.push_back({std::string(group), ms});
        frame.passesRun.push_back(std::string(row.name));
        installOutputs(&pass.outputs);
    }
    return frame;
}

Frame renderFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl) { return runFrame(scene, job, ibl, {}); }

Frame renderFrame(std::span<const Scene> scenes, const Job& job, const shading::IblMaps* ibl) { return runFrame(scenes, job, ibl, {}); }

Frame renderFrame(std::span<const Scene> scenes, const Job& job, const shading::IblMaps* ibl, FrameScratch& scratch) {
    FrameRequest request;
    request.scratch = &scratch;
    return runFrame(scenes, job, ibl, request);
}

Frame renderFrame(const Scene& scene, const Job& job, const shading::IblMaps* ibl, FrameScratch& scratch) {
    FrameRequest request;
    request.scratch = &scratch;
    return runFrame(scene, job, ibl, request);
}

std::span<const std::byte> frameBufferBytes(const Frame& frame, std::string_view name) {
    const std::optional<BufferId> id = findBufferId(name);
    if (!id) return {};
    const CodePlane plane = codePlane(frame.buffers, *id);
    if (plane.codes) return bytesOf(*plane.codes);
    return std::visit(
        [](auto image) -> std::span<const std::byte> {
            if constexpr (std::is_same_v<decltype(image), std::monostate>) {
                return {};
            } else {
                return bytesOf(image->pixels);
            }
        },
        imageSlot(frame.buffers, *id));
}

}  // namespace ohref::ref
