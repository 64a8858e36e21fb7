#include "ref/scene/gltf_loader.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/scene/gltf_accessor.h"
#include "ref/scene/gltf_mesh.h"
#include "ref/scene/limits.h"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace ohref::ref {

namespace {
bool gAllowOutside = false;
}  // namespace

void setAllowUrisOutsideAssetFolder(bool allow) { gAllowOutside = allow; }
bool allowUrisOutsideAssetFolder() { return gAllowOutside; }

const std::vector<std::string>& supportedGltfExtensions() {
    // KHR_mesh_quantization needs nothing beyond integer attributes, which gltf_accessor decodes.
    // KHR_texture_transform is read on every textureInfo into TextureRef (textureTransform below).
    static const std::vector<std::string> kSupported = {"KHR_materials_emissive_strength", "KHR_mesh_quantization",
                                                        "KHR_texture_transform"};
    return kSupported;
}

namespace {

using gltf::readAccessor;

std::uint32_t readU32(const std::string& bytes, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
}

// The JSON text of a .glb (glTF §4.4), its header and chunk lengths checked against the file;
// `*binLength` is the BIN chunk's length (0 without one).
std::string glbJson(const std::string& file, const std::string& bytes, std::uint64_t* binLength) {
    if (bytes.size() < 20)
        throw InputError(file + ": truncated: " + std::to_string(bytes.size()) + " bytes, a .glb needs at least 20");
    if (readU32(bytes, 4) != 2)
        throw InputError(file + ": GLB version " + std::to_string(readU32(bytes, 4)) + ", expected 2");
    const std::uint64_t length = readU32(bytes, 8);
    if (length > bytes.size())
        throw InputError(file + ": truncated: the GLB header says " + std::to_string(length) + " bytes, the file has " +
                         std::to_string(bytes.size()));
    const std::uint64_t jsonLength = readU32(bytes, 12);
    if (readU32(bytes, 16) != 0x4E4F534Au) throw InputError(file + ": GLB chunk 0 is not JSON");
    if (20 + jsonLength > length)
        throw InputError(file + ": truncated: the JSON chunk (" + std::to_string(jsonLength) +
                         " bytes) ends beyond the GLB length (" + std::to_string(length) + ")");
    std::uint64_t at = 20 + ((jsonLength + 3) & ~std::uint64_t{3});
    *binLength = 0;
    if (at + 8 <= length) {
        *binLength = readU32(bytes, at);
        if (at + 8 + *binLength > length)
            throw InputError(file + ": truncated: the BIN chunk (" + std::to_string(*binLength) +
                             " bytes) ends beyond the GLB length (" + std::to_string(length) + ")");
    }
    return bytes.substr(20, jsonLength);
}

// Checks done on the raw JSON before tinygltf sees the file, so that an unsupported required
// extension is the error reported (not a buffer or image error that follows from it).
struct BufferInfo {
    std::uint64_t byteLength = 0;
    bool hasUri = false;
};

// glTF URIs are URI references with percent-encoding (glTF §3.3): "my%20file.png".
std::string percentDecoded(const std::string& uri) {
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        const auto hex = [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; };
        if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) && hex(uri[i + 2])) {
            out.push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
            i += 2;
        } else {
            out.push_back(uri[i]);
        }
    }
    return out;
}

