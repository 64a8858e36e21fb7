#include "ref/scene/gltf_material.h"

#include "ref/io/error.h"
#include "ref/scene/gltf_accessor.h"
#include "ref/scene/limits.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ohref::ref::gltf {

namespace {

// RGBA8 from a decoded tinygltf image: grey, grey+alpha and RGB expanded, 16 bits rounded.
raster::Image<raster::Rgba8> toRgba8(const tinygltf::Image& img, const std::string& place) {
    const int channels = img.component, bytesPer = img.bits / 8;
    if (img.width <= 0 || img.height <= 0 || channels < 1 || channels > 4 || (bytesPer != 1 && bytesPer != 2) ||
        img.image.size() < static_cast<std::size_t>(img.width) * img.height * channels * bytesPer)
        throw InputError(place + ": decoded to an unexpected layout");
    raster::Image<raster::Rgba8> out(img.width, img.height);
    const auto channel = [&](std::size_t pixel, int c) -> std::uint8_t {
        const std::size_t at = (pixel * channels + c) * bytesPer;
        if (bytesPer == 1) return img.image[at];
        std::uint16_t v;
        std::memcpy(&v, img.image.data() + at, 2);
        return static_cast<std::uint8_t>((static_cast<std::uint32_t>(v) * 255 + 32767) / 65535);
    };
    for (std::size_t i = 0; i < out.pixels.size(); ++i) {
        raster::Rgba8& p = out.pixels[i];
        if (channels <= 2) {
            p.r = p.g = p.b = channel(i, 0);
            p.a = channels == 2 ? channel(i, 1) : 255;
        } else {
            p.r = channel(i, 0), p.g = channel(i, 1), p.b = channel(i, 2);
            p.a = channels == 4 ? channel(i, 3) : 255;
        }
    }
    return out;
}

// The width and height a PNG (IHDR) or JPEG (its SOFn marker) declares, read before decoding;
// false when the header is neither (the decoder then says what is wrong).
bool encodedImageSize(const std::vector<unsigned char>& b, std::uint64_t& w, std::uint64_t& h) {
    const auto be16 = [&](std::size_t at) { return static_cast<std::uint64_t>(b[at]) << 8 | b[at + 1]; };
    const auto be32 = [&](std::size_t at) { return be16(at) << 16 | be16(at + 2); };
    static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (b.size() >= 24 && std::memcmp(b.data(), kPng, 8) == 0) {
        w = be32(16), h = be32(20);
        return true;
    }
    if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return false;
    for (std::size_t at = 2; at + 9 < b.size();) {
        if (b[at] != 0xFF) return false;
        const unsigned char marker = b[at + 1];
        if (marker == 0xFF) {  // fill byte
            ++at;
            continue;
        }
        if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
            h = be16(at + 5), w = be16(at + 7);
            return true;
        }
        at += 2 + be16(at + 2);
    }
    return false;
}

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

// The image of a texture: `source` (PNG/JPEG, or the fallback of KHR_texture_basisu) when
// given, else KHR_texture_basisu's `source` (a KTX2 image, loaded without texels); -1 when
// neither is given.
int textureSource(const tinygltf::Texture& tex, const std::string& place) {
    if (tex.source >= 0) return tex.source;
    const auto it = tex.extensions.find("KHR_texture_basisu");
    if (it == tex.extensions.end()) return -1;
    const tinygltf::Value& ext = it->second;
    if (!ext.IsObject() || !ext.Has("source") || !ext.Get("source").IsInt() || ext.Get("source").GetNumberAsInt() < 0)
        throw InputError(place + ": KHR_texture_basisu: source: expected a non-negative integer");
    return ext.Get("source").GetNumberAsInt();
}

// Whether an image is KTX2 (KHR_texture_basisu's container): by mimeType or by its identifier.
bool isKtx2(const tinygltf::Image& image) {
    static const unsigned char kKtx2[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
    return image.mimeType == "image/ktx2" ||
           (image.image.size() >= 12 && std::memcmp(image.image.data(), kKtx2, 12) == 0);
}

TextureRef textureRef(const tinygltf::Model& model, int index, int texCoord, double scale,
                      const tinygltf::ExtensionMap& extensions, const std::string& place,
                      std::vector<std::string>& warnings) {
    TextureRef ref;
    if (index < 0) return ref;
    checkIndex(index, model.textures, place, "texture");
    const tinygltf::Texture& tex = model.textures[index];
    const std::string tplace = place + ": texture " + std::to_string(index);
    const int source = textureSource(tex, tplace);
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
        // Refused before decoding: an encoded image or a declared size above the limits.
        if (src.image.size() > kMaxEncodedImageBytes)
            throw InputError(place + ": " + std::to_string(src.image.size()) + " bytes, above the limit of " +
                             std::to_string(kMaxEncodedImageBytes) + " (docs/scene.md \"Limits\")");
        std::uint64_t w = 0, h = 0;
        if (encodedImageSize(src.image, w, h) && (w > kMaxTextureSide || h > kMaxTextureSide || w * h > kMaxTexturePixels))
            throw InputError(place + ": " + std::to_string(w) + "x" + std::to_string(h) + " texels, above the limit of " +
                             std::to_string(kMaxTextureSide) + " a side and " + std::to_string(kMaxTexturePixels) +
                             " in all (docs/scene.md \"Limits\")");
        // KTX2 is a valid format ohref does not decode: the texture loads without texels, and
        // only what needs them refuses it (Texture::undecodable, ref/scene/scene.h).
        if (isKtx2(src)) {
            Texture t;
            t.name = label;
            t.undecodable = file + ": image " + std::to_string(i) + (label.empty() ? "" : " (\"" + label + "\")") +
                            " (mimeType image/ktx2, KHR_texture_basisu) cannot be decoded by ohref; use a PNG/JPEG " +
                            "image or the decoded asset";
            scene.textures.push_back(std::move(t));
            continue;
        }
        tinygltf::Image decoded;
        std::string err, warn;
        if (src.image.empty() ||
            !tinygltf::LoadImageData(&decoded, static_cast<int>(i), &err, &warn, 0, 0, src.image.data(),
                                     static_cast<int>(src.image.size()), nullptr))
            throw InputError(place + ": does not decode as PNG or JPEG (" + std::to_string(src.image.size()) +
                             " bytes)");
        Texture t;
        t.name = label;
        t.image = toRgba8(decoded, place);
        scene.textures.push_back(std::move(t));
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
