#include "ref/pose/pose_file.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/json_reader.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>

namespace ohref::ref {

namespace {

using nlohmann::json;

// A float32 stored as the double of the same value: nlohmann writes the shortest decimal that
// reads back to that double, which reads back to the same float.
json floats(const float* v, std::size_t n) {
    json a = json::array();
    for (std::size_t i = 0; i < n; ++i) a.push_back(static_cast<double>(v[i]));
    return a;
}

json matrices(const std::vector<glm::mat4>& ms) {
    json a = json::array();
    for (const glm::mat4& m : ms)
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) a.push_back(static_cast<double>(m[c][r]));
    return a;
}

// `expected` numbers, each finite as a float; the count names what they are.
std::vector<float> readFloats(const JsonReader& r, const JsonReader::Json& v, const std::string& pointer,
                              std::size_t expected, const std::string& expectedWhat) {
    r.array(v, pointer);
    if (v.size() != expected)
        r.fail(pointer, "expected " + std::to_string(expected) + " numbers (" + expectedWhat + "), got " +
                            std::to_string(v.size()));
    std::vector<float> out;
    out.reserve(expected);
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(r.floatNumber(v[i], jsonChild(pointer, i)));
    return out;
}

std::vector<glm::mat4> toMatrices(const std::vector<float>& f) {
    std::vector<glm::mat4> out(f.size() / 16);
    for (std::size_t m = 0; m < out.size(); ++m)
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) out[m][c][r] = f[m * 16 + c * 4 + r];
    return out;
}

}  // namespace

namespace {

// A node whose mesh has a target that carries no FACS weight: only those are written.
bool hasOwnWeightTargets(const Scene& scene, std::size_t node) {
    const int mesh = scene.nodes[node].mesh;
    if (mesh < 0) return false;
    const std::vector<int>& facs = scene.meshes[mesh].targetFacs;
    return std::find(facs.begin(), facs.end(), -1) != facs.end();
}

}  // namespace

std::string poseToJson(const PoseFrame& pose, const Scene& scene) {
    json j = json::object();
    j["timestamp"] = pose.timestamp;
    j["morphWeights"] = floats(pose.morphWeights.data(), pose.morphWeights.size());
    json targets = json::object();
    for (std::size_t n = 0; n < pose.targetWeights.size() && n < scene.nodes.size(); ++n)
        if (hasOwnWeightTargets(scene, n) && !pose.targetWeights[n].empty())
            targets[std::to_string(n)] = floats(pose.targetWeights[n].data(), pose.targetWeights[n].size());
    if (!targets.empty()) j["targetWeights"] = targets;
    j["joints"] = matrices(pose.joints);
    if (!pose.nodeWorld.empty()) j["nodeWorld"] = matrices(pose.nodeWorld);
    return j.dump(1) + "\n";
}

PoseFrame parsePoseObject(const JsonReader& r, const JsonReader::Json& j, const std::string& at, const Scene& scene) {
    r.object(j, at, {"timestamp", "morphWeights", "targetWeights", "joints", "nodeWorld"});
    PoseFrame pose;
    if (const JsonReader::Json* t = jsonFind(j, "timestamp")) pose.timestamp = r.number(*t, at + "/timestamp");
    const std::vector<float> w = readFloats(r, r.required(j, at, "morphWeights", "52 FACS weights"), at + "/morphWeights",
                                            kFacsCount, "the 52 FACS weights");
    // Any finite weight: a weight sampled from a clip is not clamped (docs/pose.md), and what
    // `ohref pose` writes must read back.
    for (int i = 0; i < kFacsCount; ++i) pose.morphWeights[i] = w[i];
    pose.targetWeights.resize(scene.nodes.size());
    if (const JsonReader::Json* t = jsonFind(j, "targetWeights")) {
        r.object(*t, at + "/targetWeights");
        for (const auto& [key, weights] : t->items()) {
            const std::string p = jsonChild(at + "/targetWeights", key);
            std::size_t node = 0;
            const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), node);
            if (ec != std::errc() || end != key.data() + key.size() || key.empty() || (key.size() > 1 && key[0] == '0'))
                r.fail(p, "expected a node index as the key");
            if (node >= scene.nodes.size() || !hasOwnWeightTargets(scene, node))
                r.fail(p, "node " + key + " of " + scene.source +
                              (node >= scene.nodes.size() ? " does not exist"
                                                          : " has no morph targets that carry no FACS weight"));
            const std::size_t count = scene.meshes[scene.nodes[node].mesh].targetFacs.size();
            pose.targetWeights[node] = readFloats(r, weights, p, count, "one per morph target of node " + key + "'s mesh");
        }
    }
    // Nodes left out get their rest weights; FACS carriers their FACS weight.
    syncTargetWeights(scene, pose);
    const std::size_t joints = static_cast<std::size_t>(paletteSize(scene));
    pose.joints = toMatrices(readFloats(r, r.required(j, at, "joints", "the joint palette"), at + "/joints", 16 * joints,
                                        "16 per joint of " + scene.source + "'s " + std::to_string(joints) + " joints"));
    if (const JsonReader::Json* nodeWorld = jsonFind(j, "nodeWorld")) {
        pose.nodeWorld = toMatrices(readFloats(r, *nodeWorld, at + "/nodeWorld", 16 * scene.nodes.size(),
                                               "16 per node of " + scene.source + "'s " +
                                                   std::to_string(scene.nodes.size()) + " nodes"));
    } else {
        std::vector<glm::mat4> local;
        for (const Node& n : scene.nodes) local.push_back(localMatrix(n));
        pose.nodeWorld = worldMatrices(scene, local);
    }
    return pose;
}

PoseFrame parsePoseFile(const std::string& text, const std::string& path, const Scene& scene) {
    const JsonReader r(path, text);
    return parsePoseObject(r, r.topObject({"timestamp", "morphWeights", "targetWeights", "joints", "nodeWorld"}), "", scene);
}

PoseFrame loadPoseFile(const std::string& path, const Scene& scene) {
    return parsePoseFile(readFile(path), path, scene);
}

PoseFrame poseForJob(const Scene& scene, const Job& job) {
    if (job.pose.given) {
        PoseFrame pose = *job.pose.given;
        applyJobMorphWeights(scene, job.pose.morphWeights, job.path, pose);
        return pose;
    }
    if (job.pose.file.empty()) return evaluatePose(scene, job.pose, job.path);
    PoseFrame pose = loadPoseFile(job.pose.file, scene);
    applyJobMorphWeights(scene, job.pose.morphWeights, job.path, pose);
    return pose;
}

}  // namespace ohref::ref