// A buffer's or image's uri: a data: URI no larger than the limit, or a file inside the asset's
// own folder (after percent-decoding, "..", and symbolic links), unless --allow-outside-uris;
// never a URL of another scheme. Checked on the raw JSON, before anything is read or decoded.
void checkUri(const std::string& file, const std::string& uri, const std::string& place) {
    if (uri.rfind("data:", 0) == 0) {
        const std::size_t comma = uri.find(',');
        const std::uint64_t decoded = comma == std::string::npos ? 0 : (uri.size() - comma - 1) / 4 * 3;
        if (decoded > kMaxDataUriBytes)
            throw InputError(place + ": a data: URI of " + std::to_string(decoded) + " bytes, above the limit of " +
                             std::to_string(kMaxDataUriBytes) + " (docs/scene.md \"Limits\")");
        return;
    }
    const std::size_t colon = uri.find(':'), slash = uri.find('/');
    const bool scheme = colon != std::string::npos && colon > 0 && (slash == std::string::npos || colon < slash) &&
                        std::isalpha(static_cast<unsigned char>(uri[0])) &&
                        std::all_of(uri.begin(), uri.begin() + static_cast<std::ptrdiff_t>(colon), [](char c) {
                            return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
                        });
    if (scheme)
        throw InputError(place + ": uri \"" + uri + "\" is a URL (" + uri.substr(0, colon) +
                         ":); ohref reads only files beside the asset and data: URIs");
    if (allowUrisOutsideAssetFolder()) return;
    const std::filesystem::path path(percentDecoded(uri));
    if (path.is_absolute() || uri.rfind('\\', 0) == 0)
        throw InputError(place + ": uri \"" + uri + "\" is an absolute path, outside the asset's folder (ohref --allow-outside-uris permits it)");
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::weakly_canonical(std::filesystem::absolute(std::filesystem::path(file)).parent_path(), ec);
    const std::filesystem::path target = std::filesystem::weakly_canonical(base / path, ec);
    const auto [b, t] = std::mismatch(base.begin(), base.end(), target.begin(), target.end());
    if (b != base.end())
        throw InputError(place + ": uri \"" + uri + "\" leads outside the asset's folder (to " + target.string() +
                         "; ohref --allow-outside-uris permits it)");
}

// Returns each buffer's declared byteLength.
std::vector<BufferInfo> preflight(const std::string& file, const std::string& jsonText,
                                  std::vector<std::string>& warnings) {
    nlohmann::json json;
    try {
        json = nlohmann::json::parse(jsonText);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(file + ": malformed JSON: " + e.what());
    }
    if (!json.is_object()) throw InputError(file + ": malformed JSON: the top level is not an object");
    const auto& supported = supportedGltfExtensions();
    const auto isSupported = [&](const std::string& e) {
        return std::find(supported.begin(), supported.end(), e) != supported.end();
    };
    std::string unsupported;
    if (const auto it = json.find("extensionsRequired"); it != json.end() && it->is_array())
        for (const auto& e : *it)
            if (e.is_string() && !isSupported(e.get<std::string>()))
                unsupported += (unsupported.empty() ? "" : ", ") + e.get<std::string>();
    if (!unsupported.empty()) {
        std::string list;
        for (const std::string& s : supported) list += (list.empty() ? "" : ", ") + s;
        throw InputError(file + ": extensionsRequired: unsupported extensions " + unsupported + " (ohref supports " +
                         list + ")");
    }
    if (const auto it = json.find("extensionsUsed"); it != json.end() && it->is_array())
        for (const auto& e : *it)
            if (e.is_string() && !isSupported(e.get<std::string>()))
                warnings.push_back(file + ": extensionsUsed: " + e.get<std::string>() + " is not supported: ignored");
    std::vector<BufferInfo> buffers;
    if (const auto it = json.find("buffers"); it != json.end() && it->is_array())
        for (const auto& b : *it) {
            BufferInfo info;
            if (b.is_object()) {
                const auto len = b.find("byteLength");
                if (len != b.end() && len->is_number_unsigned()) info.byteLength = len->get<std::uint64_t>();
                info.hasUri = b.contains("uri");
                if (const auto uri = b.find("uri"); uri != b.end() && uri->is_string())
                    checkUri(file, uri->get<std::string>(), file + ": buffer " + std::to_string(buffers.size()));
            }
            buffers.push_back(info);
        }
    // Sizes refused before anything is read (ref/scene/limits.h).
    const auto each = [&](const char* key, const auto& f) {
        if (const auto it = json.find(key); it != json.end() && it->is_array())
            for (std::size_t i = 0; i < it->size(); ++i)
                if ((*it)[i].is_object()) f(i, (*it)[i]);
    };
    each("images", [&](std::size_t i, const nlohmann::json& image) {
        if (const auto uri = image.find("uri"); uri != image.end() && uri->is_string())
            checkUri(file, uri->get<std::string>(), file + ": image " + std::to_string(i));
    });
    each("skins", [&](std::size_t i, const nlohmann::json& skin) {
        if (const auto joints = skin.find("joints"); joints != skin.end() && joints->is_array() && joints->size() > kMaxSkinJoints)
            throw InputError(file + ": skin " + std::to_string(i) + ": " + std::to_string(joints->size()) + " joints, above the limit of " +
                             std::to_string(kMaxSkinJoints) + " (docs/scene.md \"Limits\")");
    });
    each("meshes", [&](std::size_t i, const nlohmann::json& mesh) {
        if (const auto prims = mesh.find("primitives"); prims != mesh.end() && prims->is_array())
            for (std::size_t p = 0; p < prims->size(); ++p)
                if (const auto t = (*prims)[p].find("targets"); (*prims)[p].is_object() && t != (*prims)[p].end() && t->is_array() &&
                                                                t->size() > kMaxMorphTargets)
                    throw InputError(file + ": mesh " + std::to_string(i) + " primitive " + std::to_string(p) + ": " +
                                     std::to_string(t->size()) + " morph targets, above the limit of " +
                                     std::to_string(kMaxMorphTargets) + " (docs/scene.md \"Limits\")");
    });
    return buffers;
}

