#include "backends/gles/draw_data.h"

#include "post/dof.h"
#include "ref/io/error.h"
#include "ref/pose/pose.h"
#include "ref/pose/skinning.h"
#include "shading/lights.h"
#include "shading/texture.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace ohref::gles {

namespace {

TexelData texels(int width, std::size_t count) {
    TexelData t;
    t.width = width;
    t.height = static_cast<int>((std::max<std::size_t>(1, count) + width - 1) / width);
    t.rgba.assign(static_cast<std::size_t>(t.height) * width * 4, 0.0f);
    return t;
}

// The draw's joint matrices and normal matrices as 7 texels per joint.
TexelData paletteTexels(const std::vector<glm::mat4>& joints) {
    const std::vector<glm::mat3> normals = ref::normalMatrices(joints);
    TexelData t;
    t.width = kPaletteTexels;
    t.height = static_cast<int>(joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) t.rgba.push_back(joints[j][c][r]);
        for (int c = 0; c < 3; ++c) {
            for (int r = 0; r < 3; ++r) t.rgba.push_back(normals[j][c][r]);
            t.rgba.push_back(0.0f);
        }
    }
    return t;
}

// Δp, Δn, Δt of each active target and vertex, 3 texels each, row-major at kMorphTextureWidth.
TexelData morphTexels(const ref::Primitive& prim, const std::vector<int>& targets, std::array<int, 52>& channels) {
    const std::size_t n = prim.positions.size();
    TexelData data = texels(kMorphTextureWidth, targets.size() * n * 3);
    for (std::size_t k = 0; k < targets.size(); ++k) {
        const ref::MorphTarget& t = prim.targets[targets[k]];
        channels[k] = (t.normals.empty() ? 0 : 1) | (t.tangents.empty() ? 0 : 2);
        for (std::size_t v = 0; v < n; ++v) {
            float* texel = &data.rgba[((k * n + v) * 3) * 4];
            const glm::vec3 zero(0.0f);
            const glm::vec3 d[3] = {t.positions.empty() ? zero : t.positions[v], t.normals.empty() ? zero : t.normals[v],
                                    t.tangents.empty() ? zero : t.tangents[v]};
            for (int c = 0; c < 3; ++c) std::memcpy(texel + 4 * c, glm::value_ptr(d[c]), 3 * sizeof(float));
        }
    }
    return data;
}

// A flat-normal primitive's bind position, JOINTS_0 (as floats: exact below 2^24) and WEIGHTS_0,
// 3 texels per vertex, row-major at kMorphTextureWidth: the skinning shader poses each triangle's
// three corners from it (u_corners, backends/shaders/skin.vert). An unskinned primitive has joint
// 0, weight 1.
TexelData cornerTexels(const ref::Primitive& prim, bool skinned) {
    const std::size_t n = prim.positions.size();
    TexelData data = texels(kMorphTextureWidth, n * 3);
    for (std::size_t v = 0; v < n; ++v) {
        float* texel = &data.rgba[v * 3 * 4];
        std::memcpy(texel, glm::value_ptr(prim.positions[v]), 3 * sizeof(float));
        const glm::uvec4 j = skinned ? prim.joints[v] : glm::uvec4(0u);
        const glm::vec4 w = skinned ? prim.weights[v] : glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
        for (int c = 0; c < 4; ++c) {
            texel[4 + c] = static_cast<float>(j[c]);
            texel[8 + c] = w[c];
        }
    }
    return data;
}

// The material's flags and its texture slots.
void setMaterial(DrawData& d, const ref::Material& mat) {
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
        SlotData& slot = d.slots[s];
        slot.texture = r.texture;
        slot.srgb = s == kBaseColor || s == kEmissive;
        slot.sampler = r.sampler;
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
void setPose(DrawData& d, const ref::Scene& scene, const ref::PoseFrame& pose, const ref::Job& job, ref::MorphOrder order,
             const ref::PosedMesh& mesh, const ref::Primitive& prim, bool skinned) {
    const ref::Node& node = scene.nodes[mesh.node];
    std::vector<glm::mat4> palette;
    if (skinned) {
        const auto first = pose.joints.begin() + ref::paletteOffset(scene, node.skin);
        palette.assign(first, first + static_cast<std::ptrdiff_t>(scene.skins[node.skin].joints.size()));
    } else {
        palette.push_back(pose.nodeWorld[mesh.node]);
    }
    d.palette = paletteTexels(palette);
    d.morphFirst = !skinned || order == ref::MorphOrder::BeforeSkinning;
    // ohref's targets and order (ref/pose/skinning.h activeMorphs): the FACS weights, then the
    // targets with weights of their own; the shader's arrays hold 52.
    const std::vector<ref::ActiveMorph> active = ref::activeMorphs(scene, pose, mesh.node, prim);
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
    d.morphs = morphTexels(prim, targets, d.morphChannels);
}

// The skinned stream (the primitive's vertices, or one vertex per triangle corner when
// de-indexed) and its UVs.
void setVertices(DrawData& d, const ref::Primitive& prim, bool skinned) {
    const std::size_t n = prim.positions.size();
    std::vector<std::uint32_t> order;
    if (!d.indexed) order = prim.indices;
    else
        for (std::uint32_t v = 0; v < n; ++v) order.push_back(v);
    d.vertices = static_cast<int>(order.size());
    d.primitiveVertices = static_cast<int>(n);
    d.bind.resize(order.size());
    d.uvs.resize(order.size() * 4);
    const bool hasTangents = prim.tangents.size() == n;
    for (std::size_t i = 0; i < order.size(); ++i) {
        const std::uint32_t v = order[i];
        BindVertex& b = d.bind[i];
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
        std::memcpy(&d.uvs[i * 4], uv, sizeof uv);
    }
    d.flat = prim.flatNormals;
    if (d.flat) d.corners = cornerTexels(prim, skinned);
    if (d.indexed) d.indices = prim.indices;
}

}  // namespace

