#include "ref/scene/gltf_loader.h"

#include "ref/io/input_file.h"
#include "ref/io/error.h"
#include "ref/scene/gltf_accessor.h"
#include "ref/scene/gltf_files.h"
#include "ref/scene/gltf_material.h"
#include "ref/scene/gltf_meshopt.h"
#include "ref/scene/gltf_mesh.h"
#include "ref/scene/limits.h"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

namespace ohref::ref {

namespace {
bool gAllowOutside = false;
}  // namespace

void setAllowUrisOutsideAssetFolder(bool allow) { gAllowOutside = allow; }
bool allowUrisOutsideAssetFolder() { return gAllowOutside; }

const std::vector<std::string>& supportedGltfExtensions() {
    // EXT_meshopt_compression: decoded into the bufferViews (ref/scene/gltf_meshopt.h).
    // KHR_mesh_quantization needs nothing beyond integer attributes, which gltf_accessor decodes.
    // KHR_texture_basisu: its texture source is read; a KTX2 of BC7/BC5 blocks (what engines
    // ship through it as often as Basis data) is decoded, Basis data loaded without texels
    // (Texture::undecodable), so that what does not shade works and what does is refused.
    // KHR_texture_transform is read on every textureInfo into TextureRef (ref/scene/gltf_material.cpp).
    // MSFT_lod: a node's levels are read into Node::lodLevels; the job picks one (ref/scene/lod.h).
    static const std::vector<std::string> kSupported = {"EXT_meshopt_compression", "KHR_materials_emissive_strength",
                                                        "KHR_mesh_quantization", "KHR_texture_basisu",
                                                        "KHR_texture_transform", "MSFT_lod"};
    return kSupported;
}

namespace {

using gltf::boolExtra;
using gltf::checkIndex;
using gltf::readAccessor;

std::uint32_t readU32(const std::string& bytes, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
}

// The JSON text of a .glb (glTF §4.4), its header and chunk lengths checked against the file;
// `*binLength` is the BIN chunk's length (0 without one).
// `*binAt` is where the chunks after the JSON chunk start.
std::string glbJson(const std::string& file, const std::string& bytes, std::uint64_t* binLength, std::uint64_t* binAt) {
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
    *binAt = std::min(at, length);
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

// Returns each buffer's declared byteLength, and the parsed JSON in `json`.
// Checks every uri (ref/scene/gltf_files.h) and records the files they name in `files`.
std::vector<BufferInfo> preflight(const std::string& file, const std::string& jsonText,
                                  std::vector<std::string>& warnings, gltf::ExternalFiles& files, nlohmann::json& json) {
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
                    gltf::checkUri(file, uri->get<std::string>(), file + ": /buffers/" + std::to_string(buffers.size()) + "/uri",
                                   info.byteLength, files);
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
            gltf::checkUri(file, uri->get<std::string>(), file + ": /images/" + std::to_string(i) + "/uri",
                           std::numeric_limits<std::uint64_t>::max(), files);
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

// The file's bytes with its JSON replaced by `json` (a .glb keeps its chunks after the JSON).
std::string withJson(const std::string& file, const std::string& bytes, bool binary, std::uint64_t binAt, const nlohmann::json& json) {
    std::string text = json.dump();
    if (!binary) return text;
    while (text.size() % 4) text.push_back(' ');
    const std::uint64_t length = std::min<std::uint64_t>(readU32(bytes, 8), bytes.size());
    const std::uint64_t total = 20 + text.size() + (length - binAt);
    if (total > std::numeric_limits<std::uint32_t>::max())
        throw InputError(file + ": grows beyond 4 GiB when its placeholder buffers are marked");
    std::string out = bytes.substr(0, 20);
    const auto put = [&](std::size_t at, std::uint32_t v) { std::memcpy(out.data() + at, &v, 4); };
    put(8, static_cast<std::uint32_t>(total));
    put(12, static_cast<std::uint32_t>(text.size()));
    out += text;
    out.append(bytes, binAt, length - binAt);
    return out;
}

tinygltf::Model parseModel(const std::string& file, std::vector<std::string>& warnings) {
    // A regular file within the limit (ref/io/input_file.h): a FIFO or a device is refused at once.
    std::string bytes = readInputFile(file, kMaxInputFileBytes, "a glTF file");
    const bool binary = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
    std::uint64_t binLength = 0, binAt = 0;
    const std::string jsonText = binary ? glbJson(file, bytes, &binLength, &binAt) : bytes;
    gltf::ExternalFiles files;
    files.file = file;
    nlohmann::json json;
    const std::vector<BufferInfo> buffers = preflight(file, jsonText, warnings, files, json);
    if (binary && !buffers.empty() && !buffers[0].hasUri && buffers[0].byteLength > binLength)
        throw InputError(file + ": truncated: buffer 0 has byteLength " + std::to_string(buffers[0].byteLength) +
                         ", the BIN chunk holds " + std::to_string(binLength) + " bytes");
    // EXT_meshopt_compression: checked on the JSON; its placeholder buffers given a byte of data
    // so that tinygltf accepts them (ref/scene/gltf_meshopt.h).
    const gltf::MeshoptPlan meshopt = gltf::planMeshopt(file, json, binary);
    if (!meshopt.placeholders.empty()) {
        gltf::patchPlaceholders(meshopt, json);
        bytes = withJson(file, bytes, binary, binAt, json);
    }

    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keepImageBytes, nullptr);
    loader.SetFsCallbacks(gltf::fileCallbacks(&files));
    tinygltf::Model model;
    std::string err, warn;
    const std::string baseDir = std::filesystem::path(file).parent_path().string();
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    const bool ok =
        binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, data, static_cast<unsigned>(bytes.size()), baseDir)
               : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()),
                                            baseDir);
    // A file refused while tinygltf read it (an image's is only a warning to tinygltf).
    if (!files.error.empty()) throw InputError(files.error);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
        // tinygltf's own size check on external files: say what it means.
        const bool truncated = err.find("File size mismatch") != std::string::npos;
        throw InputError(file + ": " + (truncated ? "truncated: " : "") +
                         (err.empty() ? std::string("tinygltf could not parse the file") : err));
    }
    // A buffer shorter than its byteLength is a truncated .bin, data URI or BIN chunk.
    for (std::size_t i = 0; i < model.buffers.size() && i < buffers.size(); ++i)
        if (model.buffers[i].data.size() < buffers[i].byteLength &&
            std::find(meshopt.placeholders.begin(), meshopt.placeholders.end(), static_cast<int>(i)) == meshopt.placeholders.end())
            throw InputError(file + ": truncated: buffer " + std::to_string(i) + " (\"" +
                             (model.buffers[i].uri.rfind("data:", 0) == 0 ? "data URI" : model.buffers[i].uri) +
                             "\") has " + std::to_string(model.buffers[i].data.size()) + " bytes, its byteLength is " +
                             std::to_string(buffers[i].byteLength));
    gltf::decodeMeshopt(file, meshopt, model);
    return model;
}