// tinygltf image callback: keep the encoded bytes; the loader decodes them itself afterwards,
// so that a bad image is reported with its index and name.
bool keepImageBytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                    int size, void*) {
    image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

tinygltf::Model parseModel(const std::string& file, std::vector<std::string>& warnings) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw InputError(file + ": cannot read: no such file");
    const std::string bytes = readFile(file);
    const bool binary = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
    std::uint64_t binLength = 0;
    const std::string jsonText = binary ? glbJson(file, bytes, &binLength) : bytes;
    const std::vector<BufferInfo> buffers = preflight(file, jsonText, warnings);
    if (binary && !buffers.empty() && !buffers[0].hasUri && buffers[0].byteLength > binLength)
        throw InputError(file + ": truncated: buffer 0 has byteLength " + std::to_string(buffers[0].byteLength) +
                         ", the BIN chunk holds " + std::to_string(binLength) + " bytes");

    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keepImageBytes, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    const std::string baseDir = std::filesystem::path(file).parent_path().string();
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    const bool ok =
        binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, data, static_cast<unsigned>(bytes.size()), baseDir)
               : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()),
                                            baseDir);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
        // tinygltf's own size check on external files: say what it means.
        const bool truncated = err.find("File size mismatch") != std::string::npos;
        throw InputError(file + ": " + (truncated ? "truncated: " : "") +
                         (err.empty() ? std::string("tinygltf could not parse the file") : err));
    }
    // A buffer shorter than its byteLength is a truncated .bin, data URI or BIN chunk.
    for (std::size_t i = 0; i < model.buffers.size() && i < buffers.size(); ++i)
        if (model.buffers[i].data.size() < buffers[i].byteLength)
            throw InputError(file + ": truncated: buffer " + std::to_string(i) + " (\"" +
                             (model.buffers[i].uri.rfind("data:", 0) == 0 ? "data URI" : model.buffers[i].uri) +
                             "\") has " + std::to_string(model.buffers[i].data.size()) + " bytes, its byteLength is " +
                             std::to_string(buffers[i].byteLength));
    return model;
}

template <class T>
void checkIndex(int index, const std::vector<T>& items, const std::string& place, const char* what) {
    if (index < 0 || index >= static_cast<int>(items.size()))
        throw InputError(place + ": " + what + " " + std::to_string(index) + " does not exist (" +
                         std::to_string(items.size()) + " " + what + "s)");
}

bool boolExtra(const tinygltf::Value& extras, const char* key, const std::string& place) {
    if (!extras.IsObject() || !extras.Has(key)) return false;
    const tinygltf::Value& v = extras.Get(key);
    if (!v.IsBool()) throw InputError(place + ": extras." + key + ": expected true or false");
    return v.Get<bool>();
}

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

