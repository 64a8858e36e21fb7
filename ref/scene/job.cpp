// ref/scene/job.cpp: the strict job parser and writer (ref/scene/job.h, docs/job.md).
//
// Shape: the text is parsed by the strict reader (ref/io/json_reader.h) into an ordered JSON tree
// (file order is kept, since morphWeights are kept in file order; duplicate keys are rejected).
// Then one function per section reads its object: unknown keys are rejected first, then each
// known key, if present, is read by a typed reader that names its JSON pointer on failure. Cross-field rules
// (far > near, up not parallel to the view direction, pose.file excludes clips and time) and
// derived values that must stay finite (the clip weights' sum, each clip's time, the projection
// terms; near at least kMinCameraNear) are checked once the section is read, naming the key the
// user gave.
#include "ref/scene/job.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/input_file.h"
#include "ref/io/json_reader.h"
#include "ref/io/text.h"
#include "ref/scene/facs.h"
#include "ref/scene/limits.h"
#include "ref/scene/scene.h"
#include "shading/color.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <string_view>

namespace ohref::ref {

MorphWeightDesc::MorphWeightDesc(int facsIndex, float w)
    : facs(facsIndex), name(facsIndex >= 0 && facsIndex < kFacsCount ? std::string(kFacsNames[facsIndex]) : std::string()), weight(w) {}

MorphWeightDesc::MorphWeightDesc(std::string targetName, float w) : facs(facsIndex(targetName)), weight(w) {
    name = facs >= 0 ? std::string(kFacsNames[facs]) : std::move(targetName);
}

namespace {

using Json = JsonReader::Json;

constexpr int kMaxImageSize = 16384;
constexpr int kMaxSupersample = 8;

// The job's own value kinds, over the shared typed readers (ref/io/json_reader.h); every failure is
// "<job path>: <pointer>: <problem>".
glm::vec3 vec3(const JsonReader& r, const Json& v, const std::string& pointer) {
    if (!v.is_array() || v.size() != 3) r.fail(pointer, "expected an array of 3 numbers, got " + jsonCompact(v));
    return {r.floatNumber(v[0], jsonChild(pointer, 0)), r.floatNumber(v[1], jsonChild(pointer, 1)),
            r.floatNumber(v[2], jsonChild(pointer, 2))};
}

// A direction: 3 numbers, not all zero (its length must survive float arithmetic).
glm::vec3 direction(const JsonReader& r, const Json& v, const std::string& pointer) {
    const glm::vec3 d = vec3(r, v, pointer);
    if (!(glm::dot(d, d) > 0.0f)) r.fail(pointer, jsonCompact(v) + " is not a direction: expected a non-zero vector");
    return d;
}

// A light colour: "#rrggbb" (a light has no alpha, so "#rrggbbaa" is rejected, not ignored).
std::string lightColor(const JsonReader& r, const Json& v, const std::string& pointer) {
    const std::string s = v.is_string() ? v.get<std::string>() : std::string();
    if (!v.is_string() || s.size() != 7 || !shading::parseHexColor(s))
        r.fail(pointer, "expected a colour \"#rrggbb\", got " + jsonCompact(v));
    return s;
}

// A path in the job: "builtin:<name>" with a name in `builtins`, an absolute path as is, or
// a path relative to the job file's folder, joined and lexically normalised.
std::string readPath(const JsonReader& r, const Json& v, const std::string& pointer,
                     std::initializer_list<std::string_view> builtins) {
    const std::string s = r.nonEmptyString(v, pointer);
    if (s.starts_with("builtin:")) {
        for (std::string_view b : builtins)
            if (s == b) return s;
        r.fail(pointer, jsonCompact(v) + " is not a built-in (expected " +
                            (builtins.size() ? joinNames(builtins) : std::string("a file path")) + ")");
    }
    const std::filesystem::path p(s);
    if (p.is_absolute()) return s;
    return (std::filesystem::path(r.file()).parent_path() / p).lexically_normal().string();
}

void readCamera(const JsonReader& r, const Json& v, const std::string& ptr, CameraDesc& cam) {
    r.object(v, ptr, {"position", "target", "up", "fovY", "near", "far"});
    if (const Json* x = jsonFind(v, "position")) cam.position = vec3(r, *x, jsonChild(ptr, "position"));
    if (const Json* x = jsonFind(v, "target")) cam.target = vec3(r, *x, jsonChild(ptr, "target"));
    if (const Json* x = jsonFind(v, "up")) cam.up = direction(r, *x, jsonChild(ptr, "up"));
    if (const Json* x = jsonFind(v, "fovY")) cam.fovYDegrees = r.floatIn(*x, jsonChild(ptr, "fovY"), 0.0f, 180.0f, true, true);
    if (const Json* x = jsonFind(v, "near")) cam.near = r.floatAtLeast(*x, jsonChild(ptr, "near"), 0.0f, true);
    if (const Json* x = jsonFind(v, "far")) cam.far = r.floatNumber(*x, jsonChild(ptr, "far"));

    // The view frame must exist: a view direction, and an up that is not along it. In double,
    // so the test does not depend on float cancellation; 1e-6 is ~0.00006 degrees.
    const glm::dvec3 view = glm::dvec3(cam.target) - glm::dvec3(cam.position);
    const bool targetGiven = jsonFind(v, "target") != nullptr;
    if (glm::length(view) == 0.0)
        r.fail(jsonChild(ptr, targetGiven ? "target" : "position"), "the camera's target equals its position");
    const glm::dvec3 side = glm::cross(glm::normalize(glm::dvec3(cam.up)), glm::normalize(view));
    if (glm::length(side) < 1e-6) {
        const bool upGiven = jsonFind(v, "up") != nullptr;
        r.fail(jsonChild(ptr, upGiven ? "up" : (targetGiven ? "target" : "position")),
               "up is parallel to the view direction (target - position)");
    }
    if (!(cam.far > cam.near)) {
        if (jsonFind(v, "far"))
            r.fail(jsonChild(ptr, "far"), formatFloat(cam.far) + " must be greater than near (" + formatFloat(cam.near) + ")");
        r.fail(jsonChild(ptr, "near"), formatFloat(cam.near) + " must be less than far (" + formatFloat(cam.far) + ")");
    }
    // Depth must stay resolvable: a near plane not below the minimum, and finite projection
    // terms (far + near) / (far - near) and 2 far near / (far - near), in float as the shader has them.
    if (cam.near < kMinCameraNear)
        r.fail(jsonChild(ptr, "near"), formatFloat(cam.near) + " is below the smallest near plane, " + formatFloat(kMinCameraNear) +
                                           " (the depth buffer could not resolve depth)");
    const float range = cam.far - cam.near;
    if (!std::isfinite(range) || !std::isfinite((cam.far + cam.near) / range) || !std::isfinite(2.0f * cam.far * cam.near / range))
        r.fail(jsonChild(ptr, jsonFind(v, "far") ? "far" : "near"),
               "near " + formatFloat(cam.near) + " and far " + formatFloat(cam.far) + " give a projection that is not finite");
}

void readOutput(const JsonReader& r, const Json& v, const std::string& ptr, Job& job) {
    r.object(v, ptr, {"width", "height", "supersample"});
    if (const Json* x = jsonFind(v, "width")) job.width = r.integerIn(*x, jsonChild(ptr, "width"), 1, kMaxImageSize);
    if (const Json* x = jsonFind(v, "height")) job.height = r.integerIn(*x, jsonChild(ptr, "height"), 1, kMaxImageSize);
    if (const Json* x = jsonFind(v, "supersample")) job.supersample = r.integerIn(*x, jsonChild(ptr, "supersample"), 1, kMaxSupersample);
}

// A light given partially keeps the defaults of its other fields.
void readLight(const JsonReader& r, const Json& v, const std::string& ptr, LightDesc& light) {
    r.object(v, ptr, {"direction", "color", "intensity"});
    if (const Json* x = jsonFind(v, "direction")) light.direction = direction(r, *x, jsonChild(ptr, "direction"));
    if (const Json* x = jsonFind(v, "color")) light.color = lightColor(r, *x, jsonChild(ptr, "color"));
    if (const Json* x = jsonFind(v, "intensity")) light.intensity = r.floatAtLeast(*x, jsonChild(ptr, "intensity"), 0.0f);
}

void readLighting(const JsonReader& r, const Json& v, const std::string& ptr, Lighting& lighting) {
    r.object(v, ptr, {"key", "fill", "rim"});
    if (const Json* x = jsonFind(v, "key")) readLight(r, *x, jsonChild(ptr, "key"), lighting.key);
    if (const Json* x = jsonFind(v, "fill")) readLight(r, *x, jsonChild(ptr, "fill"), lighting.fill);
    if (const Json* x = jsonFind(v, "rim")) readLight(r, *x, jsonChild(ptr, "rim"), lighting.rim);
}

void readSss(const JsonReader& r, const Json& v, const std::string& ptr, SssDesc& sss) {
    r.object(v, ptr, {"strength", "width"});
    if (const Json* x = jsonFind(v, "strength")) sss.strength = r.floatIn(*x, jsonChild(ptr, "strength"), 0.0f, 1.0f);
    if (const Json* x = jsonFind(v, "width")) sss.widthMetres = r.floatAtLeast(*x, jsonChild(ptr, "width"), 0.0f, true);
}

void readBloom(const JsonReader& r, const Json& v, const std::string& ptr, BloomDesc& bloom) {
    r.object(v, ptr, {"threshold", "intensity", "radius"});
    if (const Json* x = jsonFind(v, "threshold")) bloom.threshold = r.floatAtLeast(*x, jsonChild(ptr, "threshold"), 0.0f);
    if (const Json* x = jsonFind(v, "intensity")) bloom.intensity = r.floatAtLeast(*x, jsonChild(ptr, "intensity"), 0.0f);
    if (const Json* x = jsonFind(v, "radius")) bloom.radius = r.floatIn(*x, jsonChild(ptr, "radius"), 0.0f, 1.0f);
}

void readDof(const JsonReader& r, const Json& v, const std::string& ptr, DofDesc& dof) {
    r.object(v, ptr, {"enabled", "focalDistance", "focalRange", "maxBlur"});
    if (const Json* x = jsonFind(v, "enabled")) dof.enabled = r.boolean(*x, jsonChild(ptr, "enabled"));
    if (const Json* x = jsonFind(v, "focalDistance"))
        dof.focalDistance = r.floatAtLeast(*x, jsonChild(ptr, "focalDistance"), 0.0f, true);
    if (const Json* x = jsonFind(v, "focalRange"))
        dof.focalRange = r.floatAtLeast(*x, jsonChild(ptr, "focalRange"), 0.0f, true);
    if (const Json* x = jsonFind(v, "maxBlur")) dof.maxBlur = r.floatIn(*x, jsonChild(ptr, "maxBlur"), 0.0f, 64.0f);
}

ClipDesc readClip(const JsonReader& r, const Json& v, const std::string& ptr) {
    r.object(v, ptr, {"name", "weight", "speed", "offset", "loop"});
    ClipDesc clip;
    clip.name = r.nonEmptyString(r.required(v, ptr, "name"), jsonChild(ptr, "name"));
    if (const Json* x = jsonFind(v, "weight")) clip.weight = r.floatAtLeast(*x, jsonChild(ptr, "weight"), 0.0f);
    if (const Json* x = jsonFind(v, "speed")) clip.speed = r.floatNumber(*x, jsonChild(ptr, "speed"));
    if (const Json* x = jsonFind(v, "offset")) clip.offset = r.floatNumber(*x, jsonChild(ptr, "offset"));
    if (const Json* x = jsonFind(v, "loop")) clip.loop = r.boolean(*x, jsonChild(ptr, "loop"));
    return clip;
}

// Name -> weight, in file order. A name that maps to a FACS weight (as morph target names are
// matched, ref/scene/facs.h) is that weight, and two spellings of one FACS weight are an error
// rather than "the last one wins"; any other name is a morph target's own name, checked against
// the scene when the pose is evaluated (ref/pose/pose.h).
void readMorphWeights(const JsonReader& r, const Json& v, const std::string& ptr, std::vector<MorphWeightDesc>& out) {
    if (!v.is_object()) r.fail(ptr, "expected an object of morph target name: weight, got " + jsonCompact(v));
    out.clear();
    for (const auto& [name, weight] : v.items()) {
        const std::string p = jsonChild(ptr, name);
        if (name.empty()) r.fail(p, "an empty morph target name");
        MorphWeightDesc d(name, r.floatIn(weight, p, 0.0f, 1.0f));
        for (const MorphWeightDesc& seen : out)
            if (d.facs >= 0 && seen.facs == d.facs)
                r.fail(p, "names " + d.name + ", which is already set in this object");
        out.push_back(std::move(d));
    }
}

void readPose(const JsonReader& r, const Json& v, const std::string& ptr, PoseDesc& pose) {
    r.object(v, ptr, {"time", "clips", "morphWeights", "file"});
    if (const Json* x = jsonFind(v, "time")) pose.time = r.floatNumber(*x, jsonChild(ptr, "time"));
    if (const Json* x = jsonFind(v, "clips")) {
        const std::string p = jsonChild(ptr, "clips");
        r.array(*x, p, "an array of clips");
        pose.clips.clear();
        for (size_t i = 0; i < x->size(); ++i) pose.clips.push_back(readClip(r, (*x)[i], jsonChild(p, i)));
        pose.clipsGiven = true;
    }
    if (const Json* x = jsonFind(v, "morphWeights")) readMorphWeights(r, *x, jsonChild(ptr, "morphWeights"), pose.morphWeights);
    // Derived values must be finite: the weights' sum (the blend divides by it) and each clip's time.
    float total = 0.0f;
    for (std::size_t i = 0; i < pose.clips.size(); ++i) {
        if (!(pose.clips[i].weight > 0.0f)) continue;
        total += pose.clips[i].weight;
        if (!std::isfinite(total))
            r.fail(jsonChild(jsonChild(jsonChild(ptr, "clips"), i), "weight"),
                   "the clip weights sum to " + formatFloat(total) + " (they must sum to a finite number)");
    }
    if (const int c = clipWithNonFiniteTime(pose, pose.time); c >= 0) {
        const ClipDesc& clip = pose.clips[static_cast<std::size_t>(c)];
        r.fail(jsonChild(jsonChild(jsonChild(ptr, "clips"), static_cast<std::size_t>(c)), "speed"),
               "time " + formatFloat(pose.time) + " x speed " + formatFloat(clip.speed) + " + offset " + formatFloat(clip.offset) +
                   " is " + formatFloat(pose.time * clip.speed + clip.offset) + "; a clip's time must be finite");
    }
    if (const Json* x = jsonFind(v, "file")) {
        pose.file = readPath(r, *x, jsonChild(ptr, "file"), {});
        for (std::string_view replaced : {"clips", "time"})
            if (jsonFind(v, replaced))
                r.fail(jsonChild(ptr, "file"), "cannot be combined with " + jsonChild(ptr, replaced) +
                                               ": a pose file replaces the clips and the time");
    }
}

void readSkinning(const JsonReader& r, const Json& v, const std::string& ptr, SkinningDesc& skinning) {
    r.object(v, ptr, {"normalizeWeights"});
    if (const Json* x = jsonFind(v, "normalizeWeights"))
        skinning.normalizeWeights = r.boolean(*x, jsonChild(ptr, "normalizeWeights"));
}

// [x, y, z, w], glTF's order; finite and of length 1 within 1e-3 (kept as given; matrix() normalises).
glm::quat readRotation(const JsonReader& r, const Json& v, const std::string& ptr) {
    if (!v.is_array() || v.size() != 4) r.fail(ptr, "expected a quaternion [x, y, z, w], got " + jsonCompact(v));
    float c[4];
    for (int i = 0; i < 4; ++i) c[i] = r.floatNumber(v[i], jsonChild(ptr, static_cast<size_t>(i)));
    const double length = std::sqrt(double(c[0]) * c[0] + double(c[1]) * c[1] + double(c[2]) * c[2] + double(c[3]) * c[3]);
    if (!(std::abs(length - 1.0) <= 1e-3))
        r.fail(ptr, jsonCompact(v) + " is not a unit quaternion (its length is " + formatFloat(static_cast<float>(length)) +
                        "; expected 1 within 1e-3)");
    return glm::quat(c[3], c[0], c[1], c[2]);
}

void readTransform(const JsonReader& r, const Json& v, const std::string& ptr, CharacterTransform& t) {
    r.object(v, ptr, {"translation", "rotation", "scale"});
    if (const Json* x = jsonFind(v, "translation")) t.translation = vec3(r, *x, jsonChild(ptr, "translation"));
    if (const Json* x = jsonFind(v, "rotation")) t.rotation = readRotation(r, *x, jsonChild(ptr, "rotation"));
    if (const Json* x = jsonFind(v, "scale")) t.scale = r.floatAtLeast(*x, jsonChild(ptr, "scale"), 0.0f, true);
}

int readLod(const JsonReader& r, const Json& v, const std::string& ptr) { return r.integerIn(v, ptr, 0, kMaxLodLevel); }

CharacterDesc readCharacter(const JsonReader& r, const Json& v, const std::string& ptr) {
    r.object(v, ptr, {"name", "scene", "transform", "pose", "morphOrder", "lod"});
    CharacterDesc c;
    if (const Json* x = jsonFind(v, "name")) {
        c.name = r.nonEmptyString(*x, jsonChild(ptr, "name"));
        if (c.name.find_first_not_of("0123456789") == std::string::npos)
            r.fail(jsonChild(ptr, "name"), "\"" + c.name + "\" is all digits: a character's index is its key already (choose a name)");
    }
    if (const Json* x = jsonFind(v, "scene")) c.scene = readPath(r, *x, jsonChild(ptr, "scene"), {"builtin:human"});
    if (const Json* x = jsonFind(v, "transform")) readTransform(r, *x, jsonChild(ptr, "transform"), c.transform);
    if (const Json* x = jsonFind(v, "pose")) readPose(r, *x, jsonChild(ptr, "pose"), c.pose);
    if (const Json* x = jsonFind(v, "morphOrder"))
        c.morphOrder = static_cast<MorphOrder>(r.choice(*x, jsonChild(ptr, "morphOrder"), {"afterSkinning", "beforeSkinning"}));
    if (const Json* x = jsonFind(v, "lod")) c.lod = readLod(r, *x, jsonChild(ptr, "lod"));
    return c;
}

// `characters` is the multi-character form; the one-character form's keys cannot stand beside it.
void readCharacters(const JsonReader& r, const Json& root, const Json& v, Job& job) {
    for (std::string_view single : {"scene", "pose", "morphOrder", "lod"})
        if (jsonFind(root, single))
            r.fail("/characters", "cannot be combined with /" + std::string(single) +
                                      ": a job gives its character at the top level (scene, pose, morphOrder, lod) or "
                                      "its characters in /characters, not both");
    r.array(v, "/characters", "an array of characters");
    if (v.empty()) r.fail("/characters", "expected at least one character");
    if (v.size() > static_cast<size_t>(kMaxCharacters))
        r.fail("/characters", std::to_string(v.size()) + " characters is more than the limit, " + std::to_string(kMaxCharacters));
    for (size_t i = 0; i < v.size(); ++i) {
        job.characters.push_back(readCharacter(r, v[i], jsonChild("/characters", i)));
        const std::string& name = job.characters.back().name;
        for (size_t k = 0; k < i && !name.empty(); ++k)
            if (job.characters[k].name == name)
                r.fail(jsonChild(jsonChild("/characters", i), "name"), "\"" + name + "\" is also the name of /characters/" + std::to_string(k));
    }
}

glm::vec4 readBackground(const JsonReader& r, const Json& v, const std::string& ptr) {
    if (v.is_string()) {
        const auto c = shading::hexToLinearRgba(v.get<std::string>());
        if (!c) r.fail(ptr, "expected a colour \"#rrggbb\" or \"#rrggbbaa\", got " + jsonCompact(v));
        return *c;
    }
    if (!v.is_array() || v.size() != 4)
        r.fail(ptr, "expected a colour \"#rrggbb\", \"#rrggbbaa\" or an array of 4 numbers, got " + jsonCompact(v));
    glm::vec4 c;
    for (int i = 0; i < 4; ++i) c[i] = r.floatAtLeast(v[i], jsonChild(ptr, static_cast<size_t>(i)), 0.0f);
    return c;
}

// The JSON number for a float: the shortest decimal that reads back as the same float, so the
// file says 0.15 rather than 0.15000000596046448.
Json floatValue(float f) {
    const std::string s = formatFloat(f);
    double d = 0.0;
    std::from_chars(s.data(), s.data() + s.size(), d);
    return static_cast<float>(d) == f ? Json(d) : Json(static_cast<double>(f));
}

Json vec3Value(glm::vec3 v) {
    return Json::array({floatValue(v.x), floatValue(v.y), floatValue(v.z)});
}

Json lightValue(const LightDesc& light) {
    Json j = Json::object();
    j["direction"] = vec3Value(light.direction);
    j["color"] = light.color;
    j["intensity"] = floatValue(light.intensity);
    return j;
}

Json poseValue(const PoseDesc& pose) {
    Json j = Json::object();
    // A pose file replaces the time and the clips, so they are not written beside it.
    if (pose.file.empty()) {
        j["time"] = floatValue(pose.time);
        // Absent clips mean "the scene's first animation"; [] means the rest pose.
        if (pose.clipsGiven || !pose.clips.empty()) {
            Json clips = Json::array();
            for (const ClipDesc& c : pose.clips)
                clips.push_back({{"name", c.name}, {"weight", floatValue(c.weight)}, {"speed", floatValue(c.speed)},
                                 {"offset", floatValue(c.offset)}, {"loop", c.loop}});
            j["clips"] = clips;
        }
    }
    Json weights = Json::object();
    for (const MorphWeightDesc& m : pose.morphWeights) weights[m.name] = floatValue(m.weight);
    j["morphWeights"] = weights;
    if (!pose.file.empty()) j["file"] = pose.file;
    return j;
}

// Pretty JSON with a 2-space indent, as nlohmann's dump(2), except that an array of scalars
// (a vector, a colour) stays on one line: "position": [0.0, 1.62, 0.75].
void writePretty(const Json& v, int indent, std::string& out) {
    const auto scalar = [](const Json& e) { return !e.is_structured(); };
    const std::string pad(static_cast<size_t>(indent) + 2, ' ');
    if (v.is_object() && !v.empty()) {
        out += "{\n";
        size_t i = 0;
        for (const auto& [key, value] : v.items()) {
            out += pad + Json(key).dump(-1, ' ', false, Json::error_handler_t::replace) + ": ";
            writePretty(value, indent + 2, out);
            out += ++i < v.size() ? ",\n" : "\n";
        }
        out += std::string(static_cast<size_t>(indent), ' ') + "}";
    } else if (v.is_array() && !v.empty() && !std::all_of(v.begin(), v.end(), scalar)) {
        out += "[\n";
        for (size_t i = 0; i < v.size(); ++i) {
            out += pad;
            writePretty(v[i], indent + 2, out);
            out += i + 1 < v.size() ? ",\n" : "\n";
        }
        out += std::string(static_cast<size_t>(indent), ' ') + "]";
    } else if (v.is_array() && !v.empty()) {
        out += "[";
        for (size_t i = 0; i < v.size(); ++i)
            out += (i ? ", " : "") + v[i].dump(-1, ' ', false, Json::error_handler_t::replace);
        out += "]";
    } else {
        out += v.dump(-1, ' ', false, Json::error_handler_t::replace);
    }
}

}  // namespace

bool CharacterTransform::identity() const {
    return translation == glm::vec3(0.0f) && rotation == glm::quat(1.0f, 0.0f, 0.0f, 0.0f) && scale == 1.0f;
}

glm::mat4 CharacterTransform::matrix() const {
    return trsMatrix(translation, glm::normalize(rotation), glm::vec3(scale));
}

std::vector<CharacterDesc> jobCharacters(const Job& job) {
    if (!job.characters.empty()) return job.characters;
    CharacterDesc c;
    c.scene = job.scene;
    c.pose = job.pose;
    c.morphOrder = job.morphOrder;
    c.lod = job.lod;
    return {c};
}

std::string characterPointer(const Job& job, std::size_t index, const std::string& key) {
    if (job.characters.empty()) return "/" + key;
    return "/characters/" + std::to_string(index) + "/" + key;
}

Job characterJob(const Job& job, std::size_t index) {
    if (job.characters.empty()) return job;
    Job one = job;
    const CharacterDesc& c = job.characters.at(index);
    one.scene = c.scene;
    one.pose = c.pose;
    one.morphOrder = c.morphOrder;
    one.lod = c.lod;
    one.characters.clear();
    return one;
}

std::string characterKeys(const Job& job) {
    const std::vector<CharacterDesc> characters = jobCharacters(job);
    std::string keys;
    for (std::size_t k = 0; k < characters.size(); ++k)
        keys += (k ? ", " : "") + std::to_string(k) + (characters[k].name.empty() ? "" : " or " + characters[k].name);
    return keys;
}

std::size_t characterIndex(const Job& job, const std::string& key, const std::string& what) {
    const std::vector<CharacterDesc> characters = jobCharacters(job);
    for (std::size_t k = 0; k < characters.size(); ++k)
        if (key == std::to_string(k) || (!characters[k].name.empty() && key == characters[k].name)) return k;
    throw InputError(what + " " + key + ": names no character of " + job.path + " (expected " + characterKeys(job) + ")");
}

void setPoseTime(Job& job, float time) {
    job.pose.time = time;
    for (CharacterDesc& c : job.characters) c.pose.time = time;
}

Job defaultJob() {
    Job job;
    job.path = "builtin:default";
    return job;
}

Job parseJob(const std::string& jsonText, const std::string& path) {
    const JsonReader r(path, jsonText);
    const Json& root = r.topObject({"scene", "environment", "camera", "output", "quality", "lighting", "sss", "bloom",
                                    "dof", "pose", "morphOrder", "lod", "characters", "skinning", "textures", "background",
                                    "profile"});

    Job job;
    job.path = path;
    if (const Json* x = jsonFind(root, "scene")) job.scene = readPath(r, *x, "/scene", {"builtin:human"});
    if (const Json* x = jsonFind(root, "environment")) job.environment = readPath(r, *x, "/environment", {"builtin:studio"});
    if (const Json* x = jsonFind(root, "camera")) readCamera(r, *x, "/camera", job.camera);
    if (const Json* x = jsonFind(root, "output")) readOutput(r, *x, "/output", job);
    if (const Json* x = jsonFind(root, "quality"))
        job.quality = static_cast<Quality>(r.choice(*x, "/quality", {"high", "medium", "low"}));
    if (const Json* x = jsonFind(root, "lighting")) readLighting(r, *x, "/lighting", job.lighting);
    if (const Json* x = jsonFind(root, "sss")) readSss(r, *x, "/sss", job.sss);
    if (const Json* x = jsonFind(root, "bloom")) readBloom(r, *x, "/bloom", job.bloom);
    if (const Json* x = jsonFind(root, "dof")) readDof(r, *x, "/dof", job.dof);
    if (const Json* x = jsonFind(root, "pose")) readPose(r, *x, "/pose", job.pose);
    if (const Json* x = jsonFind(root, "morphOrder"))
        job.morphOrder = static_cast<MorphOrder>(r.choice(*x, "/morphOrder", {"afterSkinning", "beforeSkinning"}));
    if (const Json* x = jsonFind(root, "lod")) job.lod = readLod(r, *x, "/lod");
    if (const Json* x = jsonFind(root, "characters")) readCharacters(r, root, *x, job);
    if (const Json* x = jsonFind(root, "skinning")) readSkinning(r, *x, "/skinning", job.skinning);
    if (const Json* x = jsonFind(root, "textures"))
        job.textures = static_cast<TextureEncoding>(r.choice(*x, "/textures", {"asLoaded", "ktx2"}));
    if (const Json* x = jsonFind(root, "background")) job.background = readBackground(r, *x, "/background");
    if (const Json* x = jsonFind(root, "profile")) {
        // A name without '/' that does not end in .json is a built-in profile; anything else a file.
        const std::string value = r.nonEmptyString(*x, "/profile");
        const bool file = value.find('/') != std::string::npos ||
                          (value.size() > 5 && value.compare(value.size() - 5, 5, ".json") == 0);
        job.profile = file ? readPath(r, *x, "/profile", {}) : value;
    }
    return job;
}

int clipWithNonFiniteTime(const PoseDesc& pose, float time) {
    for (std::size_t i = 0; i < pose.clips.size(); ++i)
        if (pose.clips[i].weight > 0.0f && !std::isfinite(time * pose.clips[i].speed + pose.clips[i].offset))
            return static_cast<int>(i);
    return -1;
}

Job loadJob(const std::string& path) {
    return parseJob(readInputFile(path, kMaxJobFileBytes, "a job file"), path);
}

void checkJobFiles(const Job& job) {
    const auto check = [&](const std::string& field, const std::string& file, std::uint64_t maxBytes, std::string_view what) {
        if (file.empty() || file.rfind("builtin:", 0) == 0) return;
        try {
            checkInputFile(file, maxBytes, what);
        } catch (const InputError& e) {
            throw InputError(job.path + ": " + field + ": " + e.what());
        }
    };
    const std::vector<CharacterDesc> characters = jobCharacters(job);
    for (std::size_t i = 0; i < characters.size(); ++i)
        check(characterPointer(job, i, "scene"), characters[i].scene, kMaxInputFileBytes, "a glTF file");
    check("/environment", job.environment, kMaxImageInputBytes, "an environment image");
    for (std::size_t i = 0; i < characters.size(); ++i)
        check(characterPointer(job, i, "pose/file"), characters[i].pose.file, kMaxJsonFileBytes, "a JSON file");
}

std::string jobToJson(const Job& job) {
    static constexpr const char* kQuality[] = {"high", "medium", "low"};
    static constexpr const char* kMorphOrder[] = {"afterSkinning", "beforeSkinning"};
    Json j = Json::object();
    if (job.characters.empty()) j["scene"] = job.scene;
    j["environment"] = job.environment;
    j["camera"] = {{"position", vec3Value(job.camera.position)}, {"target", vec3Value(job.camera.target)},
                   {"up", vec3Value(job.camera.up)},             {"fovY", floatValue(job.camera.fovYDegrees)},
                   {"near", floatValue(job.camera.near)},        {"far", floatValue(job.camera.far)}};
    j["output"] = {{"width", job.width}, {"height", job.height}, {"supersample", job.supersample}};
    j["quality"] = kQuality[static_cast<int>(job.quality)];
    j["lighting"] = {{"key", lightValue(job.lighting.key)},
                     {"fill", lightValue(job.lighting.fill)},
                     {"rim", lightValue(job.lighting.rim)}};
    j["sss"] = {{"strength", floatValue(job.sss.strength)}, {"width", floatValue(job.sss.widthMetres)}};
    j["bloom"] = {{"threshold", floatValue(job.bloom.threshold)},
                  {"intensity", floatValue(job.bloom.intensity)},
                  {"radius", floatValue(job.bloom.radius)}};
    j["dof"] = {{"enabled", job.dof.enabled},
                {"focalDistance", floatValue(job.dof.focalDistance)},
                {"focalRange", floatValue(job.dof.focalRange)},
                {"maxBlur", floatValue(job.dof.maxBlur)}};
    if (job.characters.empty()) {
        j["pose"] = poseValue(job.pose);
        j["morphOrder"] = kMorphOrder[static_cast<int>(job.morphOrder)];
        if (job.lod != 0) j["lod"] = job.lod;
    } else {
        Json characters = Json::array();
        for (const CharacterDesc& c : job.characters) {
            const glm::quat& q = c.transform.rotation;
            Json t = {{"translation", vec3Value(c.transform.translation)},
                      {"rotation", Json::array({floatValue(q.x), floatValue(q.y), floatValue(q.z), floatValue(q.w)})},
                      {"scale", floatValue(c.transform.scale)}};
            Json character = {{"scene", c.scene},
                              {"transform", t},
                              {"pose", poseValue(c.pose)},
                              {"morphOrder", kMorphOrder[static_cast<int>(c.morphOrder)]},
                              {"lod", c.lod}};
            if (!c.name.empty()) character["name"] = c.name;
            characters.push_back(std::move(character));
        }
        j["characters"] = characters;
    }
    j["skinning"] = {{"normalizeWeights", job.skinning.normalizeWeights}};
    j["textures"] = job.textures == TextureEncoding::Ktx2 ? "ktx2" : "asLoaded";
    j["background"] = Json::array({floatValue(job.background.r), floatValue(job.background.g),
                                   floatValue(job.background.b), floatValue(job.background.a)});
    if (!job.profile.empty()) j["profile"] = job.profile;
    std::string out;
    writePretty(j, 0, out);
    return out + "\n";
}

}  // namespace ohref::ref
