#include "backends/gles/gpu_scene.h"

#include "backends/gles/shaders.h"
#include "ref/io/error.h"
#include "ref/pose/pose.h"
#include "ref/pose/skinning.h"
#include "ref/scene/texture_file.h"
#include "shading/texture.h"

#include <GLES2/gl2ext.h>
#include <glm/gtc/type_ptr.hpp>

#include <cstdio>
#include <cstring>

namespace ohref::gles {

namespace {

struct PosedVertex {  // the transform feedback's interleaved record
    float position[3], normal[3], tangent[4];
};

bool hasExtension(const char* name) {
    GLint n = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint i = 0; i < n; ++i)
        if (std::strcmp(reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i))), name) == 0) return true;
    return false;
}

// An RGBA32F data texture (texelFetch only), within GL_MAX_TEXTURE_SIZE.
Texture uploadFloatTexture(const TexelData& data, const char* what) {
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    if (data.height > maxSize || data.width > maxSize)
        throw GlError(std::string(what) + " need a " + std::to_string(data.width) + "x" + std::to_string(data.height) +
                      " texture, over GL_MAX_TEXTURE_SIZE " + std::to_string(maxSize));
    Texture t = makeTexture();
    glBindTexture(GL_TEXTURE_2D, t.id());
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, data.width, data.height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, data.width, data.height, GL_RGBA, GL_FLOAT, data.rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    checkGl("uploading a data texture");
    return t;
}

// ohref's decoded mip chain (ref::referenceLevels) as a GL texture: RGBA32F when float textures
// can be filtered (OES_texture_float_linear), else RGBA16F.
Texture materialTexture(const ref::Texture& texture, bool srgb, bool floatLinear) {
    const shading::Texture2D tex = ref::referenceLevels(texture, srgb);
    Texture t = makeTexture();
    glBindTexture(GL_TEXTURE_2D, t.id());
    glTexStorage2D(GL_TEXTURE_2D, static_cast<GLsizei>(tex.levels.size()), floatLinear ? GL_RGBA32F : GL_RGBA16F,
                   tex.levels[0].width, tex.levels[0].height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    for (std::size_t l = 0; l < tex.levels.size(); ++l) {
        // glTF's UV (0, 0) is the image's top-left and ohref reads row floor(v·H) from the top:
        // uploading row 0 first makes GL's t = v, the same texel.
        const raster::Image<raster::Rgba32f>& level = tex.levels[l];
        glTexSubImage2D(GL_TEXTURE_2D, static_cast<GLint>(l), 0, 0, level.width, level.height, GL_RGBA, GL_FLOAT,
                        level.pixels.data());
    }
    checkGl("uploading a material texture");
    return t;
}

// A BC7/BC5 KTX2's blocks as they are, every stored level (immutable storage of that many
// levels: a file of fewer levels than its chain samples as ohref's clamp to the last one).
// Rows go up as the file stores them, block row 0 first: the image's top, as with the float
// levels above.
Texture compressedTexture(const ref::Ktx2Texture& file) {
    const GLenum format = file.format == ref::Ktx2Format::Bc7Srgb    ? GL_COMPRESSED_SRGB_ALPHA_BPTC_UNORM_EXT
                          : file.format == ref::Ktx2Format::Bc7Unorm ? GL_COMPRESSED_RGBA_BPTC_UNORM_EXT
                                                                     : GL_COMPRESSED_RED_GREEN_RGTC2_EXT;
    Texture t = makeTexture();
    glBindTexture(GL_TEXTURE_2D, t.id());
    glTexStorage2D(GL_TEXTURE_2D, static_cast<GLsizei>(file.levels.size()), format, file.levels[0].width,
                   file.levels[0].height);
    for (std::size_t l = 0; l < file.levels.size(); ++l) {
        const ref::Ktx2Level& level = file.levels[l];
        glCompressedTexSubImage2D(GL_TEXTURE_2D, static_cast<GLint>(l), 0, 0, level.width, level.height, format,
                                  static_cast<GLsizei>(level.blocks.size()), level.blocks.data());
    }
    checkGl(file.format == ref::Ktx2Format::Bc5Unorm ? "uploading a compressed material texture (BC5)"
                                                      : "uploading a compressed material texture (BC7)");
    return t;
}

// The engine's way (--engine-textures, a diagnostic): the RGBA8 image as SRGB8_ALPHA8 (colour
// slots) or RGBA8, its mips by glGenerateMipmap: the GPU decodes and filters 8-bit texels.
Texture engineTexture(const raster::Image<raster::Rgba8>& image, bool srgb) {
    Texture t = makeTexture();
    glBindTexture(GL_TEXTURE_2D, t.id());
    int levels = 1;
    while ((std::max(image.width, image.height) >> levels) > 0) ++levels;
    glTexStorage2D(GL_TEXTURE_2D, levels, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, image.width, image.height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE, image.pixels.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    checkGl("uploading a material texture (engine's way)");
    return t;
}

GLuint makeSampler(const ref::Sampler& s) {
    GLuint id = 0;
    glGenSamplers(1, &id);
    // ohref's Wrap and Filter enums are the GL values, as glTF stores them.
    glSamplerParameteri(id, GL_TEXTURE_WRAP_S, static_cast<GLint>(s.wrapS));
    glSamplerParameteri(id, GL_TEXTURE_WRAP_T, static_cast<GLint>(s.wrapT));
    glSamplerParameteri(id, GL_TEXTURE_MAG_FILTER, static_cast<GLint>(s.magFilter));
    glSamplerParameteri(id, GL_TEXTURE_MIN_FILTER, static_cast<GLint>(s.minFilter));
    return id;
}

void setAttribute(GLuint index, GLint size, GLsizei stride, std::size_t offset) {
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offset));
}

}  // namespace

