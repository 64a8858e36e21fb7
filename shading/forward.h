// shading/forward.h: the forward PBR pass, PIPELINE.md step 4, shaded from the visibility buffer.
//
// The rasterizer (raster/rasterizer.h) leaves, per pixel, the nearest triangle under GL_LESS; this
// pass shades each covered pixel once from that triangle, exactly what a forward renderer with a
// depth test leaves for opaque geometry. Per pixel: perspective-correct interpolation of the
// source triangle's world position, normal and UV (raster/setup.h), the normal flipped on the back
// face of a double-sided material (glTF), then Cook-Torrance for the key, fill and rim lights
// (shading/brdf.h) and the emissive term. Writes HDR_COLOR (RGBA16F, alpha 1 where covered,
// the clear colour elsewhere) and, for skin materials, SSS_ACCUM (RGB16F): the pixel's total
// diffuse radiance (0 elsewhere).
//
// Issue 3 scope, said plainly: material factors only. Textures, the shadow term, IBL and baked
// occlusion arrive with issue 4 and slot into shadePixel().
#pragma once

#include "raster/draw.h"
#include "raster/formats.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "shading/lights.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <span>

namespace ohref::shading {

// What the forward pass needs of a glTF material (linear factors).
struct SurfaceMaterial {
    glm::vec3 baseColor{1.0f};
    float metallic = 1.0f;
    float roughness = 1.0f;
    glm::vec3 emissive{0.0f};  // emissiveFactor × emissiveStrength
    bool sss = false;
    bool doubleSided = false;
};

// One draw's vertex data, world space, aligned with raster::DrawCall of the same index.
struct ForwardDraw {
    std::span<const glm::vec3> positions;
    std::span<const glm::vec3> normals;
    std::span<const glm::vec2> uv0;
    std::span<const std::uint32_t> indices;
    SurfaceMaterial material;
};

struct ForwardParams {
    glm::vec3 cameraPosWorld{0.0f};
    std::array<DirectionalLight, 3> lights;  // key, fill, rim
    glm::vec4 clearColor{0.0f};              // linear RGBA
};

void forwardPass(const ForwardParams& params, std::span<const ForwardDraw> draws, const raster::AssembledDraws& assembled,
                 const raster::VisibilityBuffer& visibility, raster::ImageView<raster::Rgba16f> hdrColor,
                 raster::ImageView<raster::Rgb16f> sssAccum);

}  // namespace ohref::shading
