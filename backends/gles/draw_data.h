// backends/gles/draw_data.h: what the GPU ports draw, built on the CPU with no GL call.
//
// One DrawData per primitive of every mesh the CPU phase did not cull, in ohref's draw order
// (ref/frame/frame.cpp: node order, then primitive order), so triangle t of draw d is the source
// triangle firstTriangle + t of raster/draw.h. It holds the arrays the GPU uploads as they are:
// the bind-pose vertex stream (BindVertex), the UVs, the indices, the joint palette with its
// normal matrices, the morph deltas and the flat-normal corners as RGBA32F texel arrays (the
// layouts backends/shaders/skin.vert reads), and the material's factors and texture slots.
// ohref-gles uploads it (gpu_scene.h); the WebGL export writes it to files (webgl_export.h), so
// both ports draw the very same data.
#pragma once

#include "ref/pose/cpu_phase.h"
#include "ref/scene/job.h"
#include "ref/scene/scene.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace ohref::gles {

constexpr int kMorphTextureWidth = 2048;  // skin.vert's kMorphWidth; ES 3.0's minimum max size
constexpr int kPaletteTexels = 7;         // 4 columns of J, 3 of its normal matrix

// One vertex of the skinned stream; attributes 0…5 of skin.vert.
struct BindVertex {
    float position[3], normal[3], tangent[4];
    std::uint32_t joints[4];
    float weights[4];
    std::int32_t vertex;
};
static_assert(sizeof(BindVertex) == 76);

// An RGBA32F texture's texels, row-major, width × height × 4 floats.
struct TexelData {
    int width = 0, height = 0;
    std::vector<float> rgba;
};

enum TextureSlot { kBaseColor, kMetallicRoughness, kNormal, kOcclusion, kEmissive, kSlotCount };

struct SlotData {
    int texture = -1;  // scene texture, -1: empty slot
    bool srgb = false;  // base colour and emissive decode sRGB
    ref::Sampler sampler;
    int texCoord = 0;
    glm::vec4 transform{0.0f, 0.0f, 1.0f, 0.0f};  // offset.xy, cos, sin (KHR_texture_transform)
    glm::vec2 transformScale{1.0f};
};

struct DrawData {
    int posedMesh = -1, primitive = -1;
    int character = 0;  // the job's character (ref::PosedMesh::character): slots' textures are its scene's
    std::uint32_t firstTriangle = 0;  // raster/draw.h's drawBase
    int triangles = 0;
    int vertices = 0;           // of the skinned stream
    int primitiveVertices = 0;  // of the primitive (the morph texture's stride)
    bool indexed = true;
    bool doubleSided = false, alphaMask = false, sss = false, background = false;
    float alphaCutoff = 0.5f;
    const ref::Material* material = nullptr;  // null: glTF's default material
    std::array<SlotData, kSlotCount> slots;

    std::vector<BindVertex> bind;
    std::vector<float> uvs;  // uv0.xy, uv1.xy per stream vertex
    std::vector<std::uint32_t> indices;  // indexed draws
    TexelData palette, morphs, corners;  // corners: flat only
    bool flat = false;
    int morphCount = 0;
    std::array<float, 52> morphWeights{};
    std::array<int, 52> morphTargets{}, morphChannels{};
    bool morphFirst = false;
};

// Every draw of the frame; `deindexed` gives one stream vertex per triangle corner (--mode ids).
// `scenes` holds one scene per character of the job, in order (ref::loadJobScenes); each draw
// takes its palette and morph weights from its character's pose (cpu.poses, already placed by
// the character's transform). Throws InputError when a primitive has more than 52 active morph targets.
std::vector<DrawData> buildDraws(std::span<const ref::Scene> scenes, const ref::CpuPhase& cpu, const ref::Job& job, bool deindexed);

// The material's factors as the shaders' uniforms take them (glTF's default material for none).
struct MaterialFactors {
    glm::vec4 baseColor{1.0f};
    float metallic = 1.0f, roughness = 1.0f;
    glm::vec3 emissive{0.0f};  // factor × strength
    float normalScale = 1.0f, occlusionStrength = 1.0f;
};
MaterialFactors materialFactors(const DrawData& draw);

// The frame's uniforms that the CPU computes, shared by both ports.
struct LightUniforms {
    std::array<float, 9> toLight, radiance;  // key, fill, rim
};
LightUniforms lightUniforms(const ref::Job& job);
// post/dof.cpp unitSpiral: radius, cos θ, sin θ per tap.
std::vector<float> dofSpiral();
// docs/algorithms.md §1.2: FXAA's step sizes, preset 29 (12 steps) at high, 15 (8 steps) else.
const std::array<float, 12>& fxaaSteps(bool high);

}  // namespace ohref::gles
