#include "backends/gles/gpu_scene.h"

#include "backends/gles/shaders.h"
#include "ref/io/error.h"
#include "ref/pose/pose.h"
#include "ref/pose/skinning.h"
#include "shading/texture.h"

#include <glm/gtc/type_ptr.hpp>

#include <cstring>

namespace ohref::gles {

namespace {

constexpr int kMorphTextureWidth = 2048;  // the shader's kMorphWidth; ES 3.0's minimum max size
constexpr int kPaletteTexels = 7;         // 4 columns of J, 3 of its normal matrix

struct BindVertex {
    float position[3], normal[3], tangent[4];
    std::uint32_t joints[4];
    float weights[4];
    std::int32_t vertex;
};
static_assert(sizeof(BindVertex) == 76);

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

Texture uploadFloatTexture(int width, int height, const std::vector<float>& rgba) {
    Texture t = makeTexture();
    glBindTexture(GL_TEXTURE_2D, t.id());
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, width, height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RGBA, GL_FLOAT, rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    checkGl("uploading a data texture");
    return t;
}

// The draw's joint matrices and normal matrices as 7 texels per joint.
Texture paletteTexture(const std::vector<glm::mat4>& joints) {
    const std::vector<glm::mat3> normals = ref::normalMatrices(joints);
    std::vector<float> texels;
    for (std::size_t j = 0; j < joints.size(); ++j) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) texels.push_back(joints[j][c][r]);
        for (int c = 0; c < 3; ++c) {
            for (int r = 0; r < 3; ++r) texels.push_back(normals[j][c][r]);
            texels.push_back(0.0f);
        }
    }
    return uploadFloatTexture(kPaletteTexels, static_cast<int>(joints.size()), texels);
}

// Δp, Δn, Δt of each active target and vertex, 3 texels each, row-major at kMorphTextureWidth.
Texture morphTexture(const ref::Primitive& prim, const std::vector<int>& targets, std::array<int, 52>& channels) {
    const std::size_t n = prim.positions.size();
    const std::size_t texels = std::max<std::size_t>(1, targets.size() * n * 3);
    const int height = static_cast<int>((texels + kMorphTextureWidth - 1) / kMorphTextureWidth);
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    if (height > maxSize)
        throw GlError("the morph deltas need a " + std::to_string(kMorphTextureWidth) + "x" + std::to_string(height) +
                      " texture, over GL_MAX_TEXTURE_SIZE " + std::to_string(maxSize));
    std::vector<float> data(static_cast<std::size_t>(height) * kMorphTextureWidth * 4, 0.0f);
    for (std::size_t k = 0; k < targets.size(); ++k) {
        const ref::MorphTarget& t = prim.targets[targets[k]];
        channels[k] = (t.normals.empty() ? 0 : 1) | (t.tangents.empty() ? 0 : 2);
        for (std::size_t v = 0; v < n; ++v) {
            float* texel = &data[((k * n + v) * 3) * 4];
            const glm::vec3 zero(0.0f);
            const glm::vec3 d[3] = {t.positions.empty() ? zero : t.positions[v], t.normals.empty() ? zero : t.normals[v],
                                    t.tangents.empty() ? zero : t.tangents[v]};
            for (int c = 0; c < 3; ++c) std::memcpy(texel + 4 * c, glm::value_ptr(d[c]), 3 * sizeof(float));
        }
    }
    return uploadFloatTexture(kMorphTextureWidth, height, data);
}

// A flat-normal primitive's bind position, JOINTS_0 (as floats: exact below 2^24) and WEIGHTS_0,
// 3 texels per vertex, row-major at kMorphTextureWidth: the skinning shader poses each triangle's
// three corners from it (u_corners, backends/shaders/skin.vert). An unskinned primitive has joint 0, weight 1.
Texture cornerTexture(const ref::Primitive& prim, bool skinned) {
    const std::size_t n = prim.positions.size();
    const std::size_t texels = std::max<std::size_t>(1, n * 3);
    const int height = static_cast<int>((texels + kMorphTextureWidth - 1) / kMorphTextureWidth);
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    if (height > maxSize)
        throw GlError("the flat-normal corners need a " + std::to_string(kMorphTextureWidth) + "x" +
                      std::to_string(height) + " texture, over GL_MAX_TEXTURE_SIZE " + std::to_string(maxSize));
    std::vector<float> data(static_cast<std::size_t>(height) * kMorphTextureWidth * 4, 0.0f);
    for (std::size_t v = 0; v < n; ++v) {
        float* texel = &data[v * 3 * 4];
        std::memcpy(texel, glm::value_ptr(prim.positions[v]), 3 * sizeof(float));
        const glm::uvec4 j = skinned ? prim.joints[v] : glm::uvec4(0u);
        const glm::vec4 w = skinned ? prim.weights[v] : glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
        for (int c = 0; c < 4; ++c) {
            texel[4 + c] = static_cast<float>(j[c]);
            texel[8 + c] = w[c];
        }
    }
    return uploadFloatTexture(kMorphTextureWidth, height, data);
}

