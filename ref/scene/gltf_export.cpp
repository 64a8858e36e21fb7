#include "ref/scene/gltf_export.h"

#include "raster/check.h"
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/scene/texture_file.h"

#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>

namespace ohref::ref {

namespace {

// Builds the tinygltf model: one buffer, one bufferView per accessor, 4-byte aligned.
class ModelBuilder {
  public:
    tinygltf::Model model;

    ModelBuilder() {
        model.asset.version = "2.0";
        model.asset.generator = "ohref";
        model.buffers.emplace_back();
    }

    // An accessor over `count` elements of `type` (TINYGLTF_TYPE_*) stored as `componentType`.
    int addAccessor(const void* data, std::size_t bytes, std::size_t count, int componentType, int type,
                    int target = 0) {
        std::vector<unsigned char>& buf = model.buffers[0].data;
        while (buf.size() % 4 != 0) buf.push_back(0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = buf.size();
        view.byteLength = bytes;
        view.target = target;
        const auto* p = static_cast<const unsigned char*>(data);
        buf.insert(buf.end(), p, p + bytes);
        model.bufferViews.push_back(view);
        tinygltf::Accessor acc;
        acc.bufferView = static_cast<int>(model.bufferViews.size()) - 1;
        acc.componentType = componentType;
        acc.count = count;
        acc.type = type;
        model.accessors.push_back(acc);
        return static_cast<int>(model.accessors.size()) - 1;
    }

    // Raw bytes in a bufferView of their own (no accessor, no target): an image's file.
    int addBytes(const std::string& bytes) {
        std::vector<unsigned char>& buf = model.buffers[0].data;
        while (buf.size() % 4 != 0) buf.push_back(0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = buf.size();
        view.byteLength = bytes.size();
        buf.insert(buf.end(), bytes.begin(), bytes.end());
        model.bufferViews.push_back(view);
        return static_cast<int>(model.bufferViews.size()) - 1;
    }

    // float32 vectors of N components (glm vecN or float).
    template <class T>
    int addFloats(const std::vector<T>& v, int type, int components, int target = 0) {
        return addAccessor(v.data(), v.size() * sizeof(T), v.size() * sizeof(T) / (sizeof(float) * components),
                           TINYGLTF_COMPONENT_TYPE_FLOAT, type, target);
    }
};

// A float32 VEC3 POSITION accessor with min and max: glTF 2.0 §3.7.2.1 (and the validator) wants
// them on every POSITION accessor, morph targets' included. They are the componentwise extremes
// of the floats written, exactly (a float is exact as a double and in the JSON).
int addPositions(ModelBuilder& b, const std::vector<glm::vec3>& positions) {
    const int acc = b.addFloats(positions, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER);
    glm::vec3 lo(0.0f), hi(0.0f);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        lo = i == 0 ? positions[i] : glm::min(lo, positions[i]);
        hi = i == 0 ? positions[i] : glm::max(hi, positions[i]);
    }
    b.model.accessors[acc].minValues = {lo.x, lo.y, lo.z};
    b.model.accessors[acc].maxValues = {hi.x, hi.y, hi.z};
    return acc;
}

// JOINTS_0 as written: a slot whose weight is zero gets joint 0, glTF 2.0 §3.7.3.3's "unused
// joint values should be set to zero" (the validator's ACCESSOR_JOINTS_USED_ZERO_WEIGHT), so a
// zero-weight slot repeats no joint but 0 (the validator's duplicate check counts only weighted
// slots, and §3.7.3.3 asks for zeros there). Skinning reads the same: a zero weight adds
// w·(J·p) = ±0 to a sum that starts at +0, which changes no bit of it, whichever joint J is.
std::vector<glm::uvec4> jointsAsSkinned(const Primitive& p) {
    std::vector<glm::uvec4> joints = p.joints;
    if (p.weights.size() != joints.size()) return joints;
    for (std::size_t v = 0; v < joints.size(); ++v)
        for (int k = 0; k < 4; ++k)
            if (p.weights[v][k] == 0.0f) joints[v][k] = 0u;
    return joints;
}

tinygltf::Primitive exportPrimitive(ModelBuilder& b, const Primitive& p, const std::string& path) {
    tinygltf::Primitive out;
    out.mode = TINYGLTF_MODE_TRIANGLES;
    out.material = p.material;
    out.attributes["POSITION"] = addPositions(b, p.positions);
    const int kArray = TINYGLTF_TARGET_ARRAY_BUFFER;
    // A primitive with flat normals is written without NORMAL, as it came: the reader (and
    // ohref reading it back) makes them again, and the posed ones are the posed faces'.
    if (!p.normals.empty() && !p.flatNormals) out.attributes["NORMAL"] = b.addFloats(p.normals, TINYGLTF_TYPE_VEC3, 3, kArray);
    // A primitive with flat normals has no NORMAL, and glTF 2.0 §3.7.2.1 wants no TANGENT without
    // one (MESH_PRIMITIVE_TANGENT_WITHOUT_NORMAL): a reader generates both again, as ohref did.
    if (!p.tangents.empty() && !p.flatNormals)
        out.attributes["TANGENT"] = b.addFloats(p.tangents, TINYGLTF_TYPE_VEC4, 4, kArray);
    if (!p.uv0.empty()) out.attributes["TEXCOORD_0"] = b.addFloats(p.uv0, TINYGLTF_TYPE_VEC2, 2, kArray);
    if (!p.uv1.empty()) out.attributes["TEXCOORD_1"] = b.addFloats(p.uv1, TINYGLTF_TYPE_VEC2, 2, kArray);
    if (!p.colors.empty()) out.attributes["COLOR_0"] = b.addFloats(p.colors, TINYGLTF_TYPE_VEC4, 4, kArray);
    if (!p.joints.empty()) {
        std::vector<std::uint16_t> joints;
        for (const glm::uvec4& j : jointsAsSkinned(p))
            for (int k = 0; k < 4; ++k) {
                if (j[k] > 65535)
                    throw InputError(path + ": cannot write: joint index " + std::to_string(j[k]) + " exceeds 65535");
                joints.push_back(static_cast<std::uint16_t>(j[k]));
            }
        out.attributes["JOINTS_0"] = b.addAccessor(joints.data(), joints.size() * 2, p.joints.size(),
                                                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, kArray);
    }
    if (!p.weights.empty()) out.attributes["WEIGHTS_0"] = b.addFloats(p.weights, TINYGLTF_TYPE_VEC4, 4, kArray);
    out.indices =
        b.addAccessor(p.indices.data(), p.indices.size() * 4, p.indices.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                      TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    for (const MorphTarget& t : p.targets) {
        std::map<std::string, int> target;
        if (!t.positions.empty()) target["POSITION"] = addPositions(b, t.positions);
        if (!t.normals.empty()) target["NORMAL"] = b.addFloats(t.normals, TINYGLTF_TYPE_VEC3, 3, kArray);
        if (!t.tangents.empty()) target["TANGENT"] = b.addFloats(t.tangents, TINYGLTF_TYPE_VEC3, 3, kArray);
        out.targets.push_back(std::move(target));
    }
    return out;
}

void exportMeshes(ModelBuilder& b, const Scene& scene, const std::string& path) {
    for (const Mesh& mesh : scene.meshes) {
        tinygltf::Mesh out;
        out.name = mesh.name;
        for (const Primitive& p : mesh.primitives) out.primitives.push_back(exportPrimitive(b, p, path));
        for (float w : mesh.weights) out.weights.push_back(w);
        if (!mesh.targetNames.empty()) {
            tinygltf::Value::Array names;
            for (const std::string& n : mesh.targetNames) names.emplace_back(n);
            tinygltf::Value::Object extras;
            extras["targetNames"] = tinygltf::Value(names);
            out.extras = tinygltf::Value(extras);
        }
        b.model.meshes.push_back(std::move(out));
    }
}

// glTF textures are (image, sampler) pairs; one per distinct pair the materials use.
class TextureTable {
  public:
    // `ktx2`: the textures that are KTX2 are written as such (exportTextures) and referenced
    // through KHR_texture_basisu.
    TextureTable(ModelBuilder& b, const Scene& scene, bool ktx2) : b_(b), scene_(scene), ktx2_(ktx2) {}

    template <class Info>
    void fill(const TextureRef& ref, Info& info) {
        if (!ref.valid()) return;
        const int image = ref.texture;
        const auto key =
            std::make_tuple(image, static_cast<int>(ref.sampler.wrapS), static_cast<int>(ref.sampler.wrapT),
                            static_cast<int>(ref.sampler.magFilter), static_cast<int>(ref.sampler.minFilter));
        auto it = textures_.find(key);
        if (it == textures_.end()) {
            tinygltf::Sampler s;
            s.wrapS = static_cast<int>(ref.sampler.wrapS);
            s.wrapT = static_cast<int>(ref.sampler.wrapT);
            s.magFilter = static_cast<int>(ref.sampler.magFilter);
            s.minFilter = static_cast<int>(ref.sampler.minFilter);
            b_.model.samplers.push_back(s);
            tinygltf::Texture t;
            if (ktx2_ && scene_.textures.at(image).compressed) {
                t.extensions["KHR_texture_basisu"] =
                    tinygltf::Value(tinygltf::Value::Object{{"source", tinygltf::Value(image)}});
                usedBasisu = true;
            } else {
                t.source = image;
            }
            t.sampler = static_cast<int>(b_.model.samplers.size()) - 1;
            b_.model.textures.push_back(t);
            it = textures_.emplace(key, static_cast<int>(b_.model.textures.size()) - 1).first;
        }
        info.index = it->second;
        info.texCoord = ref.texCoord;
        if (ref.hasTransform) writeTransform(ref, info);
    }

    bool usedTransform = false;  // some textureInfo carries KHR_texture_transform
    bool usedBasisu = false;     // some texture's image is a KTX2

  private:
    // KHR_texture_transform back as the loader read it: every value written, and the texCoord
    // override with the file's own textureInfo.texCoord as the fallback.
    template <class Info>
    void writeTransform(const TextureRef& ref, Info& info) {
        const auto vec2 = [](glm::vec2 v) {
            return tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(static_cast<double>(v.x)),
                                                          tinygltf::Value(static_cast<double>(v.y))});
        };
        tinygltf::Value::Object ext;
        ext["offset"] = vec2(ref.offset);
        ext["rotation"] = tinygltf::Value(static_cast<double>(ref.rotation));
        ext["scale"] = vec2(ref.transformScale);
        if (ref.texCoordFallback >= 0) {
            ext["texCoord"] = tinygltf::Value(ref.texCoord);
            info.texCoord = ref.texCoordFallback;
        }
        info.extensions["KHR_texture_transform"] = tinygltf::Value(ext);
        usedTransform = true;
    }