std::vector<DrawData> buildDraws(std::span<const ref::Scene> scenes, const ref::CpuPhase& cpu, const ref::Job& job, bool deindexed) {
    std::vector<DrawData> draws;
    std::uint32_t triangles = 0;
    const std::vector<ref::CharacterDesc> characters = ref::jobCharacters(job);
    // ohref's draw order (ref/frame/frame.cpp): non-culled meshes in character order, then node
    // order, their primitives in order.
    for (std::size_t m = 0; m < cpu.posed.meshes.size(); ++m) {
        const ref::PosedMesh& mesh = cpu.posed.meshes[m];
        if (mesh.culled) continue;
        const std::size_t character = static_cast<std::size_t>(mesh.character);
        const ref::Scene& scene = scenes[character];
        const ref::Mesh& sceneMesh = scene.meshes[mesh.mesh];
        for (std::size_t p = 0; p < sceneMesh.primitives.size(); ++p) {
            const ref::Primitive& prim = sceneMesh.primitives[p];
            DrawData d;
            d.posedMesh = static_cast<int>(m);
            d.primitive = static_cast<int>(p);
            d.character = mesh.character;
            d.firstTriangle = triangles;
            d.triangles = static_cast<int>(prim.indices.size() / 3);
            triangles += static_cast<std::uint32_t>(d.triangles);
            d.indexed = !deindexed;
            d.background = mesh.background;
            if (prim.material >= 0) setMaterial(d, scene.materials[prim.material]);
            const ref::Node& node = scene.nodes[mesh.node];
            const std::size_t n = prim.positions.size();
            const bool skinned = node.skin >= 0 && prim.joints.size() == n && prim.weights.size() == n;
            setPose(d, scene, cpu.poses[character], job, characters[character].morphOrder, mesh, prim, skinned);
            setVertices(d, prim, skinned);
            draws.push_back(std::move(d));
        }
    }
    return draws;
}

MaterialFactors materialFactors(const DrawData& draw) {
    const ref::Material fallback;  // glTF's default material: white, metallic 1, roughness 1
    const ref::Material& m = draw.material ? *draw.material : fallback;
    return {m.baseColorFactor, m.metallicFactor, m.roughnessFactor, m.emissiveFactor * m.emissiveStrength,
            m.normalTexture.scale, m.occlusionTexture.scale};
}

LightUniforms lightUniforms(const ref::Job& job) {
    const ref::Lighting& l = job.lighting;
    const std::array<shading::DirectionalLight, 3> lights = {
        shading::makeDirectionalLight(l.key.direction, l.key.color, l.key.intensity),
        shading::makeDirectionalLight(l.fill.direction, l.fill.color, l.fill.intensity),
        shading::makeDirectionalLight(l.rim.direction, l.rim.color, l.rim.intensity)};
    LightUniforms u;
    for (int i = 0; i < 3; ++i)
        for (int c = 0; c < 3; ++c) {
            u.toLight[i * 3 + c] = lights[i].toLight[c];
            u.radiance[i * 3 + c] = lights[i].radiance[c];
        }
    return u;
}

std::vector<float> dofSpiral() {
    std::vector<float> spiral(post::kDofTaps * 3);
    for (int i = 0; i < post::kDofTaps; ++i) {  // post/dof.cpp unitSpiral
        spiral[i * 3] = std::sqrt((static_cast<float>(i) + 0.5f) / static_cast<float>(post::kDofTaps));
        const float theta = static_cast<float>(i) * post::kGoldenAngle;
        spiral[i * 3 + 1] = std::cos(theta);
        spiral[i * 3 + 2] = std::sin(theta);
    }
    return spiral;
}

const std::array<float, 12>& fxaaSteps(bool high) {
    static const std::array<float, 12> kP29 = {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 4.0f, 8.0f};
    static const std::array<float, 12> kP15 = {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 2.0f, 4.0f, 12.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    return high ? kP29 : kP15;
}

}  // namespace ohref::gles
