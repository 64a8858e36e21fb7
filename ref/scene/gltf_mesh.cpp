#include "ref/scene/gltf_mesh.h"

#include "ref/io/error.h"
#include "ref/scene/facs.h"
#include "ref/scene/gltf_accessor.h"
#include "ref/scene/tangents.h"

#include <array>
#include <cmath>
#include <cstdio>

namespace ohref::ref::gltf {

namespace {

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f", v);
    return buf;
}

template <class Vec, int N>
std::vector<Vec> toVecs(const AccessorValues& a) {
    std::vector<Vec> out(a.count);
    for (int i = 0; i < a.count; ++i)
        for (int c = 0; c < N; ++c) out[i][c] = static_cast<float>(a.values[static_cast<std::size_t>(i) * N + c]);
    return out;
}

// Reads attribute `name` of `attrs` as N-vectors, checking it has `vertexCount` elements.
// Returns false when the attribute is absent.
template <class Vec, int N>
bool readAttribute(const tinygltf::Model& model, const std::map<std::string, int>& attrs, const std::string& name,
                   int vertexCount, const std::string& file, const std::string& place, std::vector<Vec>* out) {
    const auto it = attrs.find(name);
    if (it == attrs.end()) return false;
    const AccessorValues a = readAccessor(model, it->second, file, name, N);
    if (a.count != vertexCount)
        throw InputError(place + ": accessor " + std::to_string(it->second) + " (" + name + "): has " +
                         std::to_string(a.count) + " elements, POSITION has " + std::to_string(vertexCount));
    *out = toVecs<Vec, N>(a);
    return true;
}

// glTF §3.7.2.1 primitive modes 4, 5, 6 as a triangle list; strips keep their winding.
std::vector<std::uint32_t> toTriangleList(int mode, const std::vector<std::uint32_t>& in, const std::string& place) {
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (in.size() % 3 != 0)
            throw InputError(place + ": TRIANGLES with " + std::to_string(in.size()) + " indices, not a multiple of 3");
        return in;
    }
    std::vector<std::uint32_t> out;
    for (std::size_t i = 0; i + 2 < in.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
            out.insert(out.end(), {in[i], in[i + 1 + i % 2], in[i + 2 - i % 2]});
        else
            out.insert(out.end(), {in[i + 1], in[i + 2], in[0]});
    }
    return out;
}

template <class T>
void unindexArray(std::vector<T>& a, const std::vector<std::uint32_t>& indices) {
    if (a.empty()) return;
    std::vector<T> out(indices.size());
    for (std::size_t i = 0; i < indices.size(); ++i) out[i] = a[indices[i]];
    a = std::move(out);
}

// glTF §3.7.2.1: "When normals are not specified, client implementations MUST calculate flat
// normals". Every triangle gets its own three vertices carrying normalize(e1 × e2); a
// zero-area triangle gets +Z (any unit vector would do, it covers no pixel).
void makeFlatNormals(Primitive& p) {
    unindexArray(p.positions, p.indices);
    unindexArray(p.tangents, p.indices);
    unindexArray(p.uv0, p.indices);
    unindexArray(p.uv1, p.indices);
    unindexArray(p.colors, p.indices);
    unindexArray(p.joints, p.indices);
    unindexArray(p.weights, p.indices);
    for (MorphTarget& t : p.targets) {
        unindexArray(t.positions, p.indices);
        unindexArray(t.normals, p.indices);
        unindexArray(t.tangents, p.indices);
    }
    p.normals.resize(p.positions.size());
    for (std::size_t i = 0; i < p.positions.size(); i += 3) {
        const glm::vec3 n = glm::cross(p.positions[i + 1] - p.positions[i], p.positions[i + 2] - p.positions[i]);
        const float len = glm::length(n);
        const glm::vec3 unit = len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0, 0, 1);
        p.normals[i] = p.normals[i + 1] = p.normals[i + 2] = unit;
    }
    for (std::size_t i = 0; i < p.indices.size(); ++i) p.indices[i] = static_cast<std::uint32_t>(i);
    p.flatNormals = true;  // the posed normals are the posed faces' (ref/pose/skinning.h)
}

