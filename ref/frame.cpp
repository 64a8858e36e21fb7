#include "ref/frame.h"

#include "post/tonemap.h"
#include "shading/forward.h"
#include "shading/lights.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <chrono>
#include <utility>

namespace ohref::ref {

namespace {

// Times one pass and records it under its kPasses name.
template <class F>
void timed(std::vector<PassTiming>& timings, std::string_view pass, F&& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    timings.push_back({std::string(pass), std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()});
}

shading::SurfaceMaterial surfaceMaterial(const Scene& scene, int material) {
    shading::SurfaceMaterial s;  // glTF's default material: white, metallic 1, roughness 1
    if (material < 0) return s;
    const Material& m = scene.materials[material];
    s.baseColor = glm::vec3(m.baseColorFactor);
    s.metallic = m.metallicFactor;
    s.roughness = m.roughnessFactor;
    s.emissive = m.emissiveFactor * m.emissiveStrength;
    s.sss = m.sss;
    s.doubleSided = m.doubleSided;
    return s;
}

std::array<shading::DirectionalLight, 3> lightRig(const Lighting& l) {
    return {shading::makeDirectionalLight(l.key.direction, l.key.color, l.key.intensity),
            shading::makeDirectionalLight(l.fill.direction, l.fill.color, l.fill.intensity),
            shading::makeDirectionalLight(l.rim.direction, l.rim.color, l.rim.intensity)};
}

// PIPELINE.md step 7 at 100 % internal resolution: the canvas is the LDR image with alpha 1.
void blit(raster::ImageView<const raster::Rgba8> ldr, raster::Image<raster::Rgba8>& canvas) {
    canvas = raster::Image<raster::Rgba8>(ldr.width, ldr.height);
    tbb::parallel_for(
        tbb::blocked_range<int>(0, ldr.height, 16),
        [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y != rows.end(); ++y)
                for (int x = 0; x < ldr.width; ++x) {
                    raster::Rgba8 p = ldr(x, y);
                    p.a = 255;
                    canvas(x, y) = p;
                }
        },
        tbb::simple_partitioner());
}

}  // namespace

Frame renderFrame(const Scene& scene, const Job& job) {
    Frame frame;
    FrameBuffers& fb = frame.buffers;
    const int width = job.width, height = job.height;

    timed(frame.timings, "cpu", [&] { frame.cpu = runCpuPhase(scene, job); });

    // Draw calls: every primitive of every mesh the CPU phase did not cull, in node order.
    std::vector<raster::DrawCall> draws;
    std::vector<shading::ForwardDraw> forwardDraws;
    for (std::size_t m = 0; m < frame.cpu.posed.meshes.size(); ++m) {
        const PosedMesh& mesh = frame.cpu.posed.meshes[m];
        if (mesh.culled) continue;
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const PosedPrimitive& posed = mesh.primitives[p];
            const Primitive& prim = scene.meshes[mesh.mesh].primitives[p];
            const shading::SurfaceMaterial material = surfaceMaterial(scene, prim.material);
            draws.push_back({posed.positions, prim.indices, material.doubleSided ? raster::CullMode::None : raster::CullMode::Back});
            forwardDraws.push_back({posed.positions, posed.normals, prim.uv0, prim.indices, material});
            frame.drawSources.push_back({static_cast<int>(m), static_cast<int>(p)});
        }
    }

    timed(frame.timings, "raster", [&] {
        fb.draws = raster::assembleDraws(draws, frame.cpu.camera.viewProjection(), width, height);
        fb.visibility = raster::VisibilityBuffer(width, height);
        raster::rasterizeVisibility(fb.draws.triangles, fb.visibility);
    });

    timed(frame.timings, "forward", [&] {
        fb.hdrColor = raster::Image<raster::Rgba16f>(width, height);
        fb.sssAccum = raster::Image<raster::Rgb16f>(width, height);
        shading::ForwardParams params;
        params.cameraPosWorld = job.camera.position;
        params.lights = lightRig(job.lighting);
        params.clearColor = job.background;
        shading::forwardPass(params, forwardDraws, fb.draws, fb.visibility, fb.hdrColor.view(), fb.sssAccum.view());
    });

    timed(frame.timings, "tonemap", [&] {
        fb.ldrTonemap = raster::Image<raster::Rgba8>(width, height);
        post::tonemap(post::TonemapParams{}, std::as_const(fb.hdrColor).view(), fb.ldrTonemap.view());
    });

    timed(frame.timings, "blit", [&] { blit(std::as_const(fb.ldrTonemap).view(), fb.finalImage); });
    return frame;
}

}  // namespace ohref::ref
