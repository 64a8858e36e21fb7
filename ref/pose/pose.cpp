#include "ref/pose/pose.h"

#include "ref/io/error.h"
#include "ref/io/json_reader.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace ohref::ref {

int paletteOffset(const Scene& scene, int skin) {
    int offset = 0;
    for (int s = 0; s < skin; ++s) offset += static_cast<int>(scene.skins[s].joints.size());
    return offset;
}

int paletteSize(const Scene& scene) { return paletteOffset(scene, static_cast<int>(scene.skins.size())); }

std::vector<glm::mat4> worldMatrices(const Scene& scene, const std::vector<glm::mat4>& local) {
    OHREF_CHECK(local.size() == scene.nodes.size(), "one local matrix per node");
    // Parents first: walk from each root depth-first, so every parent's world is known before
    // its children's. The loader has rejected cycles; nodes outside the roots' trees are
    // treated as roots of their own.
    std::vector<glm::mat4> world(scene.nodes.size(), glm::mat4(1.0f));
    std::vector<char> done(scene.nodes.size(), 0);
    std::vector<int> stack;
    for (std::size_t start = 0; start < scene.nodes.size(); ++start) {
        if (scene.nodes[start].parent >= 0 || done[start]) continue;
        stack.push_back(static_cast<int>(start));
        while (!stack.empty()) {
            const int n = stack.back();
            stack.pop_back();
            const Node& node = scene.nodes[n];
            world[n] = node.parent >= 0 ? world[node.parent] * local[n] : local[n];
            done[n] = 1;
            for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
        }
    }
    return world;
}

namespace {

// glTF 2.0 Appendix: spherical linear interpolation along the shorter arc, in float as a
// shader would; a plain lerp when the quaternions are nearly equal. The keys are normalised
// first, so that `d` is the cosine of their angle even for keys that are not quite unit; the
// result is normalised by the caller (sampleAnimation), whichever branch ran.
glm::quat slerpShortest(glm::quat a, glm::quat b, float s) {
    a = glm::normalize(a);
    b = glm::normalize(b);
    float d = glm::dot(a, b);
    if (d < 0.0f) {
        b = -b;
        d = -d;
    }
    if (d > 0.9995f) return a * (1.0f - s) + b * s;
    const float theta = std::acos(d);
    const float sinTheta = std::sin(theta);
    const float wa = std::sin((1.0f - s) * theta) / sinTheta;
    const float wb = std::sin(s * theta) / sinTheta;
    return a * wa + b * wb;
}

glm::quat readQuat(const float* xyzw) { return glm::quat(xyzw[3], xyzw[0], xyzw[1], xyzw[2]); }

void writeQuat(const glm::quat& q, float* xyzw) {
    xyzw[0] = q.x;
    xyzw[1] = q.y;
    xyzw[2] = q.z;
    xyzw[3] = q.w;
}

}  // namespace

namespace {

// One sampler at time t, before rotations are normalised (sampleAnimation).
void sampleRaw(const AnimationSampler& sampler, float t, bool isRotation, float* out) {
    const int c = sampler.components;
    const std::vector<float>& in = sampler.input;
    OHREF_CHECK(!in.empty() && c > 0, "an animation sampler with keys");
    const bool cubic = sampler.interpolation == Interpolation::CubicSpline;
    const int stride = cubic ? 3 * c : c;
    const int valueOffset = cubic ? c : 0;  // CUBICSPLINE keys are (in-tangent, value, out-tangent)
    const auto value = [&](std::size_t key) { return sampler.output.data() + key * stride + valueOffset; };

    // Outside the key range the first or last value holds (glTF clamps).
    if (t <= in.front() || in.size() == 1) return (void)std::copy_n(value(0), c, out);
    if (t >= in.back()) return (void)std::copy_n(value(in.size() - 1), c, out);
    // The key k with in[k] <= t < in[k + 1].
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(in.begin(), in.end(), t) - in.begin()) - 1;
    const float td = in[k + 1] - in[k];
    const float s = (t - in[k]) / td;

