#include "ref/frame/memory_plan.h"

#include "post/dof.h"
#include "post/sss.h"
#include "raster/setup.h"
#include "ref/io/error.h"
#include "shading/ibl.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

namespace ohref::ref {

namespace {

constexpr double kMiB = 1024.0 * 1024.0, kGiB = kMiB * 1024.0;

// Bytes a pixel of each format takes as the frame holds it.
std::uint64_t bytesPerPixel(BufferFormat f) {
    switch (f) {
        case BufferFormat::Rgba16f: return 8;
        case BufferFormat::Rgb16f: return 6;
        case BufferFormat::Mask8: return 1;
        case BufferFormat::Vertices: return 0;
        default: return 4;  // R32F, depth codes, triangle IDs, RGBA8
    }
}

// What writing the buffer to the EXR converts: depths, IDs and masks into a float (or a copy),
// RGBA8 into four halves.
std::uint64_t writeBytesPerPixel(const BufferDesc& b) {
    switch (b.format) {
        case BufferFormat::Depth24:
        case BufferFormat::R32ui:
        case BufferFormat::Mask8: return 4;
        case BufferFormat::Rgba8: return 8;
        default: return 0;  // written from the frame's own memory
    }
}

// The mip chains of every (texture, colour space) a material of a mesh samples (an upper bound
// of what the drawn, uncull meshes need), float32 RGBA, 4/3 of level 0 for the chain.
std::uint64_t textureBytes(const Scene& scene) {
    std::set<std::pair<int, bool>> used;
    const auto use = [&](const TextureRef& t, bool srgb) {
        if (t.valid()) used.insert({t.texture, srgb});
    };
    for (const Material& m : scene.materials) {
        use(m.baseColorTexture, true);
        use(m.metallicRoughnessTexture, false);
        use(m.normalTexture, false);
        use(m.occlusionTexture, false);
        use(m.emissiveTexture, true);
    }
    std::uint64_t bytes = 0;
    for (const auto& [texture, srgb] : used) {
        const raster::Image<raster::Rgba8>& image = scene.textures[texture].image;
        bytes += static_cast<std::uint64_t>(image.width) * image.height * sizeof(raster::Rgba32f) * 4 / 3;
    }
    return bytes;
}

}  // namespace

std::uint64_t MemoryPlan::total() const {
    std::uint64_t sum = 0;
    for (const MemoryItem& i : items) sum += i.bytes;
    return sum;
}

std::string MemoryPlan::describe() const {
    std::string out;
    char line[160];
    for (const MemoryItem& i : items) {
        std::snprintf(line, sizeof line, "    %-44s %12s\n", i.what.c_str(), formatBytes(i.bytes).c_str());
        out += line;
    }
    std::snprintf(line, sizeof line, "    %-44s %12s\n", "estimated peak", formatBytes(total()).c_str());
    return out + line;
}

MemoryPlan planMemory(std::span<const Scene> characters, const Job& job, const std::vector<PassDesc>& passes, const std::vector<int>& passesRun,
                      std::uint64_t baselineBytes) {
    MemoryPlan plan;
    plan.items.push_back({"process, scene and environment (resident now)", baselineBytes});
    // The table's row of each pass that runs.
    std::vector<const PassRow*> rows;
    for (int i : passesRun) rows.push_back(&passRow(*findPassId(passes[i].name)));
    const auto anyRuns = [&](auto&& pred) { return std::any_of(rows.begin(), rows.end(), [&](const PassRow* p) { return pred(*p); }); };
    // The forward pass reads the IBL maps; it and the raster pass the materials' mip chains.
    const bool forward = anyRuns([](const PassRow& p) { return p.id == PassId::Forward; });
    const bool shades = anyRuns([](const PassRow& p) { return p.materials; });
    if (forward) plan.items.push_back({"IBL maps", shading::iblMapsBytes()});
    // Every character's own textures, meshes and posed vertices (a scene loaded twice is counted twice).
    std::uint64_t textures = 0, vertices = 0, triangles = 0;
    for (const Scene& scene : characters) {
        textures += textureBytes(scene);
        for (const Mesh& m : scene.meshes)
            for (const Primitive& p : m.primitives) {
                vertices += p.positions.size();
                triangles += p.indices.size() / 3;
            }
    }
    if (shades) plan.items.push_back({"material mip chains", textures});

    // Posed positions, normals, tangents; the rasterized triangles (each scene node may instance
    // a mesh once more; counted once: the builtin and typical characters instance each mesh once).
    plan.items.push_back({"posed vertices", vertices * 40});
    if (shades) plan.items.push_back({"rasterized triangles", raster::assembledTriangleBytes(triangles)});

    const std::vector<BufferDesc> buffers = frameBufferDescs(job);
    std::uint64_t held = 0, written = 0;
    for (int i : passesRun)
        for (const std::string& name : passes[i].outputs) {
            const BufferDesc* b = findBuffer(buffers, name);
            const std::uint64_t pixels = static_cast<std::uint64_t>(b->width) * b->height;
            held += pixels * bytesPerPixel(b->format);
            written += pixels * writeBytesPerPixel(*b);
        }
    plan.items.push_back({"frame buffers", held});

    // The largest transient: the shadow pass's visibility buffer, the float planes of the SSS blur
    // and DoF (one allocation, ref/frame/frame_passes.cpp), or the writer's conversions.
    const BufferDesc* shadow = findBuffer(buffers, bufferName(BufferId::ShadowDepth));
    const BufferDesc* shaded = findBuffer(buffers, bufferName(BufferId::HdrColor));
    const bool sss = anyRuns([](const PassRow& p) { return p.group == GroupId::Sss; });
    const bool dof = anyRuns([](const PassRow& p) { return p.id == PassId::Dof; });
    const std::uint64_t shadowScratch = static_cast<std::uint64_t>(shadow->width) * shadow->height * 8;
    // post::SssPlanes (r, g, b and the skin depth) and post::DofScratch (r, g, b, a and the CoC)
    const BufferDesc* internal = findBuffer(buffers, bufferName(BufferId::HdrDof));
    const std::uint64_t sssScratch =
        sizeof(float) * std::max<std::uint64_t>(sss ? post::sssPlaneFloats(shaded->width, shaded->height) : 0,
                                                dof ? post::dofScratchFloats(internal->width, internal->height) : 0);
    const std::uint64_t transient = std::max({shadowScratch, sssScratch, written});
    plan.items.push_back({transient == written ? "writing the EXR (conversions)"
                          : transient == sssScratch ? "the float planes of the SSS blur and DoF"
                                                    : "the shadow pass's visibility buffer",
                          transient});
    return plan;
}

std::uint64_t processResidentBytes() {
    std::ifstream status("/proc/self/status");
    std::string key;
    while (status >> key) {
        if (key == "VmRSS:") {
            std::uint64_t kb = 0;
            status >> kb;
            return kb * 1024;
        }
        std::string rest;
        std::getline(status, rest);
    }
    return 0;
}

std::uint64_t processPeakResidentBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // Linux: kilobytes
}

