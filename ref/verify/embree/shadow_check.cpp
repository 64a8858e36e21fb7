#include "ref/verify/embree/shadow_check.h"

#include "raster/parallel.h"
#include "raster/setup.h"
#include "ref/verify/embree/embree_scene.h"
#include "ref/io/error.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>

namespace ohref::ref {

namespace {

constexpr const char* kCommand = "check-shadows";

glm::vec3 normalizeOrZero(const glm::vec3& v) {
    const float len = std::sqrt(glm::dot(v, v));
    return len > 0.0f ? v / len : v;
}

// What one pixel needs: the frame's triangles, the map and the Embree scene.
struct Oracle {
    RTCScene scene;
    std::span<const Scene> gltf;  // one per character
    const Frame* frame;
    const shading::ShadowFit* fit;
    const shading::ShadowMap* map;
    glm::vec3 toLight;  // L = −normalize(key direction), as shading/lights.h makes it
    float rayOffset;    // kShadowRayOffset × r
};

// The visible surface point of pixel (x, y) and its shading normal, as shading/forward.cpp
// reconstructs them (docs/algorithms.md §7.3 barycentrics of the source triangle).
struct Surface {
    glm::vec3 posWorld;
    glm::vec3 normal;
};

Surface surfaceAt(const Oracle& o, std::uint32_t setupIndex, int x, int y) {
    const raster::AssembledDraws& assembled = o.frame->buffers.draws;
    const raster::TriangleSetup& setup = assembled.triangles[setupIndex];
    const std::uint32_t d = setup.draw;
    const std::uint32_t t = setup.source - assembled.drawBase[d];
    const DrawSource& src = o.frame->drawSources[d];
    const PosedMesh& mesh = o.frame->cpu.posed.meshes[src.posedMesh];
    const PosedPrimitive& posed = mesh.primitives[src.primitive];
    const Scene& scene = o.gltf[static_cast<std::size_t>(mesh.character)];
    const Primitive& prim = scene.meshes[mesh.mesh].primitives[src.primitive];
    const std::uint32_t i0 = prim.indices[3 * t], i1 = prim.indices[3 * t + 1], i2 = prim.indices[3 * t + 2];
    const glm::vec3 b = raster::sourceBarycentrics(setup, x, y);
    Surface s;
    s.posWorld = (posed.positions[i0] * b.x + posed.positions[i1] * b.y) + posed.positions[i2] * b.z;
    s.normal = normalizeOrZero((posed.normals[i0] * b.x + posed.normals[i1] * b.y) + posed.normals[i2] * b.z);
    const bool doubleSided = prim.material >= 0 && scene.materials[prim.material].doubleSided;
    if (doubleSided && !setup.frontFacing) s.normal = -s.normal;  // glTF: the back face's normal is reversed
    return s;
}

// The shadow ray: from the offset point towards the light, up to the light's eye plane.
CheckRay shadowRay(const Oracle& o, const Surface& s) {
    const shading::ShadowFit& fit = *o.fit;
    const glm::vec3 org = s.posWorld + s.normal * o.rayOffset;
    return {org, o.toLight, 0.0f, std::max(glm::dot(org - fit.eye, fit.dir), 0.0f)};  // tfar: the depth from the eye plane
}

// Embree's answer: is the shadow ray blocked by any triangle?
bool rayOccluded(const Oracle& o, const Surface& s) { return occluded(o.scene, shadowRay(o, s)); }

// The distance from the (offset) point to the nearest occluder along the shadow ray.
float occluderDistance(const Oracle& o, const Surface& s) { return nearestHit(o.scene, shadowRay(o, s)).t; }

void checkRow(const Oracle& o, int y, ShadowCheckReport& row) {
    const raster::VisibilityBuffer& vis = o.frame->buffers.visibility;
    const shading::ShadowMap& map = *o.map;
    const glm::mat4 lightViewProjection = o.fit->viewProjection();
    for (int x = 0; x < vis.width; ++x) {
        const std::uint32_t setupIndex = vis.triangleAt(x, y);
        if (setupIndex == raster::kNoTriangle) continue;
        ++row.covered;
        const Surface s = surfaceAt(o, setupIndex, x, y);
        const float NdotL = glm::dot(s.normal, o.toLight);
        if (!(NdotL > 0.0f)) {
            ++row.facingAway;
            continue;
        }
        ++row.compared;
        const bool mapShadowed = shading::pcfShadow<shading::PcfKernel::Hard1x1>(map, lightViewProjection, s.posWorld, NdotL) == 1.0f;
        const float pcf = shading::pcfShadow<shading::PcfKernel::Pcf3x3>(map, lightViewProjection, s.posWorld, NdotL);
        const bool rayShadowed = rayOccluded(o, s);
        row.mapShadowed += mapShadowed ? 1 : 0;
        row.rayShadowed += rayShadowed ? 1 : 0;
        const bool agree = mapShadowed == rayShadowed;
        if (pcf > 0.0f && pcf < 1.0f) {
            ++row.edge;
            row.agreeAtEdge += agree ? 1 : 0;
            continue;
        }
        if (agree) {
            ++row.agreeOffEdge;
            continue;
        }
        float distance = 0.0f;
        if (mapShadowed) {
            ++row.mapOnlyOffEdge;
        } else {
            // The map's depth units are world distance / 2r along the light, so an occluder nearer
            // than bias·2r (plus the ray offset) is one the dynamic bias hides by design.
            ++row.rayOnlyOffEdge;
            distance = occluderDistance(o, s);
            const float biasWorld = shading::shadowBias(NdotL) * 2.0f * o.fit->radius + o.rayOffset;
            row.rayOnlyWithinBiasOffEdge += distance <= biasWorld ? 1 : 0;
        }
        if (row.firstOffEdge.size() < kShadowMaxReported) row.firstOffEdge.push_back({x, y, mapShadowed, pcf, distance});
    }
}

}  // namespace


FrameShadow renderFrameShadow(const Scene& scene, const Job& job, const Frame& frame) {
    return renderFrameShadow({&scene, 1}, job, frame);
}

ShadowCheckReport checkShadows(const Scene& scene, const Frame& frame, const shading::ShadowFit& fit, const shading::ShadowMap& map) {
    return checkShadows({&scene, 1}, frame, fit, map);
}

FrameShadow renderFrameShadow(std::span<const Scene> scenes, const Job& job, const Frame& frame) {
    const Aabb bounds = shadowCasterBounds(frame.cpu.posed);
    FrameShadow shadow;
    if (bounds.empty()) return shadow;  // every mesh culled: no map, and no pixel to look it up
    shadow.fit = shading::fitShadow(bounds.min, bounds.max, job.lighting.key.direction);
    // The frame's draws (its non-culled meshes), in draw order; renderShadowMap ignores the cull modes.
    const std::vector<DrawTriangles> triangles = frameDrawTriangles(scenes, frame);
    std::vector<raster::DrawCall> draws;
    draws.reserve(triangles.size());
    for (const DrawTriangles& t : triangles) draws.push_back({t.positions, t.indices, raster::CullMode::None});
    shadow.map = shading::renderShadowMap(draws, shadow.fit, shading::shadowMapSize(qualityIndex(job.quality)));
    return shadow;
}

ShadowCheckReport checkShadows(std::span<const Scene> scenes, const Frame& frame, const shading::ShadowFit& fit, const shading::ShadowMap& map) {
    OHREF_CHECK(frame.buffers.draws.drawBase.size() == frame.drawSources.size() + 1, "check-shadows: draws and sources differ");
    OHREF_CHECK(map.size > 0 || frame.drawSources.empty(), "check-shadows: the frame has draws but no shadow map");
    const EmbreeDevicePtr device = newEmbreeDevice(kCommand);
    // All triangles, no culling: the shadow pass draws both faces.
    std::vector<DrawTriangles> draws = frameDrawTriangles(scenes, frame);
    for (DrawTriangles& d : draws) d.cullBack = false;
    const EmbreeScenePtr rtScene = buildEmbreeScene(device.get(), draws, kCommand);
    const Oracle oracle{rtScene.get(), scenes, &frame, &fit, &map, -fit.dir, kShadowRayOffset * fit.radius};

    // Per row, then summed in row order.
    const int height = frame.buffers.visibility.height;
    std::vector<ShadowCheckReport> rows(static_cast<std::size_t>(height));
    ohref::parallelRows(height, [&](int y) { checkRow(oracle, y, rows[y]); }, kCheckRowGrain);
    checkEmbree(device.get(), kCommand, "trace");

    ShadowCheckReport report;
    for (const ShadowCheckReport& row : rows) {
        report.covered += row.covered;
        report.facingAway += row.facingAway;
        report.compared += row.compared;
        report.rayShadowed += row.rayShadowed;
        report.mapShadowed += row.mapShadowed;
        report.edge += row.edge;
        report.agreeOffEdge += row.agreeOffEdge;
        report.agreeAtEdge += row.agreeAtEdge;
        report.mapOnlyOffEdge += row.mapOnlyOffEdge;
        report.rayOnlyOffEdge += row.rayOnlyOffEdge;
        report.rayOnlyWithinBiasOffEdge += row.rayOnlyWithinBiasOffEdge;
        for (const ShadowMismatch& m : row.firstOffEdge)
            if (report.firstOffEdge.size() < kShadowMaxReported) report.firstOffEdge.push_back(m);
    }
    return report;
}

}  // namespace ohref::ref