GpuScene::GpuScene(std::span<const ref::Scene> scenes, const ref::CpuPhase& cpu, const ref::Job& job, bool deindexed,
                   bool engineTextures)
    : scenes_(scenes),
      engineTextures_(engineTextures),
      floatLinear_(hasExtension("GL_OES_texture_float_linear")),
      bptc_(hasExtension("GL_EXT_texture_compression_bptc")),
      rgtc_(hasExtension("GL_EXT_texture_compression_rgtc")) {
    skinProgram_ = Program("skin", shaders::kSkinVertex, shaders::kSkinFragment, {"v_position", "v_normal", "v_tangent"});
    GLuint tf = 0;
    glGenTransformFeedbacks(1, &tf);
    feedback_ = TransformFeedback(tf);
    std::size_t textures = 0;
    for (const ref::Scene& scene : scenes) {
        textureBase_.push_back(textures);
        textures += scene.textures.size() * 2;
    }
    textures_.resize(textures);
    for (DrawData& data : buildDraws(scenes, cpu, job, deindexed)) {
        GpuDraw d;
        static_cast<DrawData&>(d) = std::move(data);
        uploadMaterial(d);
        d.paletteTexture = uploadFloatTexture(d.palette, "the joint palette");
        d.morphTexture = uploadFloatTexture(d.morphs, "the morph deltas");
        if (d.flat) d.cornerTexture = uploadFloatTexture(d.corners, "the flat-normal corners");
        uploadVertices(d);
        checkGl("uploading a draw");
        triangleCount_ += static_cast<std::uint32_t>(d.triangles);
        // The CPU arrays are on the GPU now.
        d.bind = {};
        d.uvs = {};
        d.indices = {};
        d.palette = {};
        d.morphs = {};
        d.corners = {};
        draws_.push_back(std::move(d));
    }
}

