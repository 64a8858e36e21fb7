#include "shading/forward.h"

#include "shading/brdf.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <cmath>

namespace ohref::shading {

namespace {

constexpr int kRowsPerTask = 16;

glm::vec3 normalizeOrZero(const glm::vec3& v) {
    const float len = std::sqrt(glm::dot(v, v));
    return len > 0.0f ? v / len : v;
}

struct Shaded {
    glm::vec3 color;
    glm::vec3 diffuse;
};

// PIPELINE.md step 4 for one pixel of triangle `setup`.
Shaded shadePixel(const ForwardParams& params, const ForwardDraw& draw, std::uint32_t triangle,
                  const raster::TriangleSetup& setup, int x, int y) {
    const std::uint32_t i0 = draw.indices[3 * triangle], i1 = draw.indices[3 * triangle + 1],
                        i2 = draw.indices[3 * triangle + 2];
    const glm::vec3 b = raster::sourceBarycentrics(setup, x, y);
    const glm::vec3 posWorld = (draw.positions[i0] * b.x + draw.positions[i1] * b.y) + draw.positions[i2] * b.z;
    glm::vec3 n = normalizeOrZero((draw.normals[i0] * b.x + draw.normals[i1] * b.y) + draw.normals[i2] * b.z);
    // glTF: the back face of a double-sided material is lit with the reversed normal.
    if (draw.material.doubleSided && !setup.frontFacing) n = -n;
    const glm::vec3 v = normalizeOrZero(params.cameraPosWorld - posWorld);

    const SurfaceMaterial& m = draw.material;
    BrdfInputs in;
    in.N = n;
    in.V = v;
    in.albedo = m.baseColor;
    in.metallic = m.metallic;
    in.roughness = m.roughness;
    in.F0 = baseReflectivity(m.baseColor, m.metallic);
    Shaded out{glm::vec3(0.0f), glm::vec3(0.0f)};
    glm::vec3 specular(0.0f);
    for (const DirectionalLight& light : params.lights) {
        // A light behind the surface adds exactly +0 (both parts end in ·max(n·l, 0) of finite,
        // non-negative factors), so it is skipped without changing a bit.
        if (!(glm::dot(n, light.toLight) > 0.0f)) continue;
        in.L = light.toLight;
        in.radiance = light.radiance;
        const BrdfResult r = cookTorrance(in);
        out.diffuse += r.diffuse;
        specular += r.specular;
    }
    out.color = (out.diffuse + specular) + m.emissive;
    return out;
}

}  // namespace

void forwardPass(const ForwardParams& params, std::span<const ForwardDraw> draws, const raster::AssembledDraws& assembled,
                 const raster::VisibilityBuffer& visibility, raster::ImageView<raster::Rgba16f> hdrColor,
                 raster::ImageView<raster::Rgb16f> sssAccum) {
    const int width = visibility.width, height = visibility.height;
    const raster::Rgba16f clear{raster::Half::fromFloat(params.clearColor.r), raster::Half::fromFloat(params.clearColor.g),
                                raster::Half::fromFloat(params.clearColor.b), raster::Half::fromFloat(params.clearColor.a)};
    const raster::Rgb16f noSss{raster::Half::fromFloat(0.0f), raster::Half::fromFloat(0.0f), raster::Half::fromFloat(0.0f)};
    tbb::parallel_for(
        tbb::blocked_range<int>(0, height, kRowsPerTask),
        [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y != rows.end(); ++y) {
                for (int x = 0; x < width; ++x) {
                    const std::uint32_t id = visibility.triangleAt(x, y);
                    if (id == raster::kNoTriangle) {
                        hdrColor(x, y) = clear;
                        sssAccum(x, y) = noSss;
                        continue;
                    }
                    const raster::TriangleSetup& setup = assembled.triangles[id];
                    const std::uint32_t d = assembled.drawOf(setup.source);
                    const ForwardDraw& draw = draws[d];
                    const Shaded s = shadePixel(params, draw, setup.source - assembled.drawBase[d], setup, x, y);
                    hdrColor(x, y) = {raster::Half::fromFloat(s.color.r), raster::Half::fromFloat(s.color.g),
                                      raster::Half::fromFloat(s.color.b), raster::Half::fromFloat(1.0f)};
                    sssAccum(x, y) = draw.material.sss ? raster::Rgb16f{raster::Half::fromFloat(s.diffuse.r),
                                                                        raster::Half::fromFloat(s.diffuse.g),
                                                                        raster::Half::fromFloat(s.diffuse.b)}
                                                       : noSss;
                }
            }
        },
        tbb::simple_partitioner());
}

}  // namespace ohref::shading