TextureRef textureRef(const tinygltf::Model& model, int index, int texCoord, double scale,
                      const tinygltf::ExtensionMap& extensions, const std::string& place,
                      std::vector<std::string>& warnings) {
    TextureRef ref;
    if (index < 0) return ref;
    checkIndex(index, model.textures, place, "texture");
    const tinygltf::Texture& tex = model.textures[index];
    const std::string tplace = place + ": texture " + std::to_string(index);
    if (tex.source < 0) throw InputError(tplace + ": has no PNG/JPEG source image");
    checkIndex(tex.source, model.images, tplace, "image");
    ref.texture = tex.source;
    ref.texCoord = texCoord;
    textureTransform(extensions, tplace, ref);
    if (ref.texCoord > 1)
        warnings.push_back(tplace + ": uses TEXCOORD_" + std::to_string(ref.texCoord) + ", which ohref does not read");
    ref.sampler = samplerOf(model, tex.sampler, tplace);
    ref.scale = static_cast<float>(scale);
    return ref;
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
        // The OpenHuman frame is opaque (PIPELINE.md step 4): the forward pass draws BLEND as MASK.
        warnings.push_back(place + ": alphaMode BLEND is drawn as MASK with alphaCutoff 0.5 (ohref does not blend)");
    }
    else if (!src.alphaMode.empty() && src.alphaMode != "OPAQUE")
        throw InputError(place + ": alphaMode \"" + src.alphaMode + "\" is not OPAQUE, MASK or BLEND");
    m.alphaCutoff = static_cast<float>(src.alphaCutoff);
    m.doubleSided = src.doubleSided;
    m.sss = boolExtra(src.extras, "sss", place);
    return m;
}

void convertNodes(const tinygltf::Model& model, const std::string& file, Scene& scene) {
    for (std::size_t i = 0; i < model.nodes.size(); ++i) {
        const tinygltf::Node& src = model.nodes[i];
        const std::string place = file + ": node " + std::to_string(i) + " (\"" + src.name + "\")";
        Node n;
        n.name = src.name;
        if (src.matrix.size() == 16) {
            glm::mat4 m;
            for (int k = 0; k < 16; ++k) m[k / 4][k % 4] = static_cast<float>(src.matrix[k]);
            n.matrix = m;
        }
        if (src.translation.size() == 3)
            n.translation = glm::vec3(src.translation[0], src.translation[1], src.translation[2]);
        if (src.rotation.size() == 4)
            n.rotation = glm::quat(static_cast<float>(src.rotation[3]), static_cast<float>(src.rotation[0]),
                                   static_cast<float>(src.rotation[1]), static_cast<float>(src.rotation[2]));
        if (src.scale.size() == 3) n.scale = glm::vec3(src.scale[0], src.scale[1], src.scale[2]);
        if (src.mesh >= 0) checkIndex(src.mesh, model.meshes, place, "mesh");
        if (src.skin >= 0) checkIndex(src.skin, model.skins, place, "skin");
        n.mesh = src.mesh;
        n.skin = src.skin;
        n.background = boolExtra(src.extras, "background", place);
        n.children = src.children;
        scene.nodes.push_back(std::move(n));
    }
    // Parents from children; a node with two parents or a cycle is not a tree (glTF §3.5.3).
    for (std::size_t i = 0; i < scene.nodes.size(); ++i)
        for (int c : scene.nodes[i].children) {
            const std::string place = file + ": node " + std::to_string(i);
            checkIndex(c, scene.nodes, place + ": child", "node");
            if (scene.nodes[c].parent >= 0)
                throw InputError(file + ": node " + std::to_string(c) + " is a child of both node " +
                                 std::to_string(scene.nodes[c].parent) + " and node " + std::to_string(i));
            scene.nodes[c].parent = static_cast<int>(i);
        }
    for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
        int at = static_cast<int>(i);
        for (std::size_t steps = 0; at >= 0; ++steps) {
            if (steps > scene.nodes.size())
                throw InputError(file + ": node hierarchy: node " + std::to_string(i) +
                                 " is its own ancestor (a cycle)");
            at = scene.nodes[at].parent;
        }
    }
}