    ModelBuilder& b_;
    const Scene& scene_;
    bool ktx2_;
    std::map<std::tuple<int, int, int, int, int>, int> textures_;
};

void exportMaterials(ModelBuilder& b, const Scene& scene, bool ktx2) {
    TextureTable table(b, scene, ktx2);
    bool strength = false;
    for (const Material& m : scene.materials) {
        tinygltf::Material out;
        out.name = m.name;
        auto& pbr = out.pbrMetallicRoughness;
        pbr.baseColorFactor = {m.baseColorFactor.r, m.baseColorFactor.g, m.baseColorFactor.b, m.baseColorFactor.a};
        pbr.metallicFactor = m.metallicFactor;
        pbr.roughnessFactor = m.roughnessFactor;
        table.fill(m.baseColorTexture, pbr.baseColorTexture);
        table.fill(m.metallicRoughnessTexture, pbr.metallicRoughnessTexture);
        table.fill(m.normalTexture, out.normalTexture);
        out.normalTexture.scale = m.normalTexture.scale;
        table.fill(m.occlusionTexture, out.occlusionTexture);
        out.occlusionTexture.strength = m.occlusionTexture.scale;
        table.fill(m.emissiveTexture, out.emissiveTexture);
        out.emissiveFactor = {m.emissiveFactor.r, m.emissiveFactor.g, m.emissiveFactor.b};
        if (m.emissiveStrength != 1.0f) {
            tinygltf::Value::Object ext;
            ext["emissiveStrength"] = tinygltf::Value(static_cast<double>(m.emissiveStrength));
            out.extensions["KHR_materials_emissive_strength"] = tinygltf::Value(ext);
            strength = true;
        }
        out.alphaMode = m.alphaMode == AlphaMode::Mask ? "MASK" : m.alphaMode == AlphaMode::Blend ? "BLEND" : "OPAQUE";
        out.alphaCutoff = m.alphaCutoff;
        out.doubleSided = m.doubleSided;
        if (m.sss) out.extras = tinygltf::Value(tinygltf::Value::Object{{"sss", tinygltf::Value(true)}});
        b.model.materials.push_back(std::move(out));
    }
    if (strength) b.model.extensionsUsed.push_back("KHR_materials_emissive_strength");
    if (table.usedTransform) b.model.extensionsUsed.push_back("KHR_texture_transform");
    if (table.usedBasisu) b.model.extensionsUsed.push_back("KHR_texture_basisu");
}

// The bytes of the base64 text from `from` on (RFC 4648 alphabet, '=' padding): what tinygltf's
// encoder writes, nothing else (its decoder is not in the public header).
std::string decodeBase64(const std::string& text, std::size_t from) {
    std::string out;
    std::uint32_t bits = 0;
    int count = 0;
    for (std::size_t i = from; i < text.size() && text[i] != '='; ++i) {
        const char c = text[i];
        const int v = c >= 'A' && c <= 'Z'   ? c - 'A'
                      : c >= 'a' && c <= 'z' ? c - 'a' + 26
                      : c >= '0' && c <= '9' ? c - '0' + 52
                      : c == '+'             ? 62
                      : c == '/'             ? 63
                                             : -1;
        OHREF_CHECK(v >= 0, "tinygltf writes base64 only");
        bits = (bits << 6) | static_cast<std::uint32_t>(v);
        count += 6;
        if (count >= 8) {
            count -= 8;
            out.push_back(static_cast<char>((bits >> count) & 0xffu));
        }
    }
    return out;
}

// Every image as a PNG in a bufferView of the BIN chunk (glTF 2.0 §3.8.3 image.bufferView with
// mimeType; a data URI inside a GLB is the validator's DATA_URI_GLB). tinygltf encodes the PNG
// (stb_image_write, RGBA8, lossless) into a data URI; its base64 payload is the file.
// One PNG image of texture i (the loop body of exportTextures).
void exportPng(ModelBuilder& b, const Texture& t, std::size_t i, const std::string& path) {
    static const std::string kPngUri = "data:image/png;base64,";
    tinygltf::Image img;
    img.width = t.image.width;
    img.height = t.image.height;
    img.component = 4;
    img.bits = 8;
    img.pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    const auto* p = reinterpret_cast<const unsigned char*>(t.image.pixels.data());
    img.image.assign(p, p + t.image.pixels.size() * sizeof(raster::Rgba8));
    const std::string file = "image.png";
    std::string uri;
    if (img.image.empty() || !tinygltf::WriteImageData(nullptr, &file, &img, true, &uri, nullptr) ||
        uri.rfind(kPngUri, 0) != 0)
        throw InputError(path + ": cannot write: texture " + std::to_string(i) + " (" + t.name +
                         ") could not be encoded as PNG");
    tinygltf::Image out;
    out.name = t.name;
    out.mimeType = "image/png";
    out.bufferView = b.addBytes(decodeBase64(uri, kPngUri.size()));
    b.model.images.push_back(std::move(out));
}

// Every texture in order: with `ktx2`, one that is a KTX2 (Texture::compressed) as its KTX2
// file (writeKtx2 of its blocks, mimeType image/ktx2), every other as PNG.
void exportTextures(ModelBuilder& b, const Scene& scene, const std::string& path, bool ktx2) {
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        const Texture& t = scene.textures[i];
        requireDecoded(t);
        if (!ktx2 || !t.compressed) {
            exportPng(b, t, i, path);
            continue;
        }
        const std::vector<std::uint8_t> file = writeKtx2(t.compressed->format, t.compressed->levels);
        tinygltf::Image out;
        out.name = t.name;
        out.mimeType = "image/ktx2";
        out.bufferView = b.addBytes(std::string(file.begin(), file.end()));
        b.model.images.push_back(std::move(out));
    }
}

void exportNodes(ModelBuilder& b, const Scene& scene) {
    for (const Node& n : scene.nodes) {
        tinygltf::Node out;
        out.name = n.name;
        out.children = n.children;
        for (int k = 0; n.matrix && k < 16; ++k) out.matrix.push_back((*n.matrix)[k / 4][k % 4]);
        if (!n.matrix) {
            out.translation = {n.translation.x, n.translation.y, n.translation.z};
            out.rotation = {n.rotation.x, n.rotation.y, n.rotation.z, n.rotation.w};
            out.scale = {n.scale.x, n.scale.y, n.scale.z};
        }
        out.mesh = n.mesh, out.skin = n.skin;
        for (float w : n.weights) out.weights.push_back(w);
        tinygltf::Value::Object extras;  // lodGroup: the LOD group its mesh is culled with (ref/scene/lod.h)
        if (n.background) extras["background"] = tinygltf::Value(true);
        if (n.lodGroup >= 0) extras["lodGroup"] = tinygltf::Value(n.lodGroup);
        if (!extras.empty()) out.extras = tinygltf::Value(std::move(extras));
        b.model.nodes.push_back(std::move(out));
    }
    tinygltf::Scene s;
    s.nodes = scene.roots;
    b.model.scenes.push_back(s);
    b.model.defaultScene = 0;
}

void exportSkins(ModelBuilder& b, const Scene& scene) {
    for (const Skin& s : scene.skins) {
        tinygltf::Skin out;
        out.name = s.name;
        out.joints = s.joints;
        out.skeleton = s.skeleton;
        out.inverseBindMatrices = b.addFloats(s.inverseBind, TINYGLTF_TYPE_MAT4, 16);
        b.model.skins.push_back(std::move(out));
    }
}

void exportAnimations(ModelBuilder& b, const Scene& scene) {
    static const char* kPaths[] = {"translation", "rotation", "scale", "weights"};
    static const char* kInterp[] = {"LINEAR", "STEP", "CUBICSPLINE"};
    for (const Animation& a : scene.animations) {
        tinygltf::Animation out;
        out.name = a.name;
        std::vector<bool> weights(a.samplers.size(), false);
        for (const AnimationChannel& c : a.channels) {
            tinygltf::AnimationChannel ch;
            ch.sampler = c.sampler;
            ch.target_node = c.node;
            ch.target_path = kPaths[static_cast<int>(c.path)];
            if (c.path == AnimPath::Weights && c.sampler >= 0 && c.sampler < static_cast<int>(weights.size()))
                weights[c.sampler] = true;
            out.channels.push_back(ch);
        }
        for (std::size_t i = 0; i < a.samplers.size(); ++i) {
            const AnimationSampler& s = a.samplers[i];
            tinygltf::AnimationSampler ss;
            ss.input = b.addFloats(s.input, TINYGLTF_TYPE_SCALAR, 1);
            float lo = s.input.empty() ? 0.0f : s.input.front(), hi = s.input.empty() ? 0.0f : s.input.back();
            b.model.accessors[ss.input].minValues = {lo};
            b.model.accessors[ss.input].maxValues = {hi};
            // glTF §3.11: weights outputs are scalars; the others VEC3 or VEC4 (rotation).
            const bool vec = !weights[i] && (s.components == 3 || s.components == 4);
            ss.output = b.addFloats(
                s.output, vec ? (s.components == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4) : TINYGLTF_TYPE_SCALAR,
                vec ? s.components : 1);
            ss.interpolation = kInterp[static_cast<int>(s.interpolation)];
            out.samplers.push_back(ss);
        }
        b.model.animations.push_back(std::move(out));
    }
}

// sameGeometry's bookkeeping: stops at the first difference and remembers where it was.
class Compare {
  public:
    bool ok = true;
    std::string where;

