#include "ref/scene/gltf_material.h"

#include "ref/io/error.h"
#include "ref/io/ktx2.h"
#include "ref/scene/gltf_accessor.h"
#include "ref/scene/limits.h"
#include "ref/scene/texture_file.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ohref::ref::gltf {

namespace {

Sampler samplerOf(const tinygltf::Model& model, int index, const std::string& place) {
    Sampler s;
    if (index < 0) return s;
    checkIndex(index, model.samplers, place, "sampler");
    const tinygltf::Sampler& src = model.samplers[index];
    const auto wrap = [&](int v) {
        if (v != 10497 && v != 33071 && v != 33648)
            throw InputError(place + ": sampler " + std::to_string(index) + ": wrap mode " + std::to_string(v) +
                             " is not a glTF wrap mode");
        return static_cast<Wrap>(v);
    };
    const auto filter = [&](int v, Filter fallback, bool mag) {
        if (v < 0) return fallback;
        if (v != 9728 && v != 9729 && (mag || v < 9984 || v > 9987))
            throw InputError(place + ": sampler " + std::to_string(index) + ": filter " + std::to_string(v) +
                             " is not a glTF filter");
        return static_cast<Filter>(v);
    };
    s.wrapS = wrap(src.wrapS);
    s.wrapT = wrap(src.wrapT);
    s.magFilter = filter(src.magFilter, Filter::Linear, true);
    s.minFilter = filter(src.minFilter, Filter::LinearMipmapLinear, false);
    return s;
}

// A number of KHR_texture_transform, as float (the precision the shader uses).
float transformNumber(const tinygltf::Value& v, const std::string& place) {
    if (!v.IsNumber() || !std::isfinite(v.GetNumberAsDouble()))
        throw InputError(place + ": expected a finite number");
    return static_cast<float>(v.GetNumberAsDouble());
}

glm::vec2 transformVec2(const tinygltf::Value& v, const std::string& place) {
    if (!v.IsArray() || v.ArrayLen() != 2) throw InputError(place + ": expected an array of 2 numbers");
    return {transformNumber(v.Get(0), place + "[0]"), transformNumber(v.Get(1), place + "[1]")};
}

// KHR_texture_transform on one textureInfo: offset [0, 0], rotation 0, scale [1, 1] by default,
// and texCoord, when given, overriding the textureInfo's (the textureInfo's own value is kept
// in texCoordFallback for the export). Malformed values are errors, never repaired.
void textureTransform(const tinygltf::ExtensionMap& extensions, const std::string& place, TextureRef& ref) {
    const auto it = extensions.find("KHR_texture_transform");
    if (it == extensions.end()) return;
    const std::string xplace = place + ": KHR_texture_transform";
    const tinygltf::Value& ext = it->second;
    if (!ext.IsObject()) throw InputError(xplace + ": expected an object");
    ref.hasTransform = true;
    if (ext.Has("offset")) ref.offset = transformVec2(ext.Get("offset"), xplace + ": offset");
    if (ext.Has("rotation")) ref.rotation = transformNumber(ext.Get("rotation"), xplace + ": rotation");
    if (ext.Has("scale")) ref.transformScale = transformVec2(ext.Get("scale"), xplace + ": scale");
    if (ext.Has("texCoord")) {
        const tinygltf::Value& t = ext.Get("texCoord");
        if (!t.IsInt() || t.GetNumberAsInt() < 0)
            throw InputError(xplace + ": texCoord: expected a non-negative integer");
        ref.texCoordFallback = ref.texCoord;
        ref.texCoord = t.GetNumberAsInt();
    }
}

// The image of a texture (docs/scene.md "KTX2"): KHR_texture_basisu's `source` when that image is
// a KTX2 ohref decodes (BC7/BC5 blocks: what a client of the extension samples), else `source`
// (PNG/JPEG, or the fallback of KHR_texture_basisu) when given, else KHR_texture_basisu's
// `source` (a KTX2 loaded without texels, refused where shaded); -1 when neither is given.
int textureSource(const tinygltf::Model& model, const tinygltf::Texture& tex, const std::string& place) {
    const auto it = tex.extensions.find("KHR_texture_basisu");
    if (it == tex.extensions.end()) return tex.source;
    const tinygltf::Value& ext = it->second;
    if (!ext.IsObject() || !ext.Has("source") || !ext.Get("source").IsInt() || ext.Get("source").GetNumberAsInt() < 0)
        throw InputError(place + ": KHR_texture_basisu: source: expected a non-negative integer");
    const int basisu = ext.Get("source").GetNumberAsInt();
    checkIndex(basisu, model.images, place + ": KHR_texture_basisu", "image");
    if (tex.source < 0 || ktx2Decodable(model.images[basisu].image)) return basisu;
    return tex.source;
}

TextureRef textureRef(const tinygltf::Model& model, int index, int texCoord, double scale,
                      const tinygltf::ExtensionMap& extensions, const std::string& place,
                      std::vector<std::string>& warnings) {
    TextureRef ref;
    if (index < 0) return ref;
    checkIndex(index, model.textures, place, "texture");
    const tinygltf::Texture& tex = model.textures[index];
    const std::string tplace = place + ": texture " + std::to_string(index);
    const int source = textureSource(model, tex, tplace);
    if (source < 0) throw InputError(tplace + ": has no source image");
    checkIndex(source, model.images, tplace, "image");
    ref.texture = source;
    ref.texCoord = texCoord;
    textureTransform(extensions, tplace, ref);
    if (ref.texCoord > 1)
        warnings.push_back(tplace + ": uses TEXCOORD_" + std::to_string(ref.texCoord) + ", which ohref does not read");
    ref.sampler = samplerOf(model, tex.sampler, tplace);
    ref.scale = static_cast<float>(scale);
    return ref;
}

}  // namespace