    switch (sampler.interpolation) {
        case Interpolation::Step:
            std::copy_n(value(k), c, out);
            return;
        case Interpolation::Linear:
            if (isRotation) return writeQuat(slerpShortest(readQuat(value(k)), readQuat(value(k + 1)), s), out);
            for (int i = 0; i < c; ++i) out[i] = value(k)[i] * (1.0f - s) + value(k + 1)[i] * s;
            return;
        case Interpolation::CubicSpline: {
            // glTF 2.0 Appendix C (cubic Hermite): with b_k the out-tangent of key k and a_{k+1}
            // the in-tangent of key k+1, both scaled by the key interval td,
            //   p(s) = (2s³ - 3s² + 1)v_k + td(s³ - 2s² + s)b_k + (-2s³ + 3s²)v_{k+1} + td(s³ - s²)a_{k+1}.
            const float s2 = s * s, s3 = s2 * s;
            const float h00 = 2.0f * s3 - 3.0f * s2 + 1.0f;
            const float h10 = (s3 - 2.0f * s2 + s) * td;
            const float h01 = -2.0f * s3 + 3.0f * s2;
            const float h11 = (s3 - s2) * td;
            const float* bk = value(k) + c;       // out-tangent of k
            const float* ak1 = value(k + 1) - c;  // in-tangent of k + 1
            for (int i = 0; i < c; ++i) out[i] = h00 * value(k)[i] + h10 * bk[i] + h01 * value(k + 1)[i] + h11 * ak1[i];
            return;
        }
    }
}

}  // namespace

// A rotation is normalised after every sample, whatever produced it (a held key, slerp, the
// nlerp of close keys, the cubic spline): glTF 2.0 §3.11 wants unit rotations, and files carry
// keys rounded to a few decimals. Other outputs (weights included) are returned as sampled.
void sampleAnimation(const AnimationSampler& sampler, float t, bool isRotation, float* out) {
    sampleRaw(sampler, t, isRotation, out);
    if (isRotation) writeQuat(glm::normalize(readQuat(out)), out);
}

namespace {

// What one clip contributes: per node which TRS parts it animates and the target weights its
// weights channel sets, and the FACS weights those carry.
struct ClipSample {
    std::vector<NodeTrs> trs;
    std::vector<unsigned char> animated;  // bit 0 T, bit 1 R, bit 2 S, bit 3 weights
    std::vector<std::vector<float>> targets;  // per node, when bit 3 is set
    std::array<float, kFacsCount> facs{};
    std::array<bool, kFacsCount> facsSet{};
};

ClipSample sampleClip(const Scene& scene, const Animation& anim, float t) {
    ClipSample cs;
    cs.trs.resize(scene.nodes.size());
    cs.animated.assign(scene.nodes.size(), 0);
    cs.targets.resize(scene.nodes.size());
    std::vector<float> buf;
    for (const AnimationChannel& ch : anim.channels) {
        const AnimationSampler& sampler = anim.samplers[ch.sampler];
        buf.resize(sampler.components);
        sampleAnimation(sampler, t, ch.path == AnimPath::Rotation, buf.data());
        NodeTrs& trs = cs.trs[ch.node];
        switch (ch.path) {
            case AnimPath::Translation:
                trs.translation = {buf[0], buf[1], buf[2]};
                cs.animated[ch.node] |= 1;
                break;
            case AnimPath::Rotation:
                trs.rotation = readQuat(buf.data());
                cs.animated[ch.node] |= 2;
                break;
            case AnimPath::Scale:
                trs.scale = {buf[0], buf[1], buf[2]};
                cs.animated[ch.node] |= 4;
                break;
            case AnimPath::Weights: {
                const int mesh = scene.nodes[ch.node].mesh;
                if (mesh < 0) break;
                const std::vector<int>& facs = scene.meshes[mesh].targetFacs;
                cs.targets[ch.node].assign(facs.size(), 0.0f);
                for (std::size_t i = 0; i < facs.size() && i < buf.size(); ++i) {
                    cs.targets[ch.node][i] = buf[i];
                    if (facs[i] >= 0) {
                        cs.facs[facs[i]] = buf[i];
                        cs.facsSet[facs[i]] = true;
                    }
                }
                cs.animated[ch.node] |= 8;
                break;
            }
        }
    }
    return cs;
}

// Clip time: pose time × speed + offset, wrapped into [0, duration) for a looping clip.
float clipTime(const ClipDesc& clip, float duration, float time) {
    float t = time * clip.speed + clip.offset;
    if (clip.loop && duration > 0.0f) {
        t = std::fmod(t, duration);
        if (t < 0.0f) t += duration;
    }
    return t;
}

int resolveClip(const Scene& scene, const ClipDesc& clip, int index, const std::string& jobPath) {
    if (clip.name.size() > 1 && clip.name[0] == '#') {
        char* end = nullptr;
        const long n = std::strtol(clip.name.c_str() + 1, &end, 10);
        if (*end == '\0' && n >= 0 && n < static_cast<long>(scene.animations.size())) return static_cast<int>(n);
    }
    if (const int a = scene.findAnimation(clip.name); a >= 0) return a;
    std::string names;
    for (const Animation& a : scene.animations) names += (names.empty() ? "" : ", ") + ("\"" + a.name + "\"");
    throw InputError(jobPath + ": /pose/clips/" + std::to_string(index) + "/name: no animation \"" + clip.name +
                     "\" in " + scene.source + " (it has " + std::to_string(scene.animations.size()) +
                     (names.empty() ? "" : ": " + names) + ")");
}

}  // namespace

