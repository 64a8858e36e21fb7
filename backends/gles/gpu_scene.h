// backends/gles/gpu_scene.h: the job's scene on the GPU, and its skinning by transform feedback.
//
// One GpuDraw per DrawData (draw_data.h: built on the CPU, the same data the WebGL export writes),
// in ohref's draw order, so triangle t of draw d is the source triangle firstTriangle + t of
// raster/draw.h. Each draw holds its bind-pose vertices (position,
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
// else RGBA16F; the GPU then filters the very texels ohref filters (docs/gles.md). A texture
// that came from a BC7/BC5 KTX2 (ref::Texture::compressed) is uploaded as its blocks instead,
// level by level (glCompressedTexSubImage2D, GL_EXT_texture_compression_bptc / _rgtc), so the
// GPU decodes and filters them itself; without the extension its decoded float levels go up,
// with one note on stderr.
#pragma once

#include "backends/gles/draw_data.h"
#include "backends/gles/gl_util.h"
#include "ref/pose/cpu_phase.h"
#include "ref/scene/job.h"
#include "ref/scene/scene.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace ohref::gles {

// A draw's data (draw_data.h) and its GL objects. The CPU arrays are released after upload.
struct GpuDraw : DrawData {
    std::array<GLuint, kSlotCount> slotTexture{}, slotSampler{};  // 0: empty slot
    Buffer bindPose, posed, uvBuffer, indexBuffer;
    VertexArray skinVao, drawVao;
    Texture paletteTexture, morphTexture;
    Texture cornerTexture;  // flat: the bind positions, joints and weights the shader poses corners from
};

class GpuScene {
  public:
    // engineTextures: upload material textures as the engine does (SRGB8_ALPHA8 / RGBA8 with
    // glGenerateMipmap) instead of ohref's float mip chains; a diagnostic (docs/gles.md).
    // `scenes`: one per character of the job, in order (ref::loadJobScenes).
    GpuScene(std::span<const ref::Scene> scenes, const ref::CpuPhase& cpu, const ref::Job& job, bool deindexed,
             bool engineTextures = false);
    ~GpuScene();
    GpuScene(const GpuScene&) = delete;
    GpuScene& operator=(const GpuScene&) = delete;

    // docs/pipeline.md §5.2 on the GPU: every draw's posed buffer, by transform feedback.
    void skin();

    std::vector<GpuDraw>& draws() { return draws_; }
    std::uint32_t triangleCount() const { return triangleCount_; }
    // Material textures uploaded as BC7/BC5 blocks (the rest went up as float levels).
    int compressedUploads() const { return compressedUploads_; }

  private:
    void uploadMaterial(GpuDraw& d);
    void uploadVertices(GpuDraw& d);

    std::span<const ref::Scene> scenes_;
    std::vector<std::size_t> textureBase_;  // per character: where its textures start in textures_
    bool engineTextures_ = false;
    bool floatLinear_ = false;  // OES_texture_float_linear: RGBA32F material textures can be filtered
    bool bptc_ = false, rgtc_ = false;  // GL_EXT_texture_compression_bptc / _rgtc
    bool notedFallback_ = false;        // the "no compressed upload" note was printed
    int compressedUploads_ = 0;
    std::vector<GpuDraw> draws_;
    std::vector<Texture> textures_;  // per (character, scene texture, sRGB), or empty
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