std::uint64_t physicalMemoryBytes() {
    return static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

std::uint64_t defaultMemoryLimit() { return physicalMemoryBytes() / 4 * 3; }

std::uint64_t parseByteSize(const std::string& text) {
    std::size_t used = 0;
    double value = 0.0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    std::string unit = text.substr(used);
    for (char& ch : unit) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    if (unit.size() > 1 && (unit.substr(1) == "IB" || unit.substr(1) == "B")) unit = unit.substr(0, 1);
    const std::string units = "KMGT";
    const std::size_t power = unit.empty() ? 0 : units.find(unit[0]);
    if (used == 0 || !(value > 0.0) || !std::isfinite(value) || (!unit.empty() && (unit.size() != 1 || power == std::string::npos)))
        throw InputError("--max-memory " + text + ": expected a size such as 16G, 1.5GiB, 512M or a number of bytes");
    const double bytes = value * std::pow(1024.0, unit.empty() ? 0.0 : static_cast<double>(power + 1));
    // Below 2^64 (16777216T): a size beyond it cannot be a memory limit, and would not convert.
    if (!(bytes < 18446744073709551616.0))
        throw InputError("--max-memory " + text + ": out of range: a size must be below 2^64 bytes (16777216T)");
    return static_cast<std::uint64_t>(bytes);
}

std::string formatBytes(std::uint64_t bytes) {
    char out[32];
    if (bytes >= 1024ull * 1024 * 1024)
        std::snprintf(out, sizeof out, "%.2f GiB", static_cast<double>(bytes) / kGiB);
    else
        std::snprintf(out, sizeof out, "%.1f MiB", static_cast<double>(bytes) / kMiB);
    return out;
}

}  // namespace ohref::ref