// The material's textures (each uploaded once) and samplers.
void GpuScene::uploadMaterial(GpuDraw& d) {
    for (int s = 0; s < kSlotCount; ++s) {
        const SlotData& slot = d.slots[s];
        if (slot.texture < 0) continue;
        const std::size_t character = static_cast<std::size_t>(d.character);
        Texture& t = textures_[textureBase_[character] + static_cast<std::size_t>(slot.texture) * 2 + (slot.srgb ? 1 : 0)];
        const ref::Texture& texture = scenes_[character].textures[slot.texture];
        ref::requireDecoded(texture);
        if (!t.id()) {
            const ref::Ktx2Texture* blocks = engineTextures_ ? nullptr : texture.compressed.get();
            const bool supported = blocks && (blocks->format == ref::Ktx2Format::Bc5Unorm ? rgtc_ : bptc_);
            if (blocks && !supported && !notedFallback_) {
                std::fprintf(stderr, "ohref-gles: note: %s has no %s: KTX2 textures go up as ohref's decoded float levels\n",
                             reinterpret_cast<const char*>(glGetString(GL_RENDERER)),
                             blocks->format == ref::Ktx2Format::Bc5Unorm ? "GL_EXT_texture_compression_rgtc"
                                                                         : "GL_EXT_texture_compression_bptc");
                notedFallback_ = true;
            }
            t = engineTextures_ ? engineTexture(texture.image, slot.srgb)
                : supported     ? compressedTexture(*blocks)
                                : materialTexture(texture, slot.srgb, floatLinear_);
            if (!engineTextures_ && supported) ++compressedUploads_;
        }
        d.slotTexture[s] = t.id();
        d.slotSampler[s] = makeSampler(slot.sampler);
        samplers_.push_back(d.slotSampler[s]);
    }
}

// The skinned stream, the posed buffer transform feedback writes, the UVs, and the two VAOs.
void GpuScene::uploadVertices(GpuDraw& d) {
    const std::vector<BindVertex>& bind = d.bind;
    const std::vector<float>& uvs = d.uvs;
    d.bindPose = makeBuffer();
    glBindBuffer(GL_ARRAY_BUFFER, d.bindPose.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bind.size() * sizeof(BindVertex)), bind.data(), GL_STATIC_DRAW);
    d.skinVao = makeVertexArray();
    glBindVertexArray(d.skinVao.id());
    constexpr GLsizei bs = sizeof(BindVertex);
    setAttribute(0, 3, bs, offsetof(BindVertex, position));
    setAttribute(1, 3, bs, offsetof(BindVertex, normal));
    setAttribute(2, 4, bs, offsetof(BindVertex, tangent));
    glEnableVertexAttribArray(3);
    glVertexAttribIPointer(3, 4, GL_UNSIGNED_INT, bs, reinterpret_cast<const void*>(offsetof(BindVertex, joints)));
    setAttribute(4, 4, bs, offsetof(BindVertex, weights));
    glEnableVertexAttribArray(5);
    glVertexAttribIPointer(5, 1, GL_INT, bs, reinterpret_cast<const void*>(offsetof(BindVertex, vertex)));

    d.posed = makeBuffer();
    glBindBuffer(GL_ARRAY_BUFFER, d.posed.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bind.size() * sizeof(PosedVertex)), nullptr, GL_DYNAMIC_COPY);
    d.uvBuffer = makeBuffer();
    glBindBuffer(GL_ARRAY_BUFFER, d.uvBuffer.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(uvs.size() * sizeof(float)), uvs.data(), GL_STATIC_DRAW);

    d.drawVao = makeVertexArray();
    glBindVertexArray(d.drawVao.id());
    glBindBuffer(GL_ARRAY_BUFFER, d.posed.id());
    constexpr GLsizei ps = sizeof(PosedVertex);
    setAttribute(0, 3, ps, offsetof(PosedVertex, position));
    setAttribute(1, 3, ps, offsetof(PosedVertex, normal));
    setAttribute(2, 4, ps, offsetof(PosedVertex, tangent));
    glBindBuffer(GL_ARRAY_BUFFER, d.uvBuffer.id());
    setAttribute(3, 2, 16, 0);
    setAttribute(4, 2, 16, 8);
    if (d.indexed) {
        d.indexBuffer = makeBuffer();
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, d.indexBuffer.id());
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(d.indices.size() * sizeof(std::uint32_t)),
                     d.indices.data(), GL_STATIC_DRAW);
    }
    glBindVertexArray(0);
}

GpuScene::~GpuScene() {
    for (GLuint s : samplers_) glDeleteSamplers(1, &s);
}

