// shading/forward.h: the forward PBR pass, docs/pipeline.md §5.4, shaded from the visibility buffer.
//
// The rasterizer (raster/rasterizer.h) leaves, per pixel, the nearest triangle under GL_LESS (after
// the alpha test of MASK materials, alphaCovered() below); this pass shades each covered pixel
// once from that triangle, which is what a forward renderer with a depth test leaves for opaque
// geometry. Per pixel, in the shader's order:
//   - perspective-correct world position, normal, tangent and UVs of the source triangle, with
//     fine quad derivatives of the UVs for the texture LOD (raster/quad.h);
//   - material inputs (glTF metallic-roughness): base colour (sRGB texture × factor), ORM
//     (R occlusion with its strength, G roughness, B metallic, × factors), tangent-space normal map
//     (R and G, z = sqrt(max(0, 1 − x² − y²)), x and y scaled by normalTexture.scale), emissive
//     (sRGB texture × factor × strength); KHR_texture_transform per texture; the normal reversed
//     on the back face of a double-sided material;
//   - Cook-Torrance for the key, fill and rim lights (shading/brdf.h), the key light scaled by
//     1 − the PCF shadow term (shading/shadow.h, bias from the interpolated vertex normal);
//   - split-sum IBL (shading/ibl.h): diffuse from the irradiance cube, specular from the
//     prefiltered cube and the BRDF LUT;
//   - baked occlusion multiplies every diffuse term (direct and IBL), emissive is added last.
// Writes HDR_COLOR (RGBA16F: alpha 1 where covered, the clear colour elsewhere), SSS_ACCUM
// (RGB16F: the total diffuse radiance of skin pixels, 0 elsewhere), the skin mask (1 on skin
// pixels) and the linear view depth (metres along the view axis; 0 where nothing is drawn) that
// the SSS blur reads. Does not blend: BLEND materials are drawn as MASK (the frame warns).
#pragma once

#include "raster/draw.h"
#include "raster/formats.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "shading/ibl.h"
#include "shading/lights.h"
#include "shading/shadow.h"
#include "shading/texture.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <span>

namespace ohref::shading {

// One texture slot of a material, resolved to a mipmapped texture.
struct TextureBinding {
    const Texture2D* texture = nullptr;  // null: the slot is empty
    SamplerState sampler;
    int texCoord = 0;  // 0 or 1
    bool hasTransform = false;
    TextureTransform transform;
};

// What the forward pass needs of a glTF material (linear factors).
struct SurfaceMaterial {
    glm::vec4 baseColorFactor{1.0f};
    float metallic = 1.0f;
    float roughness = 1.0f;
    glm::vec3 emissive{0.0f};  // emissiveFactor × emissiveStrength
    float normalScale = 1.0f;
    float occlusionStrength = 1.0f;
    TextureBinding baseColorTexture;          // sRGB
    TextureBinding metallicRoughnessTexture;  // linear
    TextureBinding normalTexture;             // linear
    TextureBinding occlusionTexture;          // linear
    TextureBinding emissiveTexture;           // sRGB
    bool alphaMask = false;
    float alphaCutoff = 0.5f;
    bool sss = false;
    bool doubleSided = false;
};

// One draw's vertex data, world space, aligned with raster::DrawCall of the same index.
struct ForwardDraw {
    std::span<const glm::vec3> positions;
    std::span<const glm::vec3> normals;
    std::span<const glm::vec4> tangents;  // may be empty: then no normal mapping
    std::span<const glm::vec2> uv0;
    std::span<const glm::vec2> uv1;       // may be empty: TEXCOORD_1 reads as TEXCOORD_0
    std::span<const std::uint32_t> indices;
    SurfaceMaterial material;
};

struct ForwardParams {
    glm::vec3 cameraPosWorld{0.0f};
    glm::mat4 view{1.0f};                    // for the linear view depth
    std::array<DirectionalLight, 3> lights;  // key, fill, rim
    glm::vec4 clearColor{0.0f};              // linear RGBA
    const ShadowMap* shadowMap = nullptr;    // null: the key light is unshadowed
    ShadowParams shadow;
    const IblMaps* ibl = nullptr;            // null: no image-based light
};

struct ForwardOutputs {
    raster::ImageView<raster::Rgba16f> hdrColor;
    raster::ImageView<raster::Rgb16f> sssAccum;
    raster::ImageView<std::uint8_t> skinMask;
    raster::ImageView<float> viewDepth;
};

// The rasterizer's discard for MASK materials: base colour alpha (factor × texture, sampled with
// the pixel's quad derivatives) < alphaCutoff discards. `context` is a ForwardCoverage.
struct ForwardCoverage {
    std::span<const ForwardDraw> draws;
    const raster::AssembledDraws* assembled = nullptr;
    int height = 0;
};
bool alphaCovered(const void* context, std::uint32_t triangle, int x, int y);

// Shades every pixel of `visibility`: batches of a row's covered pixels, with the lighting
// arithmetic as vectors (shading/forward_chunk.h). The same bits as forwardPassReference on every
// Highway target.
void forwardPass(const ForwardParams& params, std::span<const ForwardDraw> draws, const raster::AssembledDraws& assembled,
                 const raster::VisibilityBuffer& visibility, const ForwardOutputs& out);

// The scalar form, pixel by pixel in the order above: what the vector form is tested against.
void forwardPassReference(const ForwardParams& params, std::span<const ForwardDraw> draws,
                          const raster::AssembledDraws& assembled, const raster::VisibilityBuffer& visibility,
                          const ForwardOutputs& out);

}  // namespace ohref::shading
