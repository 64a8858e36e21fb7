// backends/gles/gpu_scene.h: the job's scene on the GPU, and its skinning by transform feedback.
//
// One GpuDraw per primitive of every mesh the CPU phase did not cull, in ohref's draw order
// (ref/frame/frame.cpp: node order, then primitive order), so triangle t of draw d is the source
// triangle firstTriangle + t of raster/draw.h. Each draw holds its bind-pose vertices (position,
// normal, tangent, JOINTS_0, WEIGHTS_0, vertex index), its joint palette and normal matrices
// (the PoseFrame's, ref::normalMatrices; an unskinned mesh gets its node's world matrix as joint 0
// with weight 1 and is morphed before it, as ohref does), its morph deltas, and the posed buffer
// that skin() fills by transform feedback: the input of every later pass, never read back. A
// flat-normal primitive also holds its corners (bind position, joints, weights per vertex), from
// which every vertex poses its triangle to take the posed face normal (backends/shaders/skin.vert).
//
// Indexed (the frame) or de-indexed (--mode ids: three vertices per triangle, so a flat varying
// from gl_VertexID / 3 names the triangle, WebGL 2 having no gl_PrimitiveID). Material textures
// are ohref's own decoded, mipmapped levels (shading::makeTexture: sRGB decoded per texel, box
// mips in linear space), uploaded as RGBA32F where OES_texture_float_linear allows filtering them,
// else RGBA16F; the GPU then filters the very texels ohref filters (docs/gles.md).
#pragma once

#include "backends/gles/gl_util.h"
#include "ref/pose/cpu_phase.h"
#include "ref/scene/job.h"
#include "ref/scene/scene.h"

#include <array>
#include <cstdint>
#include <vector>

namespace ohref::gles {

// One texture slot of a draw's material.
struct GpuTextureSlot {
    GLuint texture = 0;  // 0: empty slot
    GLuint sampler = 0;
    int texCoord = 0;
    glm::vec4 transform{0.0f, 0.0f, 1.0f, 0.0f};  // offset.xy, cos, sin (KHR_texture_transform)
    glm::vec2 transformScale{1.0f};
};

enum TextureSlot { kBaseColor, kMetallicRoughness, kNormal, kOcclusion, kEmissive, kSlotCount };

struct GpuDraw {
    int posedMesh = -1, primitive = -1;
    std::uint32_t firstTriangle = 0;  // raster/draw.h's drawBase
    GLsizei triangles = 0;
    GLsizei vertices = 0;  // of the skinned stream
    int primitiveVertices = 0;  // of the primitive (the morph texture's stride)
    bool indexed = true;
    bool doubleSided = false, alphaMask = false, sss = false, background = false;
    float alphaCutoff = 0.5f;
    const ref::Material* material = nullptr;  // null: glTF's default material
    std::array<GpuTextureSlot, kSlotCount> slots;

    Buffer bindPose, posed, uvs, indices;
    VertexArray skinVao, drawVao;
    Texture palette, morphs;
    Texture corners;    // flat: the bind positions, joints and weights the shader poses corners from
    bool flat = false;  // ref::Primitive::flatNormals: the posed normal is the posed triangle's
    int morphCount = 0;
    std::array<float, 52> morphWeights{};
    std::array<int, 52> morphTargets{}, morphChannels{};
    bool morphFirst = false;
};

class GpuScene {
  public:
    // engineTextures: upload material textures as the engine does (SRGB8_ALPHA8 / RGBA8 with
    // glGenerateMipmap) instead of ohref's float mip chains; a diagnostic (docs/gles.md).
    GpuScene(const ref::Scene& scene, const ref::CpuPhase& cpu, const ref::Job& job, bool deindexed,
             bool engineTextures = false);
    ~GpuScene();
    GpuScene(const GpuScene&) = delete;
    GpuScene& operator=(const GpuScene&) = delete;

    // docs/pipeline.md §5.2 on the GPU: every draw's posed buffer, by transform feedback.
    void skin();

    std::vector<GpuDraw>& draws() { return draws_; }
    std::uint32_t triangleCount() const { return triangleCount_; }

  private:
    void setMaterial(GpuDraw& d, const ref::Material& material);
    void setPose(GpuDraw& d, const ref::CpuPhase& cpu, const ref::Job& job, const ref::PosedMesh& mesh,
                 const ref::Primitive& prim, bool skinned);
    void uploadVertices(GpuDraw& d, const ref::Primitive& prim, bool skinned);

    const ref::Scene& scene_;
    bool engineTextures_ = false;
    bool floatLinear_ = false;  // OES_texture_float_linear: RGBA32F material textures can be filtered
    std::vector<GpuDraw> draws_;
    std::vector<Texture> textures_;  // per (scene texture, sRGB), or empty
    std::vector<GLuint> samplers_;
    Program skinProgram_;
    TransformFeedback feedback_;
    RenderTarget dummy_;  // a complete framebuffer to bind while transform feedback runs
    std::uint32_t triangleCount_ = 0;
};

// Binds the draw's material textures and factors to `program` (units 4…8, samplers named
// u_baseColorTexture, ...), as the ids and forward shaders declare them.
void bindMaterial(const Program& program, const GpuDraw& draw);

}  // namespace ohref::gles