// ohref's decoded mip chain (shading/texture.h) as a GL texture: RGBA32F when float textures
// can be filtered (OES_texture_float_linear), else RGBA16F.
Texture materialTexture(const raster::Image<raster::Rgba8>& image, bool srgb, bool floatLinear) {
    const shading::Texture2D tex = shading::makeTexture(image, srgb);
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

GpuScene::GpuScene(const ref::Scene& scene, const ref::CpuPhase& cpu, const ref::Job& job, bool deindexed,
                   bool engineTextures)
    : scene_(scene), engineTextures_(engineTextures), floatLinear_(hasExtension("GL_OES_texture_float_linear")) {
    skinProgram_ = Program("skin", shaders::kSkinVertex, shaders::kSkinFragment, {"v_position", "v_normal", "v_tangent"});
    GLuint tf = 0;
    glGenTransformFeedbacks(1, &tf);
    feedback_ = TransformFeedback(tf);
    textures_.resize(scene.textures.size() * 2);
    // ohref's draw order (ref/frame/frame.cpp): non-culled meshes in node order, their primitives in order.
    for (std::size_t m = 0; m < cpu.posed.meshes.size(); ++m) {
        const ref::PosedMesh& mesh = cpu.posed.meshes[m];
        if (mesh.culled) continue;
        const ref::Mesh& sceneMesh = scene.meshes[mesh.mesh];
        for (std::size_t p = 0; p < sceneMesh.primitives.size(); ++p) {
            const ref::Primitive& prim = sceneMesh.primitives[p];
            GpuDraw d;
            d.posedMesh = static_cast<int>(m);
            d.primitive = static_cast<int>(p);
            d.firstTriangle = triangleCount_;
            d.triangles = static_cast<GLsizei>(prim.indices.size() / 3);
            triangleCount_ += static_cast<std::uint32_t>(d.triangles);
            d.indexed = !deindexed;
            d.background = mesh.background;
            if (prim.material >= 0) setMaterial(d, scene.materials[prim.material]);
            const ref::Node& node = scene.nodes[mesh.node];
            const std::size_t n = prim.positions.size();
            const bool skinned = node.skin >= 0 && prim.joints.size() == n && prim.weights.size() == n;
            setPose(d, cpu, job, mesh, prim, skinned);
            uploadVertices(d, prim, skinned);
            checkGl("uploading a draw");
            draws_.push_back(std::move(d));
        }
    }
}

// The material's factors and flags, and its texture slots (each texture uploaded once).
void GpuScene::setMaterial(GpuDraw& d, const ref::Material& mat) {
    d.material = &mat;
    d.doubleSided = mat.doubleSided;
    d.alphaMask = mat.alphaMode != ref::AlphaMode::Opaque;  // BLEND drawn as MASK (docs/scene.md)
    d.alphaCutoff = mat.alphaMode == ref::AlphaMode::Blend ? 0.5f : mat.alphaCutoff;
    d.sss = mat.sss;
    const ref::TextureRef* refs[kSlotCount] = {&mat.baseColorTexture, &mat.metallicRoughnessTexture, &mat.normalTexture,
                                               &mat.occlusionTexture, &mat.emissiveTexture};
    for (int s = 0; s < kSlotCount; ++s) {
        const ref::TextureRef& r = *refs[s];
        if (!r.valid()) continue;
        const bool srgb = s == kBaseColor || s == kEmissive;
        Texture& t = textures_[r.texture * 2 + (srgb ? 1 : 0)];
        const raster::Image<raster::Rgba8>& image = scene_.textures[r.texture].image;
        if (!t.id()) t = engineTextures_ ? engineTexture(image, srgb) : materialTexture(image, srgb, floatLinear_);
        GpuTextureSlot& slot = d.slots[s];
        slot.texture = t.id();
        slot.sampler = makeSampler(r.sampler);
        samplers_.push_back(slot.sampler);
        slot.texCoord = r.texCoord == 1 ? 1 : 0;
        if (r.hasTransform) {
            const shading::TextureTransform x = shading::makeTextureTransform(r.offset, r.rotation, r.transformScale);
            slot.transform = glm::vec4(x.offset, x.cosRotation, x.sinRotation);
            slot.transformScale = x.scale;
        }
    }
}

// The palette (the skin's joints, or the node's world matrix as joint 0, ref/pose/skinning.cpp) and
// the active morph targets with their weights.
void GpuScene::setPose(GpuDraw& d, const ref::CpuPhase& cpu, const ref::Job& job, const ref::PosedMesh& mesh,
                       const ref::Primitive& prim, bool skinned) {
    const ref::Node& node = scene_.nodes[mesh.node];
    std::vector<glm::mat4> palette;
    if (skinned) {
        const auto first = cpu.pose.joints.begin() + ref::paletteOffset(scene_, node.skin);
        palette.assign(first, first + static_cast<std::ptrdiff_t>(scene_.skins[node.skin].joints.size()));
    } else {
        palette.push_back(cpu.pose.nodeWorld[mesh.node]);
    }
    d.palette = paletteTexture(palette);
    d.morphFirst = !skinned || job.morphOrder == ref::MorphOrder::BeforeSkinning;
    // ohref's targets and order (ref/pose/skinning.h activeMorphs): the FACS weights, then the
    // targets with weights of their own; the shader's arrays hold 52.
    const std::vector<ref::ActiveMorph> active = ref::activeMorphs(scene_, cpu.pose, mesh.node, prim);
    if (active.size() > d.morphWeights.size())
        throw InputError(job.path + ": " + std::to_string(active.size()) + " morph targets of mesh " +
                              std::to_string(mesh.mesh) + " have non-zero weights; ohref-gles adds at most " +
                              std::to_string(d.morphWeights.size()) + " per primitive");
    std::vector<int> targets;
    d.morphCount = static_cast<int>(active.size());
    for (std::size_t k = 0; k < active.size(); ++k) {
        targets.push_back(active[k].target);
        d.morphTargets[k] = static_cast<int>(k);  // the texture holds the active targets in order
        d.morphWeights[k] = active[k].weight;
    }
    d.morphs = morphTexture(prim, targets, d.morphChannels);
}

// The skinned stream (the primitive's vertices, or one vertex per triangle corner when
// de-indexed), the posed buffer transform feedback writes, the UVs, and the two VAOs.
void GpuScene::uploadVertices(GpuDraw& d, const ref::Primitive& prim, bool skinned) {
    const std::size_t n = prim.positions.size();
    std::vector<std::uint32_t> order;
    if (!d.indexed) order = prim.indices;
    else
        for (std::uint32_t v = 0; v < n; ++v) order.push_back(v);
    d.vertices = static_cast<GLsizei>(order.size());
    d.primitiveVertices = static_cast<int>(n);
    std::vector<BindVertex> bind(order.size());
    std::vector<float> uvs(order.size() * 4);
    const bool hasTangents = prim.tangents.size() == n;
    for (std::size_t i = 0; i < order.size(); ++i) {
        const std::uint32_t v = order[i];
        BindVertex& b = bind[i];
        std::memcpy(b.position, glm::value_ptr(prim.positions[v]), sizeof b.position);
        std::memcpy(b.normal, glm::value_ptr(prim.normals[v]), sizeof b.normal);
        const glm::vec4 t = hasTangents ? prim.tangents[v] : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
        std::memcpy(b.tangent, glm::value_ptr(t), sizeof b.tangent);
        const glm::uvec4 j = skinned ? prim.joints[v] : glm::uvec4(0u);
        const glm::vec4 w = skinned ? prim.weights[v] : glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
        for (int c = 0; c < 4; ++c) {
            b.joints[c] = j[c];
            b.weights[c] = w[c];
        }
        b.vertex = static_cast<std::int32_t>(v);
        const glm::vec2 uv0 = prim.uv0[v], uv1 = prim.uv1.empty() ? prim.uv0[v] : prim.uv1[v];
        const float uv[4] = {uv0.x, uv0.y, uv1.x, uv1.y};
        std::memcpy(&uvs[i * 4], uv, sizeof uv);
    }
    d.flat = prim.flatNormals;
    if (d.flat) d.corners = cornerTexture(prim, skinned);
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
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(order.size() * sizeof(PosedVertex)), nullptr, GL_DYNAMIC_COPY);
    d.uvs = makeBuffer();
    glBindBuffer(GL_ARRAY_BUFFER, d.uvs.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(uvs.size() * sizeof(float)), uvs.data(), GL_STATIC_DRAW);

    d.drawVao = makeVertexArray();
    glBindVertexArray(d.drawVao.id());
    glBindBuffer(GL_ARRAY_BUFFER, d.posed.id());
    constexpr GLsizei ps = sizeof(PosedVertex);
    setAttribute(0, 3, ps, offsetof(PosedVertex, position));
    setAttribute(1, 3, ps, offsetof(PosedVertex, normal));
    setAttribute(2, 4, ps, offsetof(PosedVertex, tangent));
    glBindBuffer(GL_ARRAY_BUFFER, d.uvs.id());
    setAttribute(3, 2, 16, 0);
    setAttribute(4, 2, 16, 8);
    if (d.indexed) {
        d.indices = makeBuffer();
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, d.indices.id());
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(prim.indices.size() * sizeof(std::uint32_t)),
                     prim.indices.data(), GL_STATIC_DRAW);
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
        skinProgram_.bindTexture("u_palette", 0, GL_TEXTURE_2D, d.palette.id());
        skinProgram_.bindTexture("u_morphs", 1, GL_TEXTURE_2D, d.morphs.id());
        skinProgram_.set("u_morphCount", d.morphCount);
        glUniform1fv(skinProgram_.uniform("u_morphWeights"), 52, d.morphWeights.data());
        glUniform1iv(skinProgram_.uniform("u_morphTargets"), 52, d.morphTargets.data());
        glUniform1iv(skinProgram_.uniform("u_morphChannels"), 52, d.morphChannels.data());
        skinProgram_.set("u_vertexCount", d.primitiveVertices);
        skinProgram_.set("u_morphFirst", d.morphFirst ? 1 : 0);
        skinProgram_.bindTexture("u_corners", 2, GL_TEXTURE_2D, d.corners.id());  // 0 unless flat: never read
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
    const ref::Material fallback;  // glTF's default material: white, metallic 1, roughness 1
    const ref::Material& m = draw.material ? *draw.material : fallback;
    program.set("u_baseColorFactor", m.baseColorFactor);
    program.set("u_metallic", m.metallicFactor);
    program.set("u_roughness", m.roughnessFactor);
    program.set("u_emissive", m.emissiveFactor * m.emissiveStrength);
    program.set("u_normalScale", m.normalTexture.scale);
    program.set("u_occlusionStrength", m.occlusionTexture.scale);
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
        const GpuTextureSlot& slot = draw.slots[s];
        has[s] = slot.texture ? 1 : 0;
        texCoord[s] = slot.texCoord;
        for (int c = 0; c < 4; ++c) transform[s * 4 + c] = slot.transform[c];
        scale[s * 2] = slot.transformScale.x;
        scale[s * 2 + 1] = slot.transformScale.y;
        const GLenum unit = static_cast<GLenum>(4 + s);
        glActiveTexture(GL_TEXTURE0 + unit);
        glBindTexture(GL_TEXTURE_2D, slot.texture);
        glBindSampler(unit, slot.sampler);
        glUniform1i(program.uniform(kSamplers[s]), static_cast<GLint>(unit));
    }
    glUniform1iv(program.uniform("u_hasTexture"), kSlotCount, has);
    glUniform1iv(program.uniform("u_texCoord"), kSlotCount, texCoord);
    glUniform4fv(program.uniform("u_texTransform"), kSlotCount, transform);
    glUniform2fv(program.uniform("u_texScale"), kSlotCount, scale);
}

}  // namespace ohref::gles