void GpuScene::skin() {
    skinProgram_.use();
    // Nothing is rasterized, but a surfaceless context has no complete default framebuffer to draw with.
    if (!dummy_.fbo.id()) dummy_ = makeTarget(1, 1, TargetFormat::Rgba8);
    bindTarget(dummy_);
    glEnable(GL_RASTERIZER_DISCARD);
    glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, feedback_.id());
    for (GpuDraw& d : draws_) {
        skinProgram_.bindTexture("u_palette", 0, GL_TEXTURE_2D, d.paletteTexture.id());
        skinProgram_.bindTexture("u_morphs", 1, GL_TEXTURE_2D, d.morphTexture.id());
        skinProgram_.set("u_morphCount", d.morphCount);
        glUniform1fv(skinProgram_.uniform("u_morphWeights"), 52, d.morphWeights.data());
        glUniform1iv(skinProgram_.uniform("u_morphTargets"), 52, d.morphTargets.data());
        glUniform1iv(skinProgram_.uniform("u_morphChannels"), 52, d.morphChannels.data());
        skinProgram_.set("u_vertexCount", d.primitiveVertices);
        skinProgram_.set("u_morphFirst", d.morphFirst ? 1 : 0);
        skinProgram_.bindTexture("u_corners", 2, GL_TEXTURE_2D, d.cornerTexture.id());  // 0 unless flat: never read
        skinProgram_.set("u_flat", d.flat ? 1 : 0);
        glBindVertexArray(d.skinVao.id());
        glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, d.posed.id());
        glBeginTransformFeedback(GL_POINTS);
        glDrawArrays(GL_POINTS, 0, d.vertices);
        glEndTransformFeedback();
        glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    }
    glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, 0);
    glDisable(GL_RASTERIZER_DISCARD);
    glBindVertexArray(0);
    checkGl("skinning by transform feedback");
}

}  // namespace ohref::gles

namespace ohref::gles {

void bindMaterial(const Program& program, const GpuDraw& draw) {
    const MaterialFactors m = materialFactors(draw);
    program.set("u_baseColorFactor", m.baseColor);
    program.set("u_metallic", m.metallic);
    program.set("u_roughness", m.roughness);
    program.set("u_emissive", m.emissive);
    program.set("u_normalScale", m.normalScale);
    program.set("u_occlusionStrength", m.occlusionStrength);
    program.set("u_alphaMask", draw.alphaMask ? 1 : 0);
    program.set("u_alphaCutoff", draw.alphaCutoff);
    program.set("u_sss", draw.sss ? 1 : 0);
    program.set("u_doubleSided", draw.doubleSided ? 1 : 0);
    program.set("u_background", draw.background ? 1 : 0);
    static const char* const kSamplers[kSlotCount] = {"u_baseColorTexture", "u_metallicRoughnessTexture", "u_normalTexture",
                                                      "u_occlusionTexture", "u_emissiveTexture"};
    GLint has[kSlotCount], texCoord[kSlotCount];
    float transform[kSlotCount * 4], scale[kSlotCount * 2];
    for (int s = 0; s < kSlotCount; ++s) {
        const SlotData& slot = draw.slots[s];
        has[s] = draw.slotTexture[s] ? 1 : 0;
        texCoord[s] = slot.texCoord;
        for (int c = 0; c < 4; ++c) transform[s * 4 + c] = slot.transform[c];
        scale[s * 2] = slot.transformScale.x;
        scale[s * 2 + 1] = slot.transformScale.y;
        const GLenum unit = static_cast<GLenum>(4 + s);
        glActiveTexture(GL_TEXTURE0 + unit);
        glBindTexture(GL_TEXTURE_2D, draw.slotTexture[s]);
        glBindSampler(unit, draw.slotSampler[s]);
        glUniform1i(program.uniform(kSamplers[s]), static_cast<GLint>(unit));
    }
    glUniform1iv(program.uniform("u_hasTexture"), kSlotCount, has);
    glUniform1iv(program.uniform("u_texCoord"), kSlotCount, texCoord);
    glUniform4fv(program.uniform("u_texTransform"), kSlotCount, transform);
    glUniform2fv(program.uniform("u_texScale"), kSlotCount, scale);
}

}  // namespace ohref::gles