PoseFrame evaluatePose(const Scene& scene, const PoseDesc& pose, const std::string& jobPath) {
    // Rest pose and the meshes' default morph weights.
    std::vector<NodeTrs> rest(scene.nodes.size());
    for (std::size_t n = 0; n < scene.nodes.size(); ++n)
        rest[n] = {scene.nodes[n].translation, scene.nodes[n].rotation, scene.nodes[n].scale};
    std::vector<std::vector<float>> restTargets(scene.nodes.size());
    std::array<float, kFacsCount> restFacs{};
    for (std::size_t n = 0; n < scene.nodes.size(); ++n) {
        restTargets[n] = restTargetWeights(scene, static_cast<int>(n));
        if (restTargets[n].empty()) continue;
        const std::vector<int>& facs = scene.meshes[scene.nodes[n].mesh].targetFacs;
        for (std::size_t i = 0; i < facs.size(); ++i)
            if (facs[i] >= 0) restFacs[facs[i]] = restTargets[n][i];
    }

    std::vector<ClipDesc> clips = pose.clips;
    if (!pose.clipsGiven && clips.empty() && !scene.animations.empty()) clips.push_back(ClipDesc{scene.animations[0].name});

    // Sample every clip with a positive weight.
    std::vector<ClipSample> samples;
    std::vector<float> weights;
    for (std::size_t i = 0; i < clips.size(); ++i) {
        const int a = resolveClip(scene, clips[i], static_cast<int>(i), jobPath);
        if (!(clips[i].weight > 0.0f)) continue;
        const Animation& anim = scene.animations[a];
        samples.push_back(sampleClip(scene, anim, clipTime(clips[i], anim.duration(), pose.time)));
        weights.push_back(clips[i].weight);
    }

    // Blend by weight: a clip that does not animate a channel contributes the rest value.
    // Translations, scales and FACS weights are weighted means; rotations a normalised weighted
    // sum with each quaternion flipped into the first one's hemisphere. One clip is copied as
    // sampled, so that a single clip gives exactly its keys.
    std::vector<NodeTrs> locals = rest;
    std::array<float, kFacsCount> facs = restFacs;
    std::vector<std::vector<float>> targets = restTargets;
    if (samples.size() == 1) {
        for (std::size_t n = 0; n < locals.size(); ++n) {
            const unsigned char m = samples[0].animated[n];
            if (m & 1) locals[n].translation = samples[0].trs[n].translation;
            if (m & 2) locals[n].rotation = samples[0].trs[n].rotation;
            if (m & 4) locals[n].scale = samples[0].trs[n].scale;
            if (m & 8) targets[n] = samples[0].targets[n];
        }
        for (int f = 0; f < kFacsCount; ++f)
            if (samples[0].facsSet[f]) facs[f] = samples[0].facs[f];
    } else if (samples.size() > 1) {
        float total = 0.0f;
        for (float w : weights) total += w;
        for (std::size_t n = 0; n < locals.size(); ++n) {
            glm::vec3 t(0.0f), s(0.0f);
            glm::quat r(0.0f, 0.0f, 0.0f, 0.0f);
            const glm::quat first = (samples[0].animated[n] & 2) ? samples[0].trs[n].rotation : rest[n].rotation;
            for (std::size_t c = 0; c < samples.size(); ++c) {
                const unsigned char m = samples[c].animated[n];
                t += weights[c] * ((m & 1) ? samples[c].trs[n].translation : rest[n].translation);
                s += weights[c] * ((m & 4) ? samples[c].trs[n].scale : rest[n].scale);
                glm::quat q = (m & 2) ? samples[c].trs[n].rotation : rest[n].rotation;
                if (glm::dot(q, first) < 0.0f) q = -q;
                r = r + q * weights[c];
            }
            locals[n] = {t / total, glm::normalize(r), s / total};
            for (std::size_t i = 0; i < targets[n].size(); ++i) {
                float sum = 0.0f;
                for (std::size_t c = 0; c < samples.size(); ++c)
                    sum += weights[c] * ((samples[c].animated[n] & 8) ? samples[c].targets[n][i] : restTargets[n][i]);
                targets[n][i] = sum / total;
            }
        }
        for (int f = 0; f < kFacsCount; ++f) {
            float sum = 0.0f;
            for (std::size_t c = 0; c < samples.size(); ++c) sum += weights[c] * (samples[c].facsSet[f] ? samples[c].facs[f] : restFacs[f]);
            facs[f] = sum / total;
        }
    }

    // Explicit weights win over the clips (applyJobMorphWeights).
    PoseFrame out = poseFromLocals(scene, locals, facs, pose.time, std::move(targets));
    applyJobMorphWeights(scene, pose.morphWeights, jobPath, out);
    return out;
}