// MSFT_lod levels: existing nodes other than the group's, outside every hierarchy (no parent, as
// the extension's level nodes are), without levels of their own, each in one group only.
void checkLodLevels(const std::string& file, const Scene& scene) {
    std::vector<int> groupOf(scene.nodes.size(), -1);
    for (std::size_t g = 0; g < scene.nodes.size(); ++g)
        for (std::size_t k = 0; k < scene.nodes[g].lodLevels.size(); ++k) {
            const int id = scene.nodes[g].lodLevels[k];
            const std::string place = file + ": node " + std::to_string(g) + ": extensions.MSFT_lod.ids[" + std::to_string(k) + "]";
            checkIndex(id, scene.nodes, place, "node");
            if (id == static_cast<int>(g)) throw InputError(place + ": names the node itself");
            const Node& level = scene.nodes[id];
            if (level.parent >= 0)
                throw InputError(place + ": node " + std::to_string(id) + " is a child of node " + std::to_string(level.parent) +
                                 " (a level of detail must be outside every hierarchy)");
            if (!level.lodLevels.empty())
                throw InputError(place + ": node " + std::to_string(id) + " has levels of detail of its own");
            if (groupOf[id] >= 0)
                throw InputError(place + ": node " + std::to_string(id) + " is already a level of node " + std::to_string(groupOf[id]));
            groupOf[id] = static_cast<int>(g);
        }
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
        if (!src.weights.empty()) {
            // glTF 2.0 §5.25: node.weights needs a mesh, one weight per morph target.
            const std::size_t targets =
                src.mesh >= 0 ? scene.meshes[src.mesh].targetFacs.size() : 0;
            if (src.weights.size() != targets)
                throw InputError(place + ": weights: " + std::to_string(src.weights.size()) + " weights for " +
                                 (src.mesh >= 0 ? std::to_string(targets) + " morph targets of mesh " + std::to_string(src.mesh)
                                                : std::string("a node without a mesh")));
            for (double w : src.weights) {
                if (!std::isfinite(static_cast<float>(w))) throw InputError(place + ": weights: not a finite float: " + std::to_string(w));
                n.weights.push_back(static_cast<float>(w));
            }
        }
        n.background = boolExtra(src.extras, "background", place);
        if (src.extras.IsObject() && src.extras.Has("lodGroup")) {
            // What the export writes for a selected level of detail (ref/scene/lod.h): the group's node.
            const tinygltf::Value& g = src.extras.Get("lodGroup");
            const int group = g.IsInt() || g.IsNumber() ? g.GetNumberAsInt() : -1;
            if (group < 0 || group >= static_cast<int>(model.nodes.size()) || (g.IsNumber() && g.GetNumberAsDouble() != group))
                throw InputError(place + ": extras.lodGroup: expected a node index");
            n.lodGroup = group;
        }
        if (const auto lod = src.extensions.find("MSFT_lod"); lod != src.extensions.end()) {
            const tinygltf::Value& ids = lod->second.Get("ids");
            if (!ids.IsArray()) throw InputError(place + ": extensions.MSFT_lod.ids: expected an array of node indices");
            for (std::size_t k = 0; k < ids.ArrayLen(); ++k) {
                const tinygltf::Value& id = ids.Get(static_cast<int>(k));
                if (!id.IsNumber() && !id.IsInt())
                    throw InputError(place + ": extensions.MSFT_lod.ids[" + std::to_string(k) + "]: expected a node index");
                n.lodLevels.push_back(id.GetNumberAsInt());
            }
        }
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
    checkLodLevels(file, scene);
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

// glTF 2.0's animation sampler outputs: translation and scale float; rotation and weights float
// or a normalized BYTE, UNSIGNED_BYTE, SHORT or UNSIGNED_SHORT (decoded by gltf_accessor as
// max(c/127, -1), c/255, max(c/32767, -1), c/65535). KHR_mesh_quantization adds none.
void checkOutputType(const tinygltf::Model& model, int accessor, AnimPath path, const std::string& place) {
    const tinygltf::Accessor& a = model.accessors[accessor];
    if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) return;
    const bool small = a.componentType >= TINYGLTF_COMPONENT_TYPE_BYTE && a.componentType <= TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    const bool rotationOrWeights = path == AnimPath::Rotation || path == AnimPath::Weights;
    if (rotationOrWeights && small && a.normalized) return;
    const std::string what = rotationOrWeights ? (path == AnimPath::Rotation ? "rotation" : "weights") : "translation or scale";
    throw InputError(place + ": accessor " + std::to_string(accessor) + " (animation output): componentType " +
                     std::to_string(a.componentType) + (a.normalized ? " normalized" : "") + ": a " + what + " output " +
                     (rotationOrWeights ? "is float or a normalized BYTE, UNSIGNED_BYTE, SHORT or UNSIGNED_SHORT"
                                        : "is float"));
}

