// ref/frame/memory_plan.h: the peak memory of a render, planned before the frame allocates
// (docs/cli.md "Memory").
//
// planMemory adds up what a `ohref render` holds at its peak, item by item:
//   - the process as it is when planning: code, libraries, the loaded scene and environment
//     (their resident size now, from /proc/self/status; the caller plans after loading them);
//   - the IBL maps (shading/ibl.h's iblMapsBytes: float32 faces and every mip) and the materials' mip
//     chains (float32 RGBA and 4/3 for the chain, per texture and colour space a drawn material
//     samples);
//   - every buffer the passes that run write (frameBufferDescs: width × height × the bytes of the
//     format as the frame holds it; the two depth-like codes of the visibility buffer, 4 bytes
//     each), the posed vertices and the rasterized triangles (raster/setup.h's assembledTriangleBytes);
//   - the largest transient of a pass or of writing: the shadow pass's own visibility buffer
//     (8 bytes a texel), the SSS blur's float copy (12 bytes a pixel), or the EXR writer's
//     conversions (depths, IDs and masks as 4-byte floats, RGBA8 layers as 8-byte halves) — all
//     buffers are still held when the file is written, so writing is usually the peak.
// Calibrated against the operating system's peak resident size (getrusage's ru_maxrss, what
// /usr/bin/time -v reports); tests/memory_plan_test.cpp keeps it within 25 %.
#pragma once

#include "ref/frame/frame.h"
#include "ref/scene/job.h"
#include "ref/scene/scene.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ohref::ref {

struct MemoryItem {
    std::string what;
    std::uint64_t bytes = 0;
};

struct MemoryPlan {
    std::vector<MemoryItem> items;
    std::uint64_t total() const;
    std::string describe() const;  // one line per item and the total, in GiB/MiB
};

// `passesRun` are framePasses(job) indices (passesToRun), `baselineBytes` the process's resident
// size when planning (processResidentBytes()).
// `characters`: the job's scenes, one per character (ref/pose/cpu_phase.h loadJobScenes); every
// character's textures, vertices and triangles are counted.
MemoryPlan planMemory(std::span<const Scene> characters, const Job& job, const std::vector<PassDesc>& passes,
                      const std::vector<int>& passesRun, std::uint64_t baselineBytes);

// The process's resident set now (VmRSS) and its peak so far (getrusage), in bytes.
std::uint64_t processResidentBytes();
std::uint64_t processPeakResidentBytes();

// The machine's physical memory, and the default --max-memory: three quarters of it.
std::uint64_t physicalMemoryBytes();
std::uint64_t defaultMemoryLimit();

// "24G", "1.5GiB", "512M", "800000000": bytes (K, M, G, T are powers of 1024). Throws InputError
// naming --max-memory.
std::uint64_t parseByteSize(const std::string& text);

// "1.23 GiB", "512.0 MiB".
std::string formatBytes(std::uint64_t bytes);

}  // namespace ohref::ref
