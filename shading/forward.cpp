#include "shading/forward.h"

#include "raster/quad.h"
#include "shading/brdf.h"
#include "raster/parallel.h"

#include <cmath>

namespace ohref::shading {

namespace {

glm::vec3 normalizeOrZero(const glm::vec3& v) {
    const float len = std::sqrt(glm::dot(v, v));
    return len > 0.0f ? v / len : v;
}

template <class T>
T lerp3(std::span<const T> v, std::uint32_t i0, std::uint32_t i1, std::uint32_t i2, const glm::vec3& b) {
    return (v[i0] * b.x + v[i1] * b.y) + v[i2] * b.z;
}

// The attributes of one pixel of one triangle (quad derivatives only where a texture needs them).
struct Surface {
    glm::vec3 posWorld;
    glm::vec3 normal;   // interpolated vertex normal, unit, facing the viewer's side for double-sided
    glm::vec4 tangent;  // interpolated, w the handedness of vertex 0
    glm::vec2 uv[2], dUVdx[2], dUVdy[2];
};

bool hasTextures(const SurfaceMaterial& m) {
    return m.baseColorTexture.texture || m.metallicRoughnessTexture.texture || m.normalTexture.texture ||
           m.occlusionTexture.texture || m.emissiveTexture.texture;
}

Surface interpolate(const ForwardDraw& draw, std::uint32_t triangle, const raster::TriangleSetup& setup, int x, int y,
                    int height, bool derivatives) {
    const std::uint32_t i0 = draw.indices[3 * triangle], i1 = draw.indices[3 * triangle + 1],
                        i2 = draw.indices[3 * triangle + 2];
    raster::QuadSample q;
    if (derivatives) q = raster::quadSample(setup, x, y, height);
    else q.bary = raster::sourceBarycentrics(setup, x, y);
    Surface s;
    s.posWorld = lerp3(draw.positions, i0, i1, i2, q.bary);
    s.normal = normalizeOrZero(lerp3(draw.normals, i0, i1, i2, q.bary));
    // glTF: the back face of a double-sided material is lit with the reversed normal.
    if (draw.material.doubleSided && !setup.frontFacing) s.normal = -s.normal;
    s.tangent = draw.tangents.empty() ? glm::vec4(0.0f) : glm::vec4(glm::vec3(lerp3(draw.tangents, i0, i1, i2, q.bary)), draw.tangents[i0].w);
    const std::span<const glm::vec2> sets[2] = {draw.uv0, draw.uv1.empty() ? draw.uv0 : draw.uv1};
    for (int k = 0; k < 2; ++k) {
        s.uv[k] = lerp3(sets[k], i0, i1, i2, q.bary);
        s.dUVdx[k] = derivatives ? lerp3(sets[k], i0, i1, i2, q.ddx) : glm::vec2(0.0f);
        s.dUVdy[k] = derivatives ? lerp3(sets[k], i0, i1, i2, q.ddy) : glm::vec2(0.0f);
    }
    return s;
}

// texture(sampler, uv) of one slot, with its UV set, KHR_texture_transform and derivatives.
glm::vec4 fetch(const TextureBinding& tb, const Surface& s) {
    glm::vec2 uv = s.uv[tb.texCoord], dx = s.dUVdx[tb.texCoord], dy = s.dUVdy[tb.texCoord];
    if (tb.hasTransform) {
        uv = applyTextureTransform(tb.transform, uv);
        dx = applyTextureTransformToDerivative(tb.transform, dx);
        dy = applyTextureTransformToDerivative(tb.transform, dy);
    }
    return sampleGrad(*tb.texture, tb.sampler, uv, dx, dy);
}

// Tangent-space normal mapping (docs/pipeline.md §5.4): R and G give x and y, z = sqrt(max(0,
// 1 − x² − y²)); x and y are then scaled by normalTexture.scale and the result normalised, as
// engines that store RG normals (BC5) do. The tangent frame is Gram-Schmidt against the
// interpolated normal, bitangent cross(N, T)·w (glTF).
glm::vec3 mappedNormal(const SurfaceMaterial& m, const Surface& s) {
    if (!m.normalTexture.texture || s.tangent.w == 0.0f) return s.normal;
    const glm::vec4 t = fetch(m.normalTexture, s);
    const float x = t.r * 2.0f - 1.0f, y = t.g * 2.0f - 1.0f;
    const float z = std::sqrt(std::fmax(0.0f, (1.0f - x * x) - y * y));
    const glm::vec3 n = s.normal;
    const glm::vec3 tan = normalizeOrZero(glm::vec3(s.tangent) - n * glm::dot(n, glm::vec3(s.tangent)));
    const glm::vec3 bit = glm::cross(n, tan) * s.tangent.w;
    return normalizeOrZero((tan * (x * m.normalScale) + bit * (y * m.normalScale)) + n * z);
}

struct Shaded {
    glm::vec3 color;
    glm::vec3 diffuse;  // every diffuse term, occlusion and shadow applied: SSS_ACCUM
};

Shaded shade(const ForwardParams& params, const SurfaceMaterial& m, const Surface& s) {
    // Material inputs.
    glm::vec4 base = m.baseColorFactor;
    if (m.baseColorTexture.texture) base = base * fetch(m.baseColorTexture, s);
    float roughness = m.roughness, metallic = m.metallic;
    if (m.metallicRoughnessTexture.texture) {
        const glm::vec4 mr = fetch(m.metallicRoughnessTexture, s);
        roughness = roughness * mr.g;
        metallic = metallic * mr.b;
    }
    float ao = 1.0f;  // glTF: 1 + strength·(texture.r − 1)
    if (m.occlusionTexture.texture) ao = 1.0f + m.occlusionStrength * (fetch(m.occlusionTexture, s).r - 1.0f);
    glm::vec3 emissive = m.emissive;
    if (m.emissiveTexture.texture) emissive = emissive * glm::vec3(fetch(m.emissiveTexture, s));
    const glm::vec3 albedo(base);
    const glm::vec3 n = mappedNormal(m, s);
    const glm::vec3 v = normalizeOrZero(params.cameraPosWorld - s.posWorld);

    // Direct light: key (shadowed), fill, rim.
    BrdfInputs in;
    in.N = n;
    in.V = v;
    in.albedo = albedo;
    in.metallic = metallic;
    in.roughness = roughness;
    in.F0 = baseReflectivity(albedo, metallic);
    glm::vec3 diffuse(0.0f), specular(0.0f);
    for (std::size_t i = 0; i < params.lights.size(); ++i) {
        const DirectionalLight& light = params.lights[i];
        // A light behind the surface adds exactly +0 (both parts end in ·max(n·l, 0) of finite,
        // non-negative factors), so it is skipped without changing a bit.
        if (!(glm::dot(n, light.toLight) > 0.0f)) continue;
        in.L = light.toLight;
        in.radiance = light.radiance;
        if (i == 0 && params.shadowMap) {
            const float shadow = shadowAmount(params.shadow, *params.shadowMap, s.posWorld, glm::dot(s.normal, light.toLight));
            in.radiance = in.radiance * (1.0f - shadow);
        }
        const BrdfResult r = cookTorrance(in);
        diffuse += r.diffuse;
        specular += r.specular;
    }
    const glm::vec3 directDiffuse = diffuse * ao;

    // Image-based light (docs/algorithms.md §4.5); occlusion on its diffuse part (docs/pipeline.md §5.4).
    glm::vec3 iblDiffuse(0.0f), iblSpecular(0.0f);
    if (params.ibl) {
        const AmbientIbl a = ambientIbl(*params.ibl, n, v, albedo, metallic, roughness);
        iblDiffuse = a.diffuse * ao;
        iblSpecular = a.specular;
    }
    // color = ambient + Lo, then emissive (the seed's order).
    Shaded out;
    out.color = ((iblDiffuse + iblSpecular) + (directDiffuse + specular)) + emissive;
    out.diffuse = directDiffuse + iblDiffuse;
    return out;
}

}  // namespace

bool alphaCovered(const void* context, std::uint32_t triangle, int x, int y) {
    const ForwardCoverage& c = *static_cast<const ForwardCoverage*>(context);
    const raster::TriangleSetup& setup = c.assembled->triangles[triangle];
    const std::uint32_t d = setup.draw;
    const ForwardDraw& draw = c.draws[d];
    const SurfaceMaterial& m = draw.material;
    float alpha = m.baseColorFactor.a;
    if (m.baseColorTexture.texture) {
        const Surface s = interpolate(draw, setup.source - c.assembled->drawBase[d], setup, x, y, c.height, true);
        alpha = alpha * fetch(m.baseColorTexture, s).a;
    }
    return !(alpha < m.alphaCutoff);
}

void forwardPass(const ForwardParams& params, std::span<const ForwardDraw> draws, const raster::AssembledDraws& assembled,
                 const raster::VisibilityBuffer& visibility, const ForwardOutputs& out) {
    const int width = visibility.width, height = visibility.height;
    const raster::Rgba16f clear{raster::Half::fromFloat(params.clearColor.r), raster::Half::fromFloat(params.clearColor.g),
                                raster::Half::fromFloat(params.clearColor.b), raster::Half::fromFloat(params.clearColor.a)};
    const raster::Rgb16f noSss{raster::Half::fromFloat(0.0f), raster::Half::fromFloat(0.0f), raster::Half::fromFloat(0.0f)};
    ohref::parallelRows(height, [&](int y) {
        for (int x = 0; x < width; ++x) {
            const std::uint32_t id = visibility.triangleAt(x, y);
            if (id == raster::kNoTriangle) {
                out.hdrColor(x, y) = clear;
                out.sssAccum(x, y) = noSss;
                out.skinMask(x, y) = 0;
                out.viewDepth(x, y) = 0.0f;
                continue;
            }
            const raster::TriangleSetup& setup = assembled.triangles[id];
            const std::uint32_t d = setup.draw;
            const ForwardDraw& draw = draws[d];
            const Surface s = interpolate(draw, setup.source - assembled.drawBase[d], setup, x, y, height,
                                          hasTextures(draw.material));
            const Shaded c = shade(params, draw.material, s);
            out.hdrColor(x, y) = {raster::Half::fromFloat(c.color.r), raster::Half::fromFloat(c.color.g),
                                  raster::Half::fromFloat(c.color.b), raster::Half::fromFloat(1.0f)};
            const bool skin = draw.material.sss;
            out.sssAccum(x, y) = skin ? raster::Rgb16f{raster::Half::fromFloat(c.diffuse.r),
                                                       raster::Half::fromFloat(c.diffuse.g),
                                                       raster::Half::fromFloat(c.diffuse.b)}
                                      : noSss;
            out.skinMask(x, y) = skin ? 1 : 0;
            // Linear view depth: metres in front of the camera (view space looks down −z).
            out.viewDepth(x, y) = -(params.view[0][2] * s.posWorld.x + params.view[1][2] * s.posWorld.y +
                                    params.view[2][2] * s.posWorld.z + params.view[3][2]);
        }
    });
}

}  // namespace ohref::shading
