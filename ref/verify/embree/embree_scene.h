// ref/verify/embree/embree_scene.h: the Embree 3 scene of a rendered frame, shared by the ray-traced checks
// (ref/verify/embree/visibility_check.h, ref/verify/embree/shadow_check.h).
//
// One triangle geometry per draw call of the frame, attached with geomID = draw index, the
// vertices copied bit for bit from the skinned, morphed world-space positions the frame drew.
// A draw marked cullBack rejects hits on back faces (GL: counter-clockwise is front) in an
// intersection filter; the shadow check marks none. The scene is built RTC_SCENE_FLAG_ROBUST.
// The checks' row loops share one fixed partition (forEachCheckRow). Does not cast rays.
#pragma once

#include "ref/frame/frame.h"
#include "ref/scene/scene.h"
#include "raster/parallel.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace ohref::ref {

// A draw's world-space triangles, as the frame submitted them (the filter reads them).
struct DrawTriangles {
    std::span<const glm::vec3> positions;
    std::span<const std::uint32_t> indices;
    bool cullBack = true;

    glm::dvec3 vertex(std::uint32_t triangle, int k) const { return glm::dvec3(positions[indices[3 * triangle + k]]); }
};

// Every draw of the frame, in draw order: the same positions, indices and cull rule as
// renderFrame (ref/frame/frame.cpp: CullMode::None for doubleSided materials, else Back).
std::vector<DrawTriangles> frameDrawTriangles(const Scene& scene, const Frame& frame);

struct EmbreeDeviceDeleter {
    void operator()(RTCDeviceTy* d) const { rtcReleaseDevice(d); }
};
struct EmbreeSceneDeleter {
    void operator()(RTCSceneTy* s) const { rtcReleaseScene(s); }
};
using EmbreeDevicePtr = std::unique_ptr<RTCDeviceTy, EmbreeDeviceDeleter>;
using EmbreeScenePtr = std::unique_ptr<RTCSceneTy, EmbreeSceneDeleter>;

// The Embree device, with the two properties the checks rely on verified (no compiled-in
// back-face culling, filter functions supported). `command` names the check in messages.
EmbreeDevicePtr newEmbreeDevice(std::string_view command);

// Throws std::runtime_error "<command>: Embree failed to <step> (error N)" on a device error.
void checkEmbree(RTCDevice device, std::string_view command, std::string_view step);

// The scene of `draws` (which must outlive it: the filter reads them through the user pointer).
EmbreeScenePtr buildEmbreeScene(RTCDevice device, const std::vector<DrawTriangles>& draws, std::string_view command);

inline constexpr int kCheckRowGrain = 4;  // rows per task: a constant, so the partition is too

// Runs f(y) for every row in fixed chunks of kCheckRowGrain rows (the partition is a constant).
template <class F>
void forEachCheckRow(int height, F&& f) {
    ohref::parallelFor(
        tbb::blocked_range<int>(0, height, kCheckRowGrain),
        [&](const tbb::blocked_range<int>& r) {
            for (int y = r.begin(); y != r.end(); ++y) f(y);
        },
        tbb::simple_partitioner());
}

}  // namespace ohref::ref