void convertSkins(const tinygltf::Model& model, const std::string& file, Scene& scene) {
    for (std::size_t i = 0; i < model.skins.size(); ++i) {
        const tinygltf::Skin& src = model.skins[i];
        const std::string place = file + ": skin " + std::to_string(i) + " (\"" + src.name + "\")";
        Skin s;
        s.name = src.name;
        for (int j : src.joints) checkIndex(j, scene.nodes, place + ": joint", "node");
        s.joints = src.joints;
        if (src.skeleton >= 0) checkIndex(src.skeleton, scene.nodes, place + ": skeleton", "node");
        s.skeleton = src.skeleton;
        s.inverseBind.assign(s.joints.size(), glm::mat4(1.0f));
        if (src.inverseBindMatrices >= 0) {
            const auto a = readAccessor(model, src.inverseBindMatrices, file, "inverseBindMatrices", 16);
            if (a.count < static_cast<int>(s.joints.size()))
                throw InputError(place + ": accessor " + std::to_string(src.inverseBindMatrices) +
                                 " (inverseBindMatrices): " + std::to_string(a.count) + " matrices for " +
                                 std::to_string(s.joints.size()) + " joints");
            for (std::size_t j = 0; j < s.joints.size(); ++j)
                for (int k = 0; k < 16; ++k) s.inverseBind[j][k / 4][k % 4] = static_cast<float>(a.values[j * 16 + k]);
        }
        scene.skins.push_back(std::move(s));
    }
}

// Every skinned use of a mesh: its JOINTS_0 indices must lie within that skin.
void checkJoints(const std::vector<gltf::ConvertedMesh>& meshes, const std::string& file, const Scene& scene) {
    for (const Node& node : scene.nodes) {
        if (node.mesh < 0 || node.skin < 0) continue;
        const std::size_t jointCount = scene.skins[node.skin].joints.size();
        const gltf::ConvertedMesh& cm = meshes[node.mesh];
        for (std::size_t p = 0; p < cm.mesh.primitives.size(); ++p)
            for (const glm::uvec4& j : cm.mesh.primitives[p].joints)
                for (int k = 0; k < 4; ++k)
                    if (j[k] >= jointCount)
                        throw InputError(file + ": mesh " + std::to_string(node.mesh) + " (\"" + cm.mesh.name +
                                         "\"): accessor " + std::to_string(cm.jointsAccessors[p]) +
                                         " (JOINTS_0): index " + std::to_string(j[k]) + " exceeds skin joints (" +
                                         std::to_string(jointCount) + ")");
    }
}

void convertRoots(const tinygltf::Model& model, const std::string& file, Scene& scene) {
    const int sceneIndex = model.defaultScene >= 0 ? model.defaultScene : (model.scenes.empty() ? -1 : 0);
    if (sceneIndex < 0) {
        for (std::size_t i = 0; i < scene.nodes.size(); ++i)
            if (scene.nodes[i].parent < 0) scene.roots.push_back(static_cast<int>(i));
        return;
    }
    checkIndex(sceneIndex, model.scenes, file + ": scene", "scene");
    for (int n : model.scenes[sceneIndex].nodes)
        checkIndex(n, scene.nodes, file + ": scene " + std::to_string(sceneIndex), "node");
    scene.roots = model.scenes[sceneIndex].nodes;
}

int targetCountOf(const Scene& scene, int node) {
    const int mesh = scene.nodes[node].mesh;
    if (mesh < 0 || scene.meshes[mesh].primitives.empty()) return 0;
    return static_cast<int>(scene.meshes[mesh].primitives[0].targets.size());
}