// glTF 2.0 §3.7.3.3 (skinned mesh attributes): a vertex's weights must sum to one. A vertex whose
// WEIGHTS_0 sum is off 1 by more than kWeightSumTolerance is normalised, w / sum (each component
// divided by the sum ((x + y) + z) + w), unless `normalize` is false; vertices within the
// tolerance are kept bit for bit, and a vertex whose sum is not positive is kept (it has no
// direction to scale). One warning per primitive says how many were off (docs/scene.md).
void normaliseWeights(Primitive& p, bool normalize, const std::string& place, std::vector<std::string>& warnings) {
    int bad = 0, first = -1, zero = 0;
    float firstSum = 0.0f, worstSum = 1.0f;
    for (std::size_t v = 0; v < p.weights.size(); ++v) {
        glm::vec4& w = p.weights[v];
        const float sum = ((w.x + w.y) + w.z) + w.w;
        if (std::fabs(sum - 1.0f) <= kWeightSumTolerance) continue;
        if (bad++ == 0) first = static_cast<int>(v), firstSum = sum;
        if (std::fabs(sum - 1.0f) > std::fabs(worstSum - 1.0f)) worstSum = sum;
        if (!(sum > 0.0f) || !std::isfinite(sum)) {
            ++zero;
            continue;
        }
        if (normalize) w = glm::vec4(w.x / sum, w.y / sum, w.z / sum, w.w / sum);
    }
    if (bad == 0) return;
    std::string what = place + ": " + std::to_string(bad) + " of " + std::to_string(p.weights.size()) +
                       " vertices have WEIGHTS_0 not summing to 1 ± 1e-3 (first: vertex " + std::to_string(first) +
                       ", sum " + fmt(firstSum) + "; furthest: sum " + fmt(worstSum) + "): ";
    if (normalize)
        what += "normalised to w / sum";
    else
        what += "used as given (skinning.normalizeWeights is false)";
    if (zero > 0) what += "; " + std::to_string(zero) + " with a sum that is not positive kept as given";
    warnings.push_back(what);
}

void readTargets(const tinygltf::Model& model, const tinygltf::Primitive& src, int n, const std::string& file,
                 const std::string& place, Primitive& p) {
    for (std::size_t t = 0; t < src.targets.size(); ++t) {
        MorphTarget target;
        const std::string tp = place + ": target " + std::to_string(t);
        readAttribute<glm::vec3, 3>(model, src.targets[t], "POSITION", n, file, tp, &target.positions);
        readAttribute<glm::vec3, 3>(model, src.targets[t], "NORMAL", n, file, tp, &target.normals);
        readAttribute<glm::vec3, 3>(model, src.targets[t], "TANGENT", n, file, tp, &target.tangents);
        p.targets.push_back(std::move(target));
    }
}

std::vector<std::uint32_t> readIndices(const tinygltf::Model& model, const tinygltf::Primitive& src, int n,
                                       const std::string& file) {
    std::vector<std::uint32_t> indices;
    if (src.indices < 0) {
        for (int i = 0; i < n; ++i) indices.push_back(static_cast<std::uint32_t>(i));
        return indices;
    }
    const AccessorValues a = readAccessor(model, src.indices, file, "indices", 1);
    const std::string where = file + ": accessor " + std::to_string(src.indices) + " (indices)";
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        throw InputError(where + ": componentType " + std::to_string(a.componentType) + " is not an unsigned integer");
    indices.reserve(a.values.size());
    for (double v : a.values) {
        if (v >= n)
            throw InputError(where + ": index " + std::to_string(static_cast<std::uint64_t>(v)) +
                             " exceeds vertex count (" + std::to_string(n) + ")");
        indices.push_back(static_cast<std::uint32_t>(v));
    }
    return indices;
}

