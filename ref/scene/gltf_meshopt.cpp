#include "ref/scene/gltf_meshopt.h"

#include "ref/io/error.h"
#include "ref/scene/limits.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cstdio>

namespace ohref::ref::gltf {

namespace {

constexpr const char* kExt = "EXT_meshopt_compression";

// The place of bufferView `i`'s extension object in errors.
std::string extPlace(const std::string& file, std::size_t i) {
    return file + ": /bufferViews/" + std::to_string(i) + "/extensions/" + kExt;
}

// A non-negative integer member; `fallback` when absent and not required.
std::uint64_t unsignedMember(const nlohmann::json& o, const char* key, bool required, std::uint64_t fallback,
                             const std::string& place) {
    const auto it = o.find(key);
    if (it == o.end()) {
        if (required) throw InputError(place + ": " + key + " is missing");
        return fallback;
    }
    if (!it->is_number_unsigned()) throw InputError(place + ": " + key + ": expected a non-negative integer, got " + it->dump());
    return it->get<std::uint64_t>();
}

MeshoptMode modeOf(const nlohmann::json& ext, const std::string& place) {
    const auto it = ext.find("mode");
    if (it == ext.end()) throw InputError(place + ": mode is missing");
    if (it->is_string()) {
        const std::string m = it->get<std::string>();
        if (m == "ATTRIBUTES") return MeshoptMode::Attributes;
        if (m == "TRIANGLES") return MeshoptMode::Triangles;
        if (m == "INDICES") return MeshoptMode::Indices;
    }
    throw InputError(place + ": mode " + it->dump() + " is not \"ATTRIBUTES\", \"TRIANGLES\" or \"INDICES\"");
}

MeshoptFilter filterOf(const nlohmann::json& ext, const std::string& place) {
    const auto it = ext.find("filter");
    if (it == ext.end()) return MeshoptFilter::None;
    if (it->is_string()) {
        const std::string f = it->get<std::string>();
        if (f == "NONE") return MeshoptFilter::None;
        if (f == "OCTAHEDRAL") return MeshoptFilter::Octahedral;
        if (f == "QUATERNION") return MeshoptFilter::Quaternion;
        if (f == "EXPONENTIAL") return MeshoptFilter::Exponential;
    }
    throw InputError(place + ": filter " + it->dump() + " is not \"NONE\", \"OCTAHEDRAL\", \"QUATERNION\" or \"EXPONENTIAL\"");
}

const char* modeName(MeshoptMode m) {
    return m == MeshoptMode::Attributes ? "ATTRIBUTES" : m == MeshoptMode::Triangles ? "TRIANGLES" : "INDICES";
}

// The extension's validity rules on mode, filter, byteStride and count. The decoder asserts
// most of them, so none may reach it unchecked.
void checkLayout(const MeshoptView& v, const std::string& place) {
    const std::string stride = "byteStride " + std::to_string(v.byteStride);
    if (v.mode == MeshoptMode::Attributes) {
        if (v.byteStride == 0 || v.byteStride > 256 || v.byteStride % 4 != 0)
            throw InputError(place + ": " + stride + ": ATTRIBUTES needs a multiple of 4 from 4 to 256");
    } else {
        if (v.byteStride != 2 && v.byteStride != 4)
            throw InputError(place + ": " + stride + ": " + modeName(v.mode) + " needs 2 or 4");
        if (v.filter != MeshoptFilter::None)
            throw InputError(place + ": " + modeName(v.mode) + " takes no filter");
        if (v.mode == MeshoptMode::Triangles && v.count % 3 != 0)
            throw InputError(place + ": count " + std::to_string(v.count) + ": TRIANGLES needs a multiple of 3");
    }
    if (v.filter == MeshoptFilter::Octahedral && v.byteStride != 4 && v.byteStride != 8)
        throw InputError(place + ": " + stride + ": the OCTAHEDRAL filter needs 4 or 8");
    if (v.filter == MeshoptFilter::Quaternion && v.byteStride != 8)
        throw InputError(place + ": " + stride + ": the QUATERNION filter needs 8");
    // EXPONENTIAL needs a multiple of 4, which ATTRIBUTES already asks.
}

struct BufferFacts {
    std::uint64_t byteLength = 0;
    bool hasUri = false, fallback = false;
};

std::vector<BufferFacts> bufferFacts(const nlohmann::json& gltf) {
    std::vector<BufferFacts> out;
    if (const auto it = gltf.find("buffers"); it != gltf.end() && it->is_array())
        for (const auto& b : *it) {
            BufferFacts f;
            if (b.is_object()) {
                if (const auto len = b.find("byteLength"); len != b.end() && len->is_number_unsigned())
                    f.byteLength = len->get<std::uint64_t>();
                f.hasUri = b.contains("uri");
                const auto ext = b.find("extensions");
                if (ext != b.end() && ext->is_object())
                    if (const auto m = ext->find(kExt); m != ext->end() && m->is_object())
                        if (const auto fb = m->find("fallback"); fb != m->end() && fb->is_boolean()) f.fallback = fb->get<bool>();
            }
            out.push_back(f);
        }
    return out;
}

int bufferIndex(std::uint64_t index, std::size_t buffers, const std::string& place, const char* what) {
    if (index >= buffers)
        throw InputError(place + ": " + what + " " + std::to_string(index) + " does not exist (" + std::to_string(buffers) +
                         " buffers)");
    return static_cast<int>(index);
}

}  // namespace

MeshoptPlan planMeshopt(const std::string& file, const nlohmann::json& gltf, bool binary) {
    MeshoptPlan plan;
    const auto views = gltf.find("bufferViews");
    if (views == gltf.end() || !views->is_array()) return plan;
    const std::vector<BufferFacts> buffers = bufferFacts(gltf);
    std::vector<bool> compressed(views->size(), false);
    std::uint64_t decodedBytes = 0;
    for (std::size_t i = 0; i < views->size(); ++i) {
        const nlohmann::json& bv = (*views)[i];
        if (!bv.is_object()) continue;
        const auto exts = bv.find("extensions");
        if (exts == bv.end() || !exts->is_object()) continue;
        const auto e = exts->find(kExt);
        if (e == exts->end()) continue;
        const std::string place = extPlace(file, i);
        if (!e->is_object()) throw InputError(place + ": expected an object");
        compressed[i] = true;
        MeshoptView v;
        v.view = static_cast<int>(i);
        v.source = bufferIndex(unsignedMember(*e, "buffer", true, 0, place), buffers.size(), place, "buffer");
        v.sourceOffset = unsignedMember(*e, "byteOffset", false, 0, place);
        v.sourceLength = unsignedMember(*e, "byteLength", true, 0, place);
        v.byteStride = unsignedMember(*e, "byteStride", true, 0, place);
        v.count = unsignedMember(*e, "count", true, 0, place);
        v.mode = modeOf(*e, place);
        v.filter = filterOf(*e, place);
        checkLayout(v, place);
        // Sizes before ranges: count × byteStride must not overflow, nor pass the limit.
        if (v.count > (kMaxMeshoptDecodedBytes - decodedBytes) / v.byteStride)
            throw InputError(place + ": count " + std::to_string(v.count) + " × byteStride " + std::to_string(v.byteStride) +
                             " takes the file's decoded bytes above the limit of " + std::to_string(kMaxMeshoptDecodedBytes) +
                             " (docs/scene.md \"Limits\")");
        const std::uint64_t decoded = v.count * v.byteStride;
        decodedBytes += decoded;
        // The compressed range, within its buffer's byteLength (the bytes read are checked again
        // in decodeMeshopt).
        const BufferFacts& src = buffers[v.source];
        if (v.sourceOffset > src.byteLength || v.sourceLength > src.byteLength - v.sourceOffset)
            throw InputError(place + ": bytes " + std::to_string(v.sourceOffset) + " + " + std::to_string(v.sourceLength) +
                             " lie beyond buffer " + std::to_string(v.source) + " (byteLength " +
                             std::to_string(src.byteLength) + ")");
        // The bufferView itself: where the decoded bytes go.
        const std::string parent = file + ": /bufferViews/" + std::to_string(i);
        v.target = bufferIndex(unsignedMember(bv, "buffer", true, 0, parent), buffers.size(), parent, "buffer");
        v.targetOffset = unsignedMember(bv, "byteOffset", false, 0, parent);
        const std::uint64_t length = unsignedMember(bv, "byteLength", true, 0, parent);
        if (length != decoded)
            throw InputError(place + ": count " + std::to_string(v.count) + " × byteStride " + std::to_string(v.byteStride) +
                             " = " + std::to_string(decoded) + " bytes, the bufferView's byteLength is " + std::to_string(length));
        if (bv.contains("byteStride") && unsignedMember(bv, "byteStride", false, 0, parent) != v.byteStride)
            throw InputError(place + ": byteStride " + std::to_string(v.byteStride) + " differs from the bufferView's " +
                             bv["byteStride"].dump());
        const BufferFacts& dst = buffers[v.target];
        if (v.targetOffset > dst.byteLength || decoded > dst.byteLength - v.targetOffset)
            throw InputError(parent + ": bytes " + std::to_string(v.targetOffset) + " + " + std::to_string(decoded) +
                             " lie beyond buffer " + std::to_string(v.target) + " (byteLength " +
                             std::to_string(dst.byteLength) + ")");
        plan.views.push_back(v);
    }
    // Placeholders: buffers without uri (other than a .glb's BIN chunk, buffer 0) that are marked
    // fallback or receive compressed views.
    std::vector<bool> placeholder(buffers.size(), false);
    for (std::size_t b = 0; b < buffers.size(); ++b)
        placeholder[b] = !buffers[b].hasUri && !(binary && b == 0) && buffers[b].fallback;
    for (const MeshoptView& v : plan.views)
        if (!buffers[v.target].hasUri && !(binary && v.target == 0)) placeholder[v.target] = true;
    std::uint64_t placeholderBytes = 0;
    for (std::size_t b = 0; b < buffers.size(); ++b) {
        if (!placeholder[b]) continue;
        placeholderBytes += buffers[b].byteLength;
        if (buffers[b].byteLength > kMaxMeshoptDecodedBytes || placeholderBytes > kMaxMeshoptDecodedBytes)
            throw InputError(file + ": /buffers/" + std::to_string(b) + ": byteLength " + std::to_string(buffers[b].byteLength) +
                             " of a buffer filled from EXT_meshopt_compression views takes them above the limit of " +
                             std::to_string(kMaxMeshoptDecodedBytes) + " (docs/scene.md \"Limits\")");
        plan.placeholders.push_back(static_cast<int>(b));
        plan.placeholderLengths.push_back(buffers[b].byteLength);
    }
    // A placeholder has no bytes but those decoded into it: nothing may read it otherwise.
    for (const MeshoptView& v : plan.views)
        if (placeholder[v.source])
            throw InputError(extPlace(file, v.view) + ": buffer " + std::to_string(v.source) +
                             " holds no data (a fallback buffer without uri): the compressed bytes cannot be there");
    for (std::size_t i = 0; i < views->size(); ++i) {
        const nlohmann::json& bv = (*views)[i];
        if (compressed[i] || !bv.is_object()) continue;
        const auto b = bv.find("buffer");
        if (b != bv.end() && b->is_number_unsigned() && b->get<std::uint64_t>() < buffers.size() &&
            placeholder[b->get<std::uint64_t>()])
            throw InputError(file + ": /bufferViews/" + std::to_string(i) + ": reads buffer " + b->dump() +
                             ", which holds no data (a fallback buffer without uri), without " + kExt);
    }
    return plan;
}

void patchPlaceholders(const MeshoptPlan& plan, nlohmann::json& gltf) {
    for (int b : plan.placeholders) {
        nlohmann::json& buffer = gltf["buffers"][b];
        buffer["byteLength"] = 1;
        buffer["uri"] = "data:application/octet-stream;base64,AA==";
    }
}

void decodeMeshoptStream(const MeshoptView& v, const unsigned char* data, std::uint64_t size, unsigned char* out,
                         const std::string& where) {
    const std::size_t count = static_cast<std::size_t>(v.count), stride = static_cast<std::size_t>(v.byteStride);
    if (count == 0) return;  // nothing to produce (and `out` may be null)
    int rc = 0;
    switch (v.mode) {
        case MeshoptMode::Attributes: rc = meshopt_decodeVertexBuffer(out, count, stride, data, size); break;
        case MeshoptMode::Triangles: rc = meshopt_decodeIndexBuffer(out, count, stride, data, size); break;
        case MeshoptMode::Indices: rc = meshopt_decodeIndexSequence(out, count, stride, data, size); break;
    }
    if (rc != 0) {
        char header[8];
        std::snprintf(header, sizeof header, "0x%02x", size > 0 ? data[0] : 0);
        throw InputError(where + ": the " + modeName(v.mode) + " stream (" + std::to_string(size) + " bytes, header byte " +
                         (size > 0 ? header : "none") + ") does not decode to " + std::to_string(v.count) + " elements of " +
                         std::to_string(v.byteStride) + " bytes (libmeshoptimizer error " + std::to_string(rc) +
                         "): the stream is corrupt or truncated, or of a bitstream version this decoder does not read");
    }
    switch (v.filter) {
        case MeshoptFilter::None: break;
        case MeshoptFilter::Octahedral: meshopt_decodeFilterOct(out, count, stride); break;
        case MeshoptFilter::Quaternion: meshopt_decodeFilterQuat(out, count, stride); break;
        case MeshoptFilter::Exponential: meshopt_decodeFilterExp(out, count, stride); break;
    }
}

void decodeMeshopt(const std::string& file, const MeshoptPlan& plan, tinygltf::Model& model) {
    std::vector<bool> placeholder(model.buffers.size(), false);
    for (std::size_t k = 0; k < plan.placeholders.size(); ++k) placeholder[plan.placeholders[k]] = true;
    // Views into buffers with data of their own are decoded aside and written after all are
    // decoded, so that no view's compressed bytes are overwritten before they are read.
    struct Pending {
        const MeshoptView* view;
        std::vector<unsigned char> bytes;
    };
    std::vector<Pending> pending;
    for (std::size_t k = 0; k < plan.placeholders.size(); ++k) {
        tinygltf::Buffer& b = model.buffers[plan.placeholders[k]];
        b.data.assign(static_cast<std::size_t>(plan.placeholderLengths[k]), 0);
        b.uri.clear();
    }
    for (const MeshoptView& v : plan.views) {
        const std::string place = extPlace(file, v.view);
        const std::vector<unsigned char>& src = model.buffers[v.source].data;
        if (v.sourceOffset > src.size() || v.sourceLength > src.size() - v.sourceOffset)
            throw InputError(place + ": bytes " + std::to_string(v.sourceOffset) + " + " + std::to_string(v.sourceLength) +
                             " lie beyond buffer " + std::to_string(v.source) + " (" + std::to_string(src.size()) +
                             " bytes read)");
        std::vector<unsigned char>& dst = model.buffers[v.target].data;
        const std::uint64_t decoded = v.count * v.byteStride;
        if (v.targetOffset > dst.size() || decoded > dst.size() - v.targetOffset)
            throw InputError(place + ": the decoded bytes " + std::to_string(v.targetOffset) + " + " + std::to_string(decoded) +
                             " lie beyond buffer " + std::to_string(v.target) + " (" + std::to_string(dst.size()) +
                             " bytes)");
        const unsigned char* in = src.data() + v.sourceOffset;
        if (placeholder[v.target]) {
            decodeMeshoptStream(v, in, v.sourceLength, dst.data() + v.targetOffset, place);
        } else {
            Pending p{&v, std::vector<unsigned char>(static_cast<std::size_t>(decoded))};
            decodeMeshoptStream(v, in, v.sourceLength, p.bytes.data(), place);
            pending.push_back(std::move(p));
        }
    }
    for (const Pending& p : pending)
        std::copy(p.bytes.begin(), p.bytes.end(),
                  model.buffers[p.view->target].data.begin() + static_cast<std::ptrdiff_t>(p.view->targetOffset));
}

}  // namespace ohref::ref::gltf