void convertAnimation(const tinygltf::Model& model, int index, const std::string& file, Scene& scene,
                      std::vector<std::string>& warnings) {
    const tinygltf::Animation& src = model.animations[index];
    const std::string place = file + ": animation " + std::to_string(index) + " (\"" + src.name + "\")";
    Animation anim;
    anim.name = src.name;
    std::vector<int> components(src.samplers.size(), 0);
    std::vector<int> pathOf(src.samplers.size(), -1);  // the AnimPath of a channel using the sampler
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
        pathOf[ch.sampler] = static_cast<int>(out.path);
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
        if (pathOf[s] >= 0) checkOutputType(model, ss.output, static_cast<AnimPath>(pathOf[s]), splace);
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

LoadResult loadGltf(const std::string& path, const GltfLoadOptions& options) {
    LoadResult result;
    Scene& scene = result.scene;
    scene.source = path;
    const tinygltf::Model model = parseModel(path, result.warnings);
    gltf::decodeImages(model, path, scene);
    for (std::size_t i = 0; i < model.materials.size(); ++i)
        scene.materials.push_back(gltf::convertMaterial(model, static_cast<int>(i), path, result.warnings));
    std::vector<gltf::ConvertedMesh> meshes;
    for (std::size_t i = 0; i < model.meshes.size(); ++i) {
        meshes.push_back(gltf::convertMesh(model, static_cast<int>(i), path, options, result.warnings));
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