Primitive convertPrimitive(const tinygltf::Model& model, const tinygltf::Primitive& src, const std::string& file,
                           const std::string& place, const GltfLoadOptions& options, std::vector<std::string>& warnings,
                           int* jointsAccessor) {
    Primitive p;
    const auto pos = src.attributes.find("POSITION");
    if (pos == src.attributes.end()) throw InputError(place + ": has no POSITION attribute");
    p.positions = toVecs<glm::vec3, 3>(readAccessor(model, pos->second, file, "POSITION", 3));
    const int n = static_cast<int>(p.positions.size());
    for (int v = 0; v < n; ++v) {
        const glm::vec3& q = p.positions[v];
        if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
            throw InputError(place + ": accessor " + std::to_string(pos->second) + " (POSITION): vertex " +
                             std::to_string(v) + " is not finite (" + std::to_string(q.x) + ", " + std::to_string(q.y) +
                             ", " + std::to_string(q.z) + ")");
    }
    const bool hasNormals = readAttribute<glm::vec3, 3>(model, src.attributes, "NORMAL", n, file, place, &p.normals);
    const bool hasTangents = readAttribute<glm::vec4, 4>(model, src.attributes, "TANGENT", n, file, place, &p.tangents);
    if (!readAttribute<glm::vec2, 2>(model, src.attributes, "TEXCOORD_0", n, file, place, &p.uv0))
        p.uv0.assign(n, glm::vec2(0.0f));
    readAttribute<glm::vec2, 2>(model, src.attributes, "TEXCOORD_1", n, file, place, &p.uv1);
    if (const auto c = src.attributes.find("COLOR_0"); c != src.attributes.end()) {
        const AccessorValues a = readAccessor(model, c->second, file, "COLOR_0");
        if (a.count != n || (a.components != 3 && a.components != 4))
            throw InputError(place + ": accessor " + std::to_string(c->second) +
                             " (COLOR_0): expected VEC3 or VEC4 with one element per vertex");
        p.colors.resize(n);
        for (int v = 0; v < n; ++v)
            for (int k = 0; k < 4; ++k)
                p.colors[v][k] = k < a.components
                                     ? static_cast<float>(a.values[static_cast<std::size_t>(v) * a.components + k])
                                     : 1.0f;
    }
    if (const auto j = src.attributes.find("JOINTS_0"); j != src.attributes.end()) {
        const AccessorValues a = readAccessor(model, j->second, file, "JOINTS_0", 4);
        if (a.count != n)
            throw InputError(place + ": accessor " + std::to_string(j->second) +
                             " (JOINTS_0): count differs from POSITION");
        if (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            throw InputError(file + ": accessor " + std::to_string(j->second) + " (JOINTS_0): componentType " +
                             std::to_string(a.componentType) + " is not an unsigned integer");
        p.joints.resize(n);
        for (int v = 0; v < n; ++v)
            for (int k = 0; k < 4; ++k)
                p.joints[v][k] = static_cast<std::uint32_t>(a.values[static_cast<std::size_t>(v) * 4 + k]);
        *jointsAccessor = j->second;
    }
    readAttribute<glm::vec4, 4>(model, src.attributes, "WEIGHTS_0", n, file, place, &p.weights);
    normaliseWeights(p, options.normalizeWeights, place, warnings);
    p.indices = toTriangleList(src.mode, readIndices(model, src, n, file), place);
    readTargets(model, src, n, file, place, p);
    p.material = src.material;

    if (!hasNormals) makeFlatNormals(p);
    if (!hasTangents) p.tangents = generateTangents(p.positions, p.normals, p.uv0, p.indices);
    return p;
}

std::vector<std::string> targetNamesOf(const tinygltf::Mesh& mesh, const std::string& place) {
    const tinygltf::Value* names = nullptr;
    if (mesh.extras.IsObject() && mesh.extras.Has("targetNames"))
        names = &mesh.extras.Get("targetNames");
    else if (!mesh.primitives.empty() && mesh.primitives[0].extras.IsObject() &&
             mesh.primitives[0].extras.Has("targetNames"))
        names = &mesh.primitives[0].extras.Get("targetNames");
    std::vector<std::string> out;
    if (!names) return out;
    if (!names->IsArray()) throw InputError(place + ": extras.targetNames: expected an array of strings");
    for (std::size_t i = 0; i < names->ArrayLen(); ++i) {
        if (!names->Get(static_cast<int>(i)).IsString())
            throw InputError(place + ": extras.targetNames[" + std::to_string(i) + "]: expected a string");
        out.push_back(names->Get(static_cast<int>(i)).Get<std::string>());
    }
    return out;
}

// docs/pipeline.md §2: by name; unnamed targets by index only when there are exactly 52. A
// target that carries no FACS weight (no FACS name, or a FACS weight an earlier target already
// carries) keeps a weight of its own, as glTF gives every target (docs/pose.md "Morph targets").
void mapFacs(Mesh& mesh, std::size_t targetCount, const std::string& place, std::vector<std::string>& warnings) {
    mesh.targetFacs.assign(targetCount, -1);
    if (targetCount == 0) return;
    if (mesh.targetNames.size() != targetCount) {
        if (!mesh.targetNames.empty())
            warnings.push_back(place + ": extras.targetNames has " + std::to_string(mesh.targetNames.size()) +
                               " names for " + std::to_string(targetCount) + " morph targets: names not used");
        if (targetCount == static_cast<std::size_t>(kFacsCount))
            for (int k = 0; k < kFacsCount; ++k) mesh.targetFacs[k] = k;
        return;
    }
    std::array<int, kFacsCount> carrier;
    carrier.fill(-1);
    for (std::size_t k = 0; k < targetCount; ++k) {
        const int f = facsIndex(mesh.targetNames[k]);
        if (f < 0) continue;
        if (carrier[f] >= 0) {
            warnings.push_back(place + ": morph targets " + std::to_string(carrier[f]) + " (\"" +
                               mesh.targetNames[carrier[f]] + "\") and " + std::to_string(k) + " (\"" +
                               mesh.targetNames[k] + "\") both name the FACS weight " + std::string(kFacsNames[f]) +
                               ": the first carries it, the second keeps a weight of its own");
            continue;
        }
        carrier[f] = static_cast<int>(k);
        mesh.targetFacs[k] = f;
    }
}

}  // namespace

