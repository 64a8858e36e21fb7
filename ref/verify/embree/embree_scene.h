// ref/verify/embree/embree_scene.h: the Embree 3 scene of a rendered frame, shared by the ray-traced checks
// (ref/verify/embree/visibility_check.h, ref/verify/embree/shadow_check.h).
//
// One triangle geometry per draw call of the frame, attached with geomID = draw index, the
// vertices copied bit for bit from the skinned, morphed world-space positions the frame drew.
// A draw marked cullBack rejects hits on back faces (GL: counter-clockwise is front) in an
// intersection filter; the shadow check marks none. The scene is built RTC_SCENE_FLAG_ROBUST.
// Both checks cast their rays through nearestHit / occluded, and run their rows with
// ohref::parallelRows in chunks of kCheckRowGrain rows (a fixed partition).
#pragma once

#include "ref/frame/frame.h"
#include "ref/scene/scene.h"

#include <embree3/rtcore.h>

#include <cstdint>
#include <limits>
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
// `scenes` holds one scene per character of the frame's job (a draw's mesh is of its
// PosedMesh::character's scene).
std::vector<DrawTriangles> frameDrawTriangles(std::span<const Scene> scenes, const Frame& frame);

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

// A ray segment of a check: org + t·dir for t in [tnear, tfar], in float as Embree takes it.
struct CheckRay {
    glm::vec3 org{0.0f};
    glm::vec3 dir{0.0f};
    float tnear = 0.0f;
    float tfar = 0.0f;
};

// The nearest hit along a CheckRay: the draw (geomID = draw index), its triangle (primID) and the
// ray parameter t; geomID is RTC_INVALID_GEOMETRY_ID and t infinite when the segment hits nothing.
struct CheckHit {
    unsigned geomID = RTC_INVALID_GEOMETRY_ID;
    unsigned primID = RTC_INVALID_GEOMETRY_ID;
    float t = std::numeric_limits<float>::infinity();

    bool hit() const { return geomID != RTC_INVALID_GEOMETRY_ID; }
};

// The checks' one ray query: rtcIntersect1 of the segment against `scene` (the cull filters of
// buildEmbreeScene apply), one ray, mask all ones, time 0.
CheckHit nearestHit(RTCScene scene, const CheckRay& ray);
// Whether anything blocks the segment (rtcOccluded1, the same ray).
bool occluded(RTCScene scene, const CheckRay& ray);

inline constexpr int kCheckRowGrain = 4;  // rows per task of the checks: a constant, so the partition is too

}  // namespace ohref::ref