std::vector<float> restTargetWeights(const Scene& scene, int node) {
    const Node& n = scene.nodes[node];
    if (n.mesh < 0) return {};
    const Mesh& mesh = scene.meshes[n.mesh];
    const std::size_t count = mesh.targetFacs.size();
    if (n.weights.size() == count) return n.weights;
    if (mesh.weights.size() == count) return mesh.weights;
    return std::vector<float>(count, 0.0f);
}

void syncTargetWeights(const Scene& scene, PoseFrame& pose) {
    pose.targetWeights.resize(scene.nodes.size());
    for (std::size_t n = 0; n < scene.nodes.size(); ++n) {
        const int mesh = scene.nodes[n].mesh;
        const std::size_t count = mesh >= 0 ? scene.meshes[mesh].targetFacs.size() : 0;
        if (pose.targetWeights[n].size() != count) pose.targetWeights[n] = restTargetWeights(scene, static_cast<int>(n));
        for (std::size_t t = 0; t < count; ++t)
            if (const int f = scene.meshes[mesh].targetFacs[t]; f >= 0) pose.targetWeights[n][t] = pose.morphWeights[f];
    }
}

namespace {

// The target names a job may set by name: those of targets that carry no FACS weight, each once,
// in mesh and target order, for the message of an unknown name.
std::string ownTargetNames(const Scene& scene) {
    std::vector<std::string> names;
    for (const Mesh& mesh : scene.meshes)
        for (std::size_t t = 0; t < mesh.targetFacs.size() && t < mesh.targetNames.size(); ++t)
            if (mesh.targetFacs[t] < 0 && std::find(names.begin(), names.end(), mesh.targetNames[t]) == names.end())
                names.push_back(mesh.targetNames[t]);
    constexpr std::size_t kListed = 24;
    std::string list;
    for (std::size_t i = 0; i < names.size() && i < kListed; ++i) list += (i ? ", \"" : "\"") + names[i] + "\"";
    if (names.size() > kListed) list += " and " + std::to_string(names.size() - kListed) + " more";
    return names.empty() ? "and the scene has no other target names" : "the scene's other target names are " + list;
}

}  // namespace

