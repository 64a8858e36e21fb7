#include "ref/verify/embree/embree_scene.h"

#include "ref/io/error.h"

#include <stdexcept>
#include <string>

namespace ohref::ref {

namespace {

// Front-facing test in world space. A triangle is front-facing when it is counter-clockwise in
// GL window coordinates; a right-handed view and a GL projection keep the orientation seen by
// the viewer, so that is: its right-hand normal (v1 − v0) × (v2 − v0) points back along the ray.
// Double, so that the sign is exact for all but triangles seen exactly edge-on (which cover no
// pixel centre in the rasterizer either; those count as back faces).
bool frontFacing(const DrawTriangles& d, std::uint32_t triangle, const glm::dvec3& dir) {
    const glm::dvec3 v0 = d.vertex(triangle, 0), v1 = d.vertex(triangle, 1), v2 = d.vertex(triangle, 2);
    return glm::dot(glm::cross(v1 - v0, v2 - v0), dir) < 0.0;
}

// Intersection filter of a draw culled with CullMode::Back: rejects hits on back faces, so that
// Embree goes on to the next nearest hit as the rasterizer's depth test would.
void cullBackFaces(const RTCFilterFunctionNArguments* args) {
    const auto* draw = static_cast<const DrawTriangles*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const glm::dvec3 dir(RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                             RTCRayN_dir_z(args->ray, args->N, i));
        if (!frontFacing(*draw, RTCHitN_primID(args->hit, args->N, i), dir)) args->valid[i] = 0;
    }
}

// The RTCRay of a CheckRay: one ray, mask all ones, time 0.
RTCRay rtcRay(const CheckRay& r) {
    RTCRay ray;
    ray.org_x = r.org.x;
    ray.org_y = r.org.y;
    ray.org_z = r.org.z;
    ray.dir_x = r.dir.x;
    ray.dir_y = r.dir.y;
    ray.dir_z = r.dir.z;
    ray.tnear = r.tnear;
    ray.tfar = r.tfar;
    ray.time = 0.0f;
    ray.mask = 0xFFFFFFFFu;
    ray.id = 0;
    ray.flags = 0;
    return ray;
}

}  // namespace

CheckHit nearestHit(RTCScene scene, const CheckRay& ray) {
    RTCRayHit rh;
    rh.ray = rtcRay(ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene, &context, &rh);
    CheckHit hit;
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
    hit.geomID = rh.hit.geomID;
    hit.primID = rh.hit.primID;
    hit.t = rh.ray.tfar;
    return hit;
}

bool occluded(RTCScene scene, const CheckRay& ray) {
    RTCRay r = rtcRay(ray);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcOccluded1(scene, &context, &r);
    return r.tfar < 0.0f;  // Embree sets tfar to −inf on a hit
}

std::vector<DrawTriangles> frameDrawTriangles(std::span<const Scene> scenes, const Frame& frame) {
    std::vector<DrawTriangles> draws;
    draws.reserve(frame.drawSources.size());
    for (const DrawSource& src : frame.drawSources) {
        const PosedMesh& mesh = frame.cpu.posed.meshes[src.posedMesh];
        const Scene& scene = scenes[static_cast<std::size_t>(mesh.character)];
        const Primitive& prim = scene.meshes[mesh.mesh].primitives[src.primitive];
        const bool doubleSided = prim.material >= 0 && scene.materials[prim.material].doubleSided;
        draws.push_back({mesh.primitives[src.primitive].positions, prim.indices, !doubleSided});
    }
    return draws;
}

void checkEmbree(RTCDevice device, std::string_view command, std::string_view step) {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
        throw std::runtime_error(std::string(command) + ": Embree failed to " + std::string(step) + " (error " + std::to_string(e) + ")");
}

EmbreeDevicePtr newEmbreeDevice(std::string_view command) {
    EmbreeDevicePtr device(rtcNewDevice(nullptr));
    if (!device) throw std::runtime_error(std::string(command) + ": Embree could not create a device");
    // Hits on back faces are needed for doubleSided draws; a build with culling compiled in would drop them.
    OHREF_CHECK(rtcGetDeviceProperty(device.get(), RTC_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED) == 0,
                "Embree was built with back-face culling");
    OHREF_CHECK(rtcGetDeviceProperty(device.get(), RTC_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED) != 0,
                "Embree was built without filter functions");
    return device;
}

EmbreeScenePtr buildEmbreeScene(RTCDevice device, const std::vector<DrawTriangles>& draws, std::string_view command) {
    EmbreeScenePtr scene(rtcNewScene(device));
    rtcSetSceneFlags(scene.get(), RTC_SCENE_FLAG_ROBUST);  // no accuracy-reducing shortcuts at edges
    for (std::size_t d = 0; d < draws.size(); ++d) {
        const DrawTriangles& draw = draws[d];
        const std::size_t triangles = draw.indices.size() / 3;
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* verts = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                  3 * sizeof(float), draw.positions.size()));
        for (std::size_t v = 0; v < draw.positions.size(); ++v)
            for (int c = 0; c < 3; ++c) verts[3 * v + c] = draw.positions[v][c];
        auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), triangles));
        for (std::size_t i = 0; i < 3 * triangles; ++i) {
            OHREF_CHECK(draw.indices[i] < draw.positions.size(), "Embree scene: index out of range");
            idx[i] = draw.indices[i];
        }
        rtcSetGeometryUserData(geom, const_cast<DrawTriangles*>(&draw));
        if (draw.cullBack) rtcSetGeometryIntersectFilterFunction(geom, cullBackFaces);
        rtcCommitGeometry(geom);
        rtcAttachGeometryByID(scene.get(), geom, static_cast<unsigned>(d));
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(scene.get());
    checkEmbree(device, command, "build the scene");
    return scene;
}

}  // namespace ohref::ref