    template <class T, class A>
    void arrays(const std::string& what, const std::vector<T, A>& a, const std::vector<T, A>& b) {
        if (!ok) return;
        if (a.size() != b.size())
            return fail(what + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " elements");
        for (std::size_t i = 0; i < a.size(); ++i)
            if (std::memcmp(&a[i], &b[i], sizeof(T)) != 0)
                return fail(what + ": element " + std::to_string(i) + " differs");
    }
    template <class T>
    void bits(const std::string& what, const T& a, const T& b) {
        if (ok && std::memcmp(&a, &b, sizeof(T)) != 0) fail(what + " differs");
    }
    void equal(const std::string& what, bool same) {
        if (ok && !same) fail(what + " differs");
    }

  private:
    void fail(const std::string& text) {
        ok = false;
        where = text;
    }
};

void compareTextureRef(Compare& c, const std::string& what, const TextureRef& a, const TextureRef& b) {
    c.equal(what + " texture", a.texture == b.texture && a.texCoord == b.texCoord && a.sampler == b.sampler);
    c.bits(what + " scale", a.scale, b.scale);
    c.equal(what + " KHR_texture_transform",
            a.hasTransform == b.hasTransform && a.texCoordFallback == b.texCoordFallback);
    c.bits(what + " transform offset", a.offset, b.offset);
    c.bits(what + " transform rotation", a.rotation, b.rotation);
    c.bits(what + " transform scale", a.transformScale, b.transformScale);
}

void compareMaterial(Compare& c, const std::string& p, const Material& a, const Material& b) {
    c.bits(p + "baseColorFactor", a.baseColorFactor, b.baseColorFactor);
    c.bits(p + "metallicFactor", a.metallicFactor, b.metallicFactor);
    c.bits(p + "roughnessFactor", a.roughnessFactor, b.roughnessFactor);
    c.bits(p + "emissiveFactor", a.emissiveFactor, b.emissiveFactor);
    c.bits(p + "emissiveStrength", a.emissiveStrength, b.emissiveStrength);
    compareTextureRef(c, p + "baseColorTexture", a.baseColorTexture, b.baseColorTexture);
    compareTextureRef(c, p + "metallicRoughnessTexture", a.metallicRoughnessTexture, b.metallicRoughnessTexture);
    compareTextureRef(c, p + "normalTexture", a.normalTexture, b.normalTexture);
    compareTextureRef(c, p + "occlusionTexture", a.occlusionTexture, b.occlusionTexture);
    compareTextureRef(c, p + "emissiveTexture", a.emissiveTexture, b.emissiveTexture);
    c.equal(p + "alphaMode", a.alphaMode == b.alphaMode);
    c.bits(p + "alphaCutoff", a.alphaCutoff, b.alphaCutoff);
    c.equal(p + "doubleSided", a.doubleSided == b.doubleSided);
    c.equal(p + "sss", a.sss == b.sss);
    c.equal(p + "name", a.name == b.name);
}

void comparePrimitive(Compare& c, const std::string& p, const Primitive& a, const Primitive& b) {
    c.arrays(p + "positions", a.positions, b.positions);
    c.arrays(p + "normals", a.normals, b.normals);
    c.arrays(p + "tangents", a.tangents, b.tangents);
    c.arrays(p + "uv0", a.uv0, b.uv0);
    c.arrays(p + "uv1", a.uv1, b.uv1);
    c.arrays(p + "colors", a.colors, b.colors);
    c.arrays(p + "weights", a.weights, b.weights);
    c.arrays(p + "joints", jointsAsSkinned(a), jointsAsSkinned(b));
    c.arrays(p + "indices", a.indices, b.indices);
    c.equal(p + "material", a.material == b.material);
    c.equal(p + "flat normals", a.flatNormals == b.flatNormals);
    c.equal(p + "number of morph targets", a.targets.size() == b.targets.size());
    for (std::size_t t = 0; c.ok && t < a.targets.size(); ++t) {
        const std::string tp = p + "target " + std::to_string(t) + ": ";
        c.arrays(tp + "position deltas", a.targets[t].positions, b.targets[t].positions);
        c.arrays(tp + "normal deltas", a.targets[t].normals, b.targets[t].normals);
        c.arrays(tp + "tangent deltas", a.targets[t].tangents, b.targets[t].tangents);
    }
}

void compareMeshes(Compare& c, const Scene& a, const Scene& b) {
    c.equal("number of meshes", a.meshes.size() == b.meshes.size());
    for (std::size_t m = 0; c.ok && m < a.meshes.size(); ++m) {
        const Mesh &x = a.meshes[m], &y = b.meshes[m];
        const std::string p = "mesh " + std::to_string(m) + ": ";
        c.equal(p + "name", x.name == y.name);
        c.equal(p + "targetNames", x.targetNames == y.targetNames);
        c.arrays(p + "weights", x.weights, y.weights);
        c.equal(p + "targetFacs", x.targetFacs == y.targetFacs);
        c.equal(p + "number of primitives", x.primitives.size() == y.primitives.size());
        for (std::size_t i = 0; c.ok && i < x.primitives.size(); ++i)
            comparePrimitive(c, "mesh " + std::to_string(m) + " primitive " + std::to_string(i) + ": ", x.primitives[i],
                             y.primitives[i]);
    }
}

void compareNodes(Compare& c, const Scene& a, const Scene& b) {
    c.equal("roots", a.roots == b.roots);
    c.equal("number of nodes", a.nodes.size() == b.nodes.size());
    for (std::size_t i = 0; c.ok && i < a.nodes.size(); ++i) {
        const Node &x = a.nodes[i], &y = b.nodes[i];
        const std::string p = "node " + std::to_string(i) + ": ";
        c.equal(p + "name", x.name == y.name);
        c.equal(p + "parent or children", x.parent == y.parent && x.children == y.children);
        c.equal(p + "mesh, skin, background or LOD group",
                x.mesh == y.mesh && x.skin == y.skin && x.background == y.background && x.lodGroup == y.lodGroup);
        c.arrays(p + "weights", x.weights, y.weights);
        c.equal(p + "matrix presence", x.matrix.has_value() == y.matrix.has_value());
        if (x.matrix && y.matrix) c.bits(p + "matrix", *x.matrix, *y.matrix);
        if (!x.matrix && !y.matrix) {
            c.bits(p + "translation", x.translation, y.translation);
            c.bits(p + "rotation", x.rotation, y.rotation);
            c.bits(p + "scale", x.scale, y.scale);
        }
    }
}

void compareRest(Compare& c, const Scene& a, const Scene& b) {
    c.equal("number of skins", a.skins.size() == b.skins.size());
    for (std::size_t i = 0; c.ok && i < a.skins.size(); ++i) {
        const std::string p = "skin " + std::to_string(i) + ": ";
        c.equal(p + "joints or skeleton",
                a.skins[i].joints == b.skins[i].joints && a.skins[i].skeleton == b.skins[i].skeleton);
        c.arrays(p + "inverseBind", a.skins[i].inverseBind, b.skins[i].inverseBind);
    }
    c.equal("number of materials", a.materials.size() == b.materials.size());
    for (std::size_t i = 0; c.ok && i < a.materials.size(); ++i)
        compareMaterial(c, "material " + std::to_string(i) + ": ", a.materials[i], b.materials[i]);
    c.equal("number of textures", a.textures.size() == b.textures.size());
    for (std::size_t i = 0; c.ok && i < a.textures.size(); ++i) {
        const std::string p = "texture " + std::to_string(i) + ": ";
        c.equal(p + "size", a.textures[i].image.width == b.textures[i].image.width &&
                                a.textures[i].image.height == b.textures[i].image.height);
        c.arrays(p + "pixels", a.textures[i].image.pixels, b.textures[i].image.pixels);
    }
    c.equal("number of animations", a.animations.size() == b.animations.size());
    for (std::size_t i = 0; c.ok && i < a.animations.size(); ++i) {
        const Animation &x = a.animations[i], &y = b.animations[i];
        const std::string p = "animation " + std::to_string(i) + ": ";
        c.equal(p + "name", x.name == y.name);
        c.equal(p + "number of samplers", x.samplers.size() == y.samplers.size());
        for (std::size_t s = 0; c.ok && s < x.samplers.size(); ++s) {
            const std::string sp = p + "sampler " + std::to_string(s) + ": ";
            c.arrays(sp + "input", x.samplers[s].input, y.samplers[s].input);
            c.arrays(sp + "output", x.samplers[s].output, y.samplers[s].output);
            c.equal(sp + "components or interpolation", x.samplers[s].components == y.samplers[s].components &&
                                                            x.samplers[s].interpolation == y.samplers[s].interpolation);
        }
        c.equal(p + "number of channels", x.channels.size() == y.channels.size());
        for (std::size_t k = 0; c.ok && k < x.channels.size(); ++k)
            c.equal(p + "channel " + std::to_string(k), x.channels[k].sampler == y.channels[k].sampler &&
                                                            x.channels[k].node == y.channels[k].node &&
                                                            x.channels[k].path == y.channels[k].path);
    }
}

}  // namespace