// A job's weight is a setting in [0, 1] (the job reader refuses others; the clamp holds for a
// PoseDesc made in code). Weights sampled from a clip are not clamped: glTF allows any value, and
// a CUBICSPLINE clip may overshoot its keys.
void applyJobMorphWeights(const Scene& scene, const std::vector<MorphWeightDesc>& weights, const std::string& jobPath,
                          PoseFrame& pose) {
    bool facsChanged = false;
    for (const MorphWeightDesc& m : weights)
        if (m.facs >= 0) {
            pose.morphWeights[m.facs] = std::clamp(m.weight, 0.0f, 1.0f);
            facsChanged = true;
        }
    // The carriers' entries follow the FACS weights; every node already has its entries (the
    // pose came from poseFromLocals or a pose file, both synced), so this is needed only after a
    // FACS weight changed.
    if (facsChanged || pose.targetWeights.size() != scene.nodes.size()) syncTargetWeights(scene, pose);
    for (const MorphWeightDesc& m : weights) {
        if (m.facs >= 0) continue;
        bool found = false;
        for (std::size_t n = 0; n < scene.nodes.size(); ++n) {
            const int mesh = scene.nodes[n].mesh;
            if (mesh < 0) continue;
            const Mesh& me = scene.meshes[mesh];
            for (std::size_t t = 0; t < me.targetFacs.size() && t < me.targetNames.size(); ++t)
                if (me.targetFacs[t] < 0 && me.targetNames[t] == m.name) {
                    pose.targetWeights[n][t] = std::clamp(m.weight, 0.0f, 1.0f);
                    found = true;
                }
        }
        if (!found)
            throw InputError(jobPath + ": " + jsonChild("/pose/morphWeights", m.name) + ": no morph target \"" + m.name +
                             "\" in " + scene.source + " (it is not a FACS name either; " + ownTargetNames(scene) + ")");
    }
}

PoseFrame poseFromLocals(const Scene& scene, const std::vector<NodeTrs>& locals,
                         const std::array<float, kFacsCount>& morphWeights, double timestamp,
                         std::vector<std::vector<float>> targetWeights) {
    std::vector<glm::mat4> local(scene.nodes.size());
    for (std::size_t n = 0; n < scene.nodes.size(); ++n) {
        // A node with a matrix keeps it: glTF does not animate those.
        const std::optional<glm::mat4>& m = scene.nodes[n].matrix;
        local[n] = m ? *m : trsMatrix(locals[n].translation, locals[n].rotation, locals[n].scale);
    }
    PoseFrame pose;
    pose.nodeWorld = worldMatrices(scene, local);
    pose.joints.reserve(paletteSize(scene));
    for (const Skin& skin : scene.skins)
        for (std::size_t j = 0; j < skin.joints.size(); ++j)
            pose.joints.push_back(pose.nodeWorld[skin.joints[j]] * skin.inverseBind[j]);
    pose.morphWeights = morphWeights;
    pose.targetWeights = std::move(targetWeights);
    syncTargetWeights(scene, pose);
    pose.timestamp = timestamp;
    return pose;
}

}  // namespace ohref::ref
