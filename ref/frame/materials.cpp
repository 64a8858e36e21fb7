#include "ref/frame/materials.h"

namespace ohref::ref {

namespace {

shading::WrapMode wrapMode(Wrap w) {
    switch (w) {
        case Wrap::ClampToEdge: return shading::WrapMode::ClampToEdge;
        case Wrap::MirroredRepeat: return shading::WrapMode::MirroredRepeat;
        default: return shading::WrapMode::Repeat;
    }
}

shading::SamplerState samplerState(const Sampler& s) {
    shading::SamplerState out;
    out.wrapS = wrapMode(s.wrapS);
    out.wrapT = wrapMode(s.wrapT);
    out.magLinear = s.magFilter != Filter::Nearest;
    switch (s.minFilter) {
        case Filter::Nearest: out.minFilter = shading::MinFilter::Nearest; break;
        case Filter::Linear: out.minFilter = shading::MinFilter::Linear; break;
        case Filter::NearestMipmapNearest: out.minFilter = shading::MinFilter::NearestMipmapNearest; break;
        case Filter::LinearMipmapNearest: out.minFilter = shading::MinFilter::LinearMipmapNearest; break;
        case Filter::NearestMipmapLinear: out.minFilter = shading::MinFilter::NearestMipmapLinear; break;
        case Filter::LinearMipmapLinear: out.minFilter = shading::MinFilter::LinearMipmapLinear; break;
    }
    return out;
}

}  // namespace

void TextureSet::require(const TextureRef& ref, bool srgb) {
    // A KTX2 texture brings its own decoded levels (its format, not the slot, decides the decode).
    if (ref.valid() && !scene_.textures[ref.texture].levels) wanted_.push_back(ref.texture * 2 + (srgb ? 1 : 0));
}

void TextureSet::build() {
    for (int key : wanted_) requireDecoded(scene_.textures[key / 2]);
    for (int key : wanted_)
        if (!built_[key]) built_[key] = std::make_unique<shading::Texture2D>(shading::makeTexture(scene_.textures[key / 2].image, key % 2));
}

shading::TextureBinding TextureSet::bind(const TextureRef& ref, bool srgb) const {
    shading::TextureBinding b;
    if (!ref.valid()) return b;
    const Texture& t = scene_.textures[ref.texture];
    b.texture = t.levels ? t.levels.get() : built_[ref.texture * 2 + (srgb ? 1 : 0)].get();
    b.sampler = samplerState(ref.sampler);
    b.texCoord = ref.texCoord == 1 ? 1 : 0;
    b.hasTransform = ref.hasTransform;
    if (ref.hasTransform) b.transform = shading::makeTextureTransform(ref.offset, ref.rotation, ref.transformScale);
    return b;
}

void requireTextures(const Scene& scene, int material, TextureSet& set) {
    if (material < 0) return;
    const Material& m = scene.materials[material];
    set.require(m.baseColorTexture, true);
    set.require(m.metallicRoughnessTexture, false);
    set.require(m.normalTexture, false);
    set.require(m.occlusionTexture, false);
    set.require(m.emissiveTexture, true);
}

shading::SurfaceMaterial surfaceMaterial(const Scene& scene, int material, const TextureSet& textures) {
    shading::SurfaceMaterial s;  // glTF's default material: white, metallic 1, roughness 1
    if (material < 0) return s;
    const Material& m = scene.materials[material];
    s.baseColorFactor = m.baseColorFactor;
    s.metallic = m.metallicFactor;
    s.roughness = m.roughnessFactor;
    s.emissive = m.emissiveFactor * m.emissiveStrength;
    s.normalScale = m.normalTexture.scale;
    s.occlusionStrength = m.occlusionTexture.scale;
    s.baseColorTexture = textures.bind(m.baseColorTexture, true);
    s.metallicRoughnessTexture = textures.bind(m.metallicRoughnessTexture, false);
    s.normalTexture = textures.bind(m.normalTexture, false);
    s.occlusionTexture = textures.bind(m.occlusionTexture, false);
    s.emissiveTexture = textures.bind(m.emissiveTexture, true);
    // BLEND is drawn as MASK (the frame is opaque; docs/scene.md).
    s.alphaMask = m.alphaMode != AlphaMode::Opaque;
    s.alphaCutoff = m.alphaMode == AlphaMode::Blend ? 0.5f : m.alphaCutoff;
    s.sss = m.sss;
    s.doubleSided = m.doubleSided;
    return s;
}

}  // namespace ohref::ref
