#include "shading/forward.h"

#include "shading/forward_chunk.h"

#include "raster/check.h"
#include "raster/quad.h"
#include "shading/brdf.h"
#include "raster/parallel.h"

#include <cmath>
#include <optional>

namespace ohref::shading {

namespace {

glm::vec3 normalizeOrZero(const glm::vec3& v) {
    const float len = std::sqrt(glm::dot(v, v));
    return len > 0.0f ? v / len : v;
}

template <class T>
inline T lerp3(std::span<const T> v, std::uint32_t i0, std::uint32_t i1, std::uint32_t i2, const glm::vec3& b) {
    return (v[i0] * b.x + v[i1] * b.y) + v[i2] * b.z;
}

// The attributes of one pixel of one triangle (quad derivatives only where a texture needs them).
struct Surface {
    glm::vec3 posWorld;
    glm::vec3 rawNormal;  // interpolated vertex normal, not normalised
    bool flip;            // glTF: the back face of a double-sided material is lit with the reversed normal
    glm::vec4 tangent;    // interpolated, w the handedness of vertex 0
    glm::vec2 uv[2], dUVdx[2], dUVdy[2];
};

bool hasTextures(const SurfaceMaterial& m) {
    return m.baseColorTexture.texture || m.metallicRoughnessTexture.texture || m.normalTexture.texture ||
           m.occlusionTexture.texture || m.emissiveTexture.texture;
}

// `rows`, when given, serves the quad derivatives of pixels visited along a row (the same values).
Surface interpolate(const ForwardDraw& draw, std::uint32_t triangle, const raster::TriangleSetup& setup, int x, int y,
                    int height, bool derivatives, raster::QuadRowSampler* rows = nullptr) {
    const std::uint32_t i0 = draw.indices[3 * triangle], i1 = draw.indices[3 * triangle + 1],
                        i2 = draw.indices[3 * triangle + 2];
    raster::QuadSample q;
    if (derivatives) q = rows ? rows->sample(setup, x, y, height) : raster::quadSample(setup, x, y, height);
    else q.bary = raster::sourceBarycentrics(setup, x, y);
    Surface s;
    s.posWorld = lerp3(draw.positions, i0, i1, i2, q.bary);
    s.rawNormal = lerp3(draw.normals, i0, i1, i2, q.bary);
    s.flip = draw.material.doubleSided && !setup.frontFacing;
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

// The vertex normal and the shading normal of a pixel, the scalar way.
struct Normals {
    glm::vec3 vertex;   // unit, facing the viewer's side for double-sided
    glm::vec3 shading;  // normal-mapped
};

// Tangent-space normal mapping (docs/pipeline.md §5.4): R and G give x and y, z = sqrt(max(0,
// 1 − x² − y²)); x and y are then scaled by normalTexture.scale and the result normalised, as
// engines that store RG normals (BC5) do. The tangent frame is Gram-Schmidt against the
// interpolated normal, bitangent cross(N, T)·w (glTF).
Normals normals(const detail::PixelInputs& p) {
    Normals out;
    out.vertex = normalizeOrZero(p.rawNormal);
    if (p.flip) out.vertex = -out.vertex;
    out.shading = out.vertex;
    if (!p.normalMapped) return out;
    const float x = p.normalTexel.x * 2.0f - 1.0f, y = p.normalTexel.y * 2.0f - 1.0f;
    const float z = std::sqrt(std::fmax(0.0f, (1.0f - x * x) - y * y));
    const glm::vec3 n = out.vertex;
    const glm::vec3 tan = normalizeOrZero(glm::vec3(p.tangent) - n * glm::dot(n, glm::vec3(p.tangent)));
    const glm::vec3 bit = glm::cross(n, tan) * p.tangent.w;
    out.shading = normalizeOrZero((tan * (x * p.normalScale) + bit * (y * p.normalScale)) + n * z);
    return out;
}

// Interpolation, material inputs and normal mapping of triangle `id` at pixel (x, y).
detail::PixelInputs pixelInputs(std::span<const ForwardDraw> draws, const raster::AssembledDraws& assembled, std::uint32_t id,
                                int x, int y, int height, raster::QuadRowSampler* rows = nullptr) {
    const raster::TriangleSetup& setup = assembled.triangles[id];
    const std::uint32_t d = setup.draw;
    const ForwardDraw& draw = draws[d];
    const SurfaceMaterial& m = draw.material;
    const Surface s = interpolate(draw, setup.source - assembled.drawBase[d], setup, x, y, height, hasTextures(m), rows);
    detail::PixelInputs p;
    p.posWorld = s.posWorld;
    p.rawNormal = s.rawNormal;
    p.flip = s.flip;
    p.tangent = s.tangent;
    glm::vec4 base = m.baseColorFactor;
    if (m.baseColorTexture.texture) base = base * fetch(m.baseColorTexture, s);
    p.roughness = m.roughness;
    p.metallic = m.metallic;
    if (m.metallicRoughnessTexture.texture) {
        const glm::vec4 mr = fetch(m.metallicRoughnessTexture, s);
        p.roughness = p.roughness * mr.g;
        p.metallic = p.metallic * mr.b;
    }
    p.ao = 1.0f;  // glTF: 1 + strength·(texture.r − 1)
    if (m.occlusionTexture.texture) p.ao = 1.0f + m.occlusionStrength * (fetch(m.occlusionTexture, s).r - 1.0f);
    p.emissive = m.emissive;
    if (m.emissiveTexture.texture) p.emissive = p.emissive * glm::vec3(fetch(m.emissiveTexture, s));
    p.albedo = glm::vec3(base);
    p.normalMapped = m.normalTexture.texture && s.tangent.w != 0.0f;
    p.normalTexel = p.normalMapped ? glm::vec2(fetch(m.normalTexture, s)) : glm::vec2(0.0f);
    p.normalScale = m.normalScale;
    return p;
}

struct Shaded {
    glm::vec3 color;
    glm::vec3 diffuse;  // every diffuse term, occlusion and shadow applied: SSS_ACCUM
};

// The key light's shadow fraction at a pixel, as shade() scales the key light by it.
float keyShadow(const ForwardParams& params, const detail::PixelInputs& p, const Normals& normals) {
    return shadowAmount(params.shadow, *params.shadowMap, p.posWorld, glm::dot(normals.vertex, params.lights[0].toLight));
}

Shaded shade(const ForwardParams& params, const detail::PixelInputs& p) {
    const Normals normal = normals(p);
    const glm::vec3 n = normal.shading;
    const glm::vec3 v = normalizeOrZero(params.cameraPosWorld - p.posWorld);

    // Direct light: key (shadowed), fill, rim.
    BrdfInputs in;
    in.N = n;
    in.V = v;
    in.albedo = p.albedo;
    in.metallic = p.metallic;
    in.roughness = p.roughness;
    in.F0 = baseReflectivity(p.albedo, p.metallic);
    glm::vec3 diffuse(0.0f), specular(0.0f);
    for (std::size_t i = 0; i < params.lights.size(); ++i) {
        const DirectionalLight& light = params.lights[i];
        // A light behind the surface adds exactly +0 (both parts end in ·max(n·l, 0) of finite,
        // non-negative factors), so it is skipped without changing a bit.
        if (!(glm::dot(n, light.toLight) > 0.0f)) continue;
        in.L = light.toLight;
        in.radiance = light.radiance;
        if (i == 0 && params.shadowMap) in.radiance = in.radiance * (1.0f - keyShadow(params, p, normal));
        const BrdfResult r = cookTorrance(in);
        diffuse += r.diffuse;
        specular += r.specular;
    }
    const glm::vec3 directDiffuse = diffuse * p.ao;

    // Image-based light (docs/algorithms.md §4.5); occlusion on its diffuse part (docs/pipeline.md §5.4).
    glm::vec3 iblDiffuse(0.0f), iblSpecular(0.0f);
    if (params.ibl) {
        const AmbientIbl a = ambientIbl(*params.ibl, n, v, p.albedo, p.metallic, p.roughness);
        iblDiffuse = a.diffuse * p.ao;
        iblSpecular = a.specular;
    }
    // color = ambient + Lo, then emissive (the seed's order).
    Shaded out;
    out.color = ((iblDiffuse + iblSpecular) + (directDiffuse + specular)) + p.emissive;
    out.diffuse = directDiffuse + iblDiffuse;
    return out;
}

float viewDepth(const ForwardParams& params, glm::vec3 posWorld) {
    // Linear view depth: metres in front of the camera (view space looks down −z).
    return -(params.view[0][2] * posWorld.x + params.view[1][2] * posWorld.y + params.view[2][2] * posWorld.z +
             params.view[3][2]);
}

// The outputs of a pixel that no triangle covers.
struct ClearOutputs {
    raster::Rgba16f color;
    raster::Rgb16f noSss;
    explicit ClearOutputs(const ForwardParams& params)
        : color{raster::Half::fromFloat(params.clearColor.r), raster::Half::fromFloat(params.clearColor.g),
                raster::Half::fromFloat(params.clearColor.b), raster::Half::fromFloat(params.clearColor.a)},
          noSss{raster::Half::fromFloat(0.0f), raster::Half::fromFloat(0.0f), raster::Half::fromFloat(0.0f)} {}
    void write(const ForwardOutputs& out, int x, int y) const {
        out.hdrColor(x, y) = color;
        out.sssAccum(x, y) = noSss;
        out.skinMask(x, y) = 0;
        out.viewDepth(x, y) = 0.0f;
    }
};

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

void forwardPassReference(const ForwardParams& params, std::span<const ForwardDraw> draws,
                          const raster::AssembledDraws& assembled, const raster::VisibilityBuffer& visibility,
                          const ForwardOutputs& out) {
    const int width = visibility.width, height = visibility.height;
    const ClearOutputs clear(params);
    const raster::Half one = raster::Half::fromFloat(1.0f);
    ohref::parallelRows(height, [&](int y) {
        for (int x = 0; x < width; ++x) {
            const std::uint32_t id = visibility.triangleAt(x, y);
            if (id == raster::kNoTriangle) {
                clear.write(out, x, y);
                continue;
            }
            const detail::PixelInputs p = pixelInputs(draws, assembled, id, x, y, height);
            const Shaded c = shade(params, p);
            out.hdrColor(x, y) = {raster::Half::fromFloat(c.color.r), raster::Half::fromFloat(c.color.g),
                                  raster::Half::fromFloat(c.color.b), one};
            const bool skin = draws[assembled.triangles[id].draw].material.sss;
            out.sssAccum(x, y) = skin ? raster::Rgb16f{raster::Half::fromFloat(c.diffuse.r),
                                                       raster::Half::fromFloat(c.diffuse.g),
                                                       raster::Half::fromFloat(c.diffuse.b)}
                                      : clear.noSss;
            out.skinMask(x, y) = skin ? 1 : 0;
            out.viewDepth(x, y) = viewDepth(params, p.posWorld);
        }
    });
}

namespace detail {

CubeLanes::CubeLanes(const SeamlessCube& cube) : texels(cube.texels()), levels(cube.levels()) {
    OHREF_CHECK(cube.texelCount() < (std::size_t{1} << 31), "a cube's padded texels have 32-bit indices");
    for (int l = 0; l < levels; ++l) {
        sizes.push_back((cube.size() >> l) > 0 ? (cube.size() >> l) : 1);
        for (int f = 0; f < 6; ++f) offsets.push_back(static_cast<std::int32_t>(cube.offset(l, f)));
    }
}

IblLanes::IblLanes(const IblMaps& maps)
    : irradianceCube(maps.irradiance),
      prefilteredCube(maps.prefiltered),
      irradiance(irradianceCube),
      prefiltered(prefilteredCube),
      lut(&maps.brdfLut.pixels.data()->r),
      lutWidth(maps.brdfLut.width),
      lutHeight(maps.brdfLut.height) {}

void padChunk(ForwardChunk& c) {
    for (int i = c.count; i < kForwardChunkLanes; ++i) {
        for (int k = 0; k < 3; ++k) {
            c.pos[k][i] = c.pos[k][0];
            c.vertexNormal[k][i] = c.vertexNormal[k][0];
            c.albedo[k][i] = c.albedo[k][0];
            c.emissive[k][i] = c.emissive[k][0];
        }
        c.metallic[i] = c.metallic[0];
        c.roughness[i] = c.roughness[0];
        c.ao[i] = c.ao[0];
        for (int k = 0; k < 4; ++k) c.tangent[k][i] = c.tangent[k][0];
        c.normalTexel[0][i] = c.normalTexel[0][0];
        c.normalTexel[1][i] = c.normalTexel[1][0];
        c.normalScale[i] = c.normalScale[0];
        c.flip[i] = c.flip[0];
        c.normalMapped[i] = c.normalMapped[0];
    }
}

}  // namespace detail

// The vector form: each row in batches of up to kForwardChunk covered pixels (forward_chunk.h).
void forwardPass(const ForwardParams& params, std::span<const ForwardDraw> draws, const raster::AssembledDraws& assembled,
                 const raster::VisibilityBuffer& visibility, const ForwardOutputs& out) {
    using detail::ForwardChunk;
    const int width = visibility.width, height = visibility.height;
    const ClearOutputs clear(params);
    const raster::Half one = raster::Half::fromFloat(1.0f);
    std::optional<detail::IblLanes> iblLanes;
    if (params.ibl) iblLanes.emplace(*params.ibl);
    ohref::parallelRows(height, [&](int y) {
        ForwardChunk c;
        raster::QuadRowSampler rows;
        int x = 0;
        while (x < width) {
            c.count = 0;
            for (; x < width && c.count < detail::kForwardChunk; ++x) {
                const std::uint32_t id = visibility.triangleAt(x, y);
                if (id == raster::kNoTriangle) {
                    clear.write(out, x, y);
                    continue;
                }
                const detail::PixelInputs p = pixelInputs(draws, assembled, id, x, y, height, &rows);
                const int i = c.count++;
                c.x[i] = x;
                c.skin[i] = draws[assembled.triangles[id].draw].material.sss;
                for (int k = 0; k < 3; ++k) {
                    c.pos[k][i] = p.posWorld[k];
                    c.vertexNormal[k][i] = p.rawNormal[k];
                    c.albedo[k][i] = p.albedo[k];
                    c.emissive[k][i] = p.emissive[k];
                }
                c.metallic[i] = p.metallic;
                c.roughness[i] = p.roughness;
                c.ao[i] = p.ao;
                for (int k = 0; k < 4; ++k) c.tangent[k][i] = p.tangent[k];
                c.normalTexel[0][i] = p.normalTexel.x;
                c.normalTexel[1][i] = p.normalTexel.y;
                c.normalScale[i] = p.normalScale;
                c.flip[i] = p.flip ? 1.0f : 0.0f;
                c.normalMapped[i] = p.normalMapped ? 1.0f : 0.0f;
            }
            if (c.count == 0) continue;
            detail::padChunk(c);
            detail::forwardViewVectors(params, iblLanes ? &*iblLanes : nullptr, c);
            detail::forwardShadeChunk(params, c);
            for (int i = 0; i < c.count; ++i) {
                const int px = c.x[i];
                out.hdrColor(px, y) = {raster::Half{c.color[0][i]}, raster::Half{c.color[1][i]}, raster::Half{c.color[2][i]}, one};
                out.sssAccum(px, y) = c.skin[i] ? raster::Rgb16f{raster::Half{c.diffuse[0][i]}, raster::Half{c.diffuse[1][i]},
                                                                 raster::Half{c.diffuse[2][i]}}
                                                : clear.noSss;
                out.skinMask(px, y) = c.skin[i] ? 1 : 0;
                out.viewDepth(px, y) = c.viewDepth[i];
            }
        }
    });
}

}  // namespace ohref::shading