ConvertedMesh convertMesh(const tinygltf::Model& model, int meshIndex, const std::string& file,
                          const GltfLoadOptions& options, std::vector<std::string>& warnings) {
    const tinygltf::Mesh& src = model.meshes[meshIndex];
    const std::string place = file + ": mesh " + std::to_string(meshIndex) + " (\"" + src.name + "\")";
    ConvertedMesh out;
    out.mesh.name = src.name;
    std::size_t targetCount = 0;
    for (std::size_t pi = 0; pi < src.primitives.size(); ++pi) {
        const tinygltf::Primitive& prim = src.primitives[pi];
        const std::string pplace = place + " primitive " + std::to_string(pi);
        if (prim.mode >= TINYGLTF_MODE_POINTS && prim.mode <= TINYGLTF_MODE_LINE_STRIP) {
            warnings.push_back(pplace + ": mode " + std::to_string(prim.mode) +
                               " (points or lines) is not drawn: skipped");
            continue;
        }
        if (prim.mode < TINYGLTF_MODE_TRIANGLES || prim.mode > TINYGLTF_MODE_TRIANGLE_FAN)
            throw InputError(pplace + ": unknown mode " + std::to_string(prim.mode));
        if (prim.material < -1 || prim.material >= static_cast<int>(model.materials.size()))
            throw InputError(pplace + ": material " + std::to_string(prim.material) + " does not exist (" +
                             std::to_string(model.materials.size()) + " materials)");
        if (out.mesh.primitives.empty()) targetCount = prim.targets.size();
        if (prim.targets.size() != targetCount)
            throw InputError(pplace + ": has " + std::to_string(prim.targets.size()) +
                             " morph targets, the first primitive has " + std::to_string(targetCount));
        int jointsAccessor = -1;
        out.mesh.primitives.push_back(convertPrimitive(model, prim, file, pplace, options, warnings, &jointsAccessor));
        out.jointsAccessors.push_back(jointsAccessor);
    }
    out.mesh.targetNames = targetNamesOf(src, place);
    if (!src.weights.empty() && src.weights.size() != targetCount)
        throw InputError(place + ": has " + std::to_string(src.weights.size()) + " weights for " +
                         std::to_string(targetCount) + " morph targets");
    for (double w : src.weights) {
        if (!std::isfinite(static_cast<float>(w)))
            throw InputError(place + ": weights: not a finite float: " + std::to_string(w));
        out.mesh.weights.push_back(static_cast<float>(w));
    }
    mapFacs(out.mesh, targetCount, place, warnings);
    return out;
}

}  // namespace ohref::ref::gltf