void convertAnimation(const tinygltf::Model& model, int index, const std::string& file, Scene& scene,
                      std::vector<std::string>& warnings) {
    const tinygltf::Animation& src = model.animations[index];
    const std::string place = file + ": animation " + std::to_string(index) + " (\"" + src.name + "\")";
    Animation anim;
    anim.name = src.name;
    std::vector<int> components(src.samplers.size(), 0);
    for (std::size_t c = 0; c < src.channels.size(); ++c) {
        const tinygltf::AnimationChannel& ch = src.channels[c];
        const std::string cplace = place + ": channel " + std::to_string(c);
        if (ch.target_node < 0) {
            warnings.push_back(cplace + ": has no target node: skipped");
            continue;
        }
        checkIndex(ch.target_node, scene.nodes, cplace, "node");
        checkIndex(ch.sampler, src.samplers, cplace, "sampler");
        AnimationChannel out{ch.sampler, ch.target_node, AnimPath::Translation};
        int comps = 3;
        if (ch.target_path == "rotation")
            out.path = AnimPath::Rotation, comps = 4;
        else if (ch.target_path == "scale")
            out.path = AnimPath::Scale;
        else if (ch.target_path == "weights")
            out.path = AnimPath::Weights, comps = targetCountOf(scene, ch.target_node);
        else if (ch.target_path != "translation") {
            warnings.push_back(cplace + ": path \"" + ch.target_path + "\" is not animated by ohref: skipped");
            continue;
        }
        if (comps == 0)
            throw InputError(cplace + ": animates weights of node " + std::to_string(ch.target_node) +
                             ", which has no morph targets");
        if (components[ch.sampler] != 0 && components[ch.sampler] != comps)
            throw InputError(cplace + ": sampler " + std::to_string(ch.sampler) +
                             " is shared by channels of different widths");
        components[ch.sampler] = comps;
        anim.channels.push_back(out);
    }
    for (std::size_t s = 0; s < src.samplers.size(); ++s) {
        const tinygltf::AnimationSampler& ss = src.samplers[s];
        const std::string splace = place + ": sampler " + std::to_string(s);
        AnimationSampler out;
        if (ss.interpolation == "STEP")
            out.interpolation = Interpolation::Step;
        else if (ss.interpolation == "CUBICSPLINE")
            out.interpolation = Interpolation::CubicSpline;
        else if (!ss.interpolation.empty() && ss.interpolation != "LINEAR")
            throw InputError(splace + ": interpolation \"" + ss.interpolation +
                             "\" is not LINEAR, STEP or CUBICSPLINE");
        const auto input = readAccessor(model, ss.input, file, "animation input", 1);
        for (double t : input.values) out.input.push_back(static_cast<float>(t));
        for (std::size_t k = 0; k < out.input.size(); ++k)
            if (!std::isfinite(out.input[k]) || (k > 0 && !(out.input[k] > out.input[k - 1])))
                throw InputError(splace + ": accessor " + std::to_string(ss.input) + " (animation input): key " +
                                 std::to_string(k) + " time " + std::to_string(out.input[k]) +
                                 " is not finite and strictly increasing");
        const auto output = readAccessor(model, ss.output, file, "animation output");
        out.components = components[s] != 0 ? components[s] : output.components;
        const std::size_t perKey =
            static_cast<std::size_t>(out.components) * (out.interpolation == Interpolation::CubicSpline ? 3 : 1);
        if (output.values.size() != out.input.size() * perKey)
            throw InputError(splace + ": accessor " + std::to_string(ss.output) +
                             " (animation output): " + std::to_string(output.values.size()) + " floats for " +
                             std::to_string(out.input.size()) + " keys of " + std::to_string(perKey));
        for (double v : output.values) out.output.push_back(static_cast<float>(v));
        anim.samplers.push_back(std::move(out));
    }
    scene.animations.push_back(std::move(anim));
}

}  // namespace

LoadResult loadGltf(const std::string& path) {
    LoadResult result;
    Scene& scene = result.scene;
    scene.source = path;
    const tinygltf::Model model = parseModel(path, result.warnings);
    decodeImages(model, path, scene);
    for (std::size_t i = 0; i < model.materials.size(); ++i)
        scene.materials.push_back(convertMaterial(model, static_cast<int>(i), path, result.warnings));
    std::vector<gltf::ConvertedMesh> meshes;
    for (std::size_t i = 0; i < model.meshes.size(); ++i) {
        meshes.push_back(gltf::convertMesh(model, static_cast<int>(i), path, result.warnings));
        scene.meshes.push_back(meshes.back().mesh);
    }
    convertNodes(model, path, scene);
    convertSkins(model, path, scene);
    checkJoints(meshes, path, scene);
    convertRoots(model, path, scene);
    for (std::size_t i = 0; i < model.animations.size(); ++i)
        convertAnimation(model, static_cast<int>(i), path, scene, result.warnings);
    return result;
}

}  // namespace ohref::ref