bool sameGeometry(const Scene& a, const Scene& b, std::string* firstDifference) {
    Compare c;
    compareNodes(c, a, b);
    compareMeshes(c, a, b);
    compareRest(c, a, b);
    if (!c.ok && firstDifference) *firstDifference = c.where;
    return c.ok;
}

void exportGlb(const Scene& sceneIn, const std::string& path, const GlbExportOptions& options) {
    Scene compressed;
    if (options.ktx2) {
        compressed = sceneIn;
        compressSceneTextures(compressed);
    }
    const Scene& scene = options.ktx2 ? compressed : sceneIn;
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
        throw InputError(path + ": cannot write: folder " + parent.string() + " does not exist");
    ModelBuilder b;
    exportTextures(b, scene, path, options.ktx2);
    exportMaterials(b, scene, options.ktx2);
    exportMeshes(b, scene, path);
    exportNodes(b, scene);
    exportSkins(b, scene);
    exportAnimations(b, scene);
    b.model.buffers[0].data.resize((b.model.buffers[0].data.size() + 3) / 4 * 4, 0);
    if (b.model.buffers[0].data.empty()) b.model.buffers.clear();

    tinygltf::TinyGLTF writer;
    std::ostringstream out;
    if (!writer.WriteGltfSceneToStream(&b.model, out, false, true))
        throw InputError(path + ": cannot write: tinygltf could not serialise the scene");
    writeFileAtomic(path, out.str());
}

}  // namespace ohref::ref