void decodeImages(const tinygltf::Model& model, const std::string& file, Scene& scene) {
    for (std::size_t i = 0; i < model.images.size(); ++i) {
        const tinygltf::Image& src = model.images[i];
        const std::string label = !src.name.empty() ? src.name : src.uri.rfind("data:", 0) == 0 ? "" : src.uri;
        const std::string place = file + ": image " + std::to_string(i) + " (\"" + label + "\")";
        // A KTX2 of BC7/BC5 blocks is decoded with its own levels (ref/scene/texture_file.h). One
        // ohref does not decode (Basis Universal, other formats) loads without texels, and only
        // what needs them refuses it (Texture::undecodable); a malformed one is refused here.
        try {
            scene.textures.push_back(decodeTexture(src.image, place, label));
        } catch (const Ktx2Unsupported& e) {
            Texture t;
            t.name = label;
            t.format = "KTX2";
            t.undecodable = e.what();
            scene.textures.push_back(std::move(t));
        }
    }
}

Material convertMaterial(const tinygltf::Model& model, int index, const std::string& file,
                         std::vector<std::string>& warnings) {
    const tinygltf::Material& src = model.materials[index];
    const std::string place = file + ": material " + std::to_string(index) + " (\"" + src.name + "\")";
    const auto& pbr = src.pbrMetallicRoughness;
    Material m;
    m.name = src.name;
    if (pbr.baseColorFactor.size() == 4)
        for (int c = 0; c < 4; ++c) m.baseColorFactor[c] = static_cast<float>(pbr.baseColorFactor[c]);
    m.metallicFactor = static_cast<float>(pbr.metallicFactor);
    m.roughnessFactor = static_cast<float>(pbr.roughnessFactor);
    if (src.emissiveFactor.size() == 3)
        for (int c = 0; c < 3; ++c) m.emissiveFactor[c] = static_cast<float>(src.emissiveFactor[c]);
    if (const auto it = src.extensions.find("KHR_materials_emissive_strength"); it != src.extensions.end())
        if (it->second.IsObject() && it->second.Has("emissiveStrength"))
            m.emissiveStrength = static_cast<float>(it->second.Get("emissiveStrength").GetNumberAsDouble());
    m.baseColorTexture = textureRef(model, pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, 1.0,
                                    pbr.baseColorTexture.extensions, place + ": baseColorTexture", warnings);
    m.metallicRoughnessTexture =
        textureRef(model, pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord, 1.0,
                   pbr.metallicRoughnessTexture.extensions, place + ": metallicRoughnessTexture", warnings);
    m.normalTexture = textureRef(model, src.normalTexture.index, src.normalTexture.texCoord, src.normalTexture.scale,
                                 src.normalTexture.extensions, place + ": normalTexture", warnings);
    m.occlusionTexture =
        textureRef(model, src.occlusionTexture.index, src.occlusionTexture.texCoord, src.occlusionTexture.strength,
                   src.occlusionTexture.extensions, place + ": occlusionTexture", warnings);
    m.emissiveTexture = textureRef(model, src.emissiveTexture.index, src.emissiveTexture.texCoord, 1.0,
                                   src.emissiveTexture.extensions, place + ": emissiveTexture", warnings);
    if (src.alphaMode == "MASK")
        m.alphaMode = AlphaMode::Mask;
    else if (src.alphaMode == "BLEND") {
        m.alphaMode = AlphaMode::Blend;
        // The OpenHuman frame is opaque (docs/pipeline.md §5.4): the forward pass draws BLEND as MASK.
        warnings.push_back(place + ": alphaMode BLEND is drawn as MASK with alphaCutoff 0.5 (ohref does not blend)");
    }
    else if (!src.alphaMode.empty() && src.alphaMode != "OPAQUE")
        throw InputError(place + ": alphaMode \"" + src.alphaMode + "\" is not OPAQUE, MASK or BLEND");
    m.alphaCutoff = static_cast<float>(src.alphaCutoff);
    m.doubleSided = src.doubleSided;
    m.sss = boolExtra(src.extras, "sss", place);
    return m;
}

}  // namespace ohref::ref::gltf
