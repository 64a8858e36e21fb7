// ref/scene/job.cpp: the strict job parser and writer (ref/scene/job.h, docs/job.md).
//
// Shape: the text is parsed into an ordered JSON tree (file order is kept, since morphWeights
// are kept in file order), with a parser callback that rejects duplicate keys. Then one function
// per section reads its object: unknown keys are rejected first, then each known key, if
// present, is read by a typed reader that names its JSON pointer on failure. Cross-field rules
// (far > near, up not parallel to the view direction, pose.file excludes clips and time) are
// checked once the section is read, naming the key the user gave.
#include "ref/scene/job.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/scene/facs.h"
#include "shading/color.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <string_view>

namespace ohref::ref {

namespace {

using Json = nlohmann::ordered_json;

constexpr int kMaxImageSize = 16384;
constexpr int kMaxSupersample = 8;

// The shortest decimal that reads back as `f` (std::to_chars' round-trip guarantee).
std::string formatFloat(float f) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, f);
    return std::string(buf, res.ptr);
}

// A JSON value as it appears in messages: compact, cut after 60 characters.
std::string compact(const Json& v) {
    std::string s = v.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
}

// RFC 6901: "~" is written "~0" and "/" is written "~1" inside a reference token.
std::string child(const std::string& pointer, std::string_view key) {
    std::string out = pointer + "/";
    for (char ch : key) {
        if (ch == '~') out += "~0";
        else if (ch == '/') out += "~1";
        else out += ch;
    }
    return out;
}

std::string child(const std::string& pointer, size_t index) {
    return pointer + "/" + std::to_string(index);
}

std::string joinNames(std::initializer_list<std::string_view> names) {
    std::string out;
    for (std::string_view n : names) {
        if (!out.empty()) out += ", ";
        out += n;
    }
    return out;
}

// Reads one job's JSON; every failure is "<job path>: <pointer>: <problem>".
class Reader {
  public:
    explicit Reader(std::string jobPath) : jobPath_(std::move(jobPath)) {}

    [[noreturn]] void fail(const std::string& pointer, const std::string& what) const {
        throw InputError(jobPath_ + ": " + (pointer.empty() ? std::string() : pointer + ": ") + what);
    }

    // The object at `pointer`, after rejecting any key not in `allowed`.
    const Json& object(const Json& v, const std::string& pointer,
                       std::initializer_list<std::string_view> allowed) const {
        if (!v.is_object()) fail(pointer, "expected an object, got " + compact(v));
        for (const auto& [key, value] : v.items()) {
            bool known = false;
            for (std::string_view a : allowed) known = known || key == a;
            if (!known) fail(child(pointer, key), "unknown key (expected one of: " + joinNames(allowed) + ")");
        }
        return v;
    }

    // A finite number that is also finite as a float (what the Job stores).
    float number(const Json& v, const std::string& pointer) const {
        if (!v.is_number()) fail(pointer, "expected a number, got " + compact(v));
        const double d = v.get<double>();
        const float f = static_cast<float>(d);
        if (!std::isfinite(d) || !std::isfinite(f)) fail(pointer, compact(v) + " is not a finite float");
        return f;
    }

    // A number in [lo, hi], (lo, hi), [lo, hi) or (lo, hi]: the brackets are in the message.
    float numberIn(const Json& v, const std::string& pointer, float lo, float hi, bool loOpen = false,
                   bool hiOpen = false) const {
        const float f = number(v, pointer);
        if ((loOpen ? f <= lo : f < lo) || (hiOpen ? f >= hi : f > hi))
            fail(pointer, compact(v) + " is out of range " + (loOpen ? "(" : "[") + formatFloat(lo) + ", " +
                              formatFloat(hi) + (hiOpen ? ")" : "]"));
        return f;
    }

    // A number >= lo (or > lo when `open`).
    float numberAtLeast(const Json& v, const std::string& pointer, float lo, bool open = false) const {
        const float f = number(v, pointer);
        if (open ? f <= lo : f < lo)
            fail(pointer, compact(v) + " is out of range: expected " + (open ? "> " : ">= ") + formatFloat(lo));
        return f;
    }

    // An integer in [lo, hi]; 1920.0 counts as the integer 1920, 1920.5 does not.
    int integerIn(const Json& v, const std::string& pointer, int lo, int hi) const {
        if (!v.is_number()) fail(pointer, "expected an integer, got " + compact(v));
        double d = 0.0;
        if (v.is_number_unsigned()) {
            const auto u = v.get<std::uint64_t>();
            d = u > static_cast<std::uint64_t>(hi) ? static_cast<double>(hi) + 1.0 : static_cast<double>(u);
        } else if (v.is_number_integer()) {
            d = static_cast<double>(v.get<std::int64_t>());
        } else {
            d = v.get<double>();
            if (!std::isfinite(d) || d != std::floor(d)) fail(pointer, "expected an integer, got " + compact(v));
        }
        if (d < lo || d > hi)
            fail(pointer, compact(v) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return static_cast<int>(d);
    }

    bool boolean(const Json& v, const std::string& pointer) const {
        if (!v.is_boolean()) fail(pointer, "expected true or false, got " + compact(v));
        return v.get<bool>();
    }

    std::string string(const Json& v, const std::string& pointer) const {
        if (!v.is_string()) fail(pointer, "expected a string, got " + compact(v));
        return v.get<std::string>();
    }

    std::string nonEmptyString(const Json& v, const std::string& pointer) const {
        std::string s = string(v, pointer);
        if (s.empty()) fail(pointer, "expected a non-empty string");
        return s;
    }

    glm::vec3 vec3(const Json& v, const std::string& pointer) const {
        if (!v.is_array() || v.size() != 3) fail(pointer, "expected an array of 3 numbers, got " + compact(v));
        return {number(v[0], child(pointer, 0)), number(v[1], child(pointer, 1)), number(v[2], child(pointer, 2))};
    }

    // A direction: 3 numbers, not all zero (its length must survive float arithmetic).
    glm::vec3 direction(const Json& v, const std::string& pointer) const {
        const glm::vec3 d = vec3(v, pointer);
        if (!(glm::dot(d, d) > 0.0f)) fail(pointer, compact(v) + " is not a direction: expected a non-zero vector");
        return d;
    }

    // One of `names`, returned as its index.
    int choice(const Json& v, const std::string& pointer, std::initializer_list<std::string_view> names) const {
        std::string quoted;
        for (std::string_view n : names) quoted += (quoted.empty() ? "\"" : ", \"") + std::string(n) + "\"";
        if (!v.is_string()) fail(pointer, "expected one of " + quoted + ", got " + compact(v));
        int i = 0;
        for (std::string_view n : names) {
            if (v.get<std::string>() == n) return i;
            ++i;
        }
        fail(pointer, "expected one of " + quoted + ", got " + compact(v));
    }

    // A light colour: "#rrggbb" (a light has no alpha, so "#rrggbbaa" is rejected, not ignored).
    std::string lightColor(const Json& v, const std::string& pointer) const {
        const std::string s = v.is_string() ? v.get<std::string>() : std::string();
        if (!v.is_string() || s.size() != 7 || !shading::parseHexColor(s))
            fail(pointer, "expected a colour \"#rrggbb\", got " + compact(v));
        return s;
    }

    // A path in the job: "builtin:<name>" with a name in `builtins`, an absolute path as is, or
    // a path relative to the job file's folder, joined and lexically normalised.
    std::string path(const Json& v, const std::string& pointer,
                     std::initializer_list<std::string_view> builtins) const {
        const std::string s = nonEmptyString(v, pointer);
        if (s.starts_with("builtin:")) {
            for (std::string_view b : builtins)
                if (s == b) return s;
            fail(pointer, compact(v) + " is not a built-in (expected " +
                              (builtins.size() ? joinNames(builtins) : std::string("a file path")) + ")");
        }
        const std::filesystem::path p(s);
        if (p.is_absolute()) return s;
        return (std::filesystem::path(jobPath_).parent_path() / p).lexically_normal().string();
    }

  private:
    std::string jobPath_;
};

// `obj[key]` or null when absent.
const Json* find(const Json& obj, std::string_view key) {
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
}

void readCamera(const Reader& r, const Json& v, const std::string& ptr, CameraDesc& cam) {
    r.object(v, ptr, {"position", "target", "up", "fovY", "near", "far"});
    if (const Json* x = find(v, "position")) cam.position = r.vec3(*x, child(ptr, "position"));
    if (const Json* x = find(v, "target")) cam.target = r.vec3(*x, child(ptr, "target"));
    if (const Json* x = find(v, "up")) cam.up = r.direction(*x, child(ptr, "up"));
    if (const Json* x = find(v, "fovY")) cam.fovYDegrees = r.numberIn(*x, child(ptr, "fovY"), 0.0f, 180.0f, true, true);
    if (const Json* x = find(v, "near")) cam.near = r.numberAtLeast(*x, child(ptr, "near"), 0.0f, true);
    if (const Json* x = find(v, "far")) cam.far = r.number(*x, child(ptr, "far"));

    // The view frame must exist: a view direction, and an up that is not along it. In double,
    // so the test does not depend on float cancellation; 1e-6 is ~0.00006 degrees.
    const glm::dvec3 view = glm::dvec3(cam.target) - glm::dvec3(cam.position);
    const bool targetGiven = find(v, "target") != nullptr;
    if (glm::length(view) == 0.0)
        r.fail(child(ptr, targetGiven ? "target" : "position"), "the camera's target equals its position");
    const glm::dvec3 side = glm::cross(glm::normalize(glm::dvec3(cam.up)), glm::normalize(view));
    if (glm::length(side) < 1e-6) {
        const bool upGiven = find(v, "up") != nullptr;
        r.fail(child(ptr, upGiven ? "up" : (targetGiven ? "target" : "position")),
               "up is parallel to the view direction (target - position)");
    }
    if (!(cam.far > cam.near)) {
        if (find(v, "far"))
            r.fail(child(ptr, "far"), formatFloat(cam.far) + " must be greater than near (" + formatFloat(cam.near) + ")");
        r.fail(child(ptr, "near"), formatFloat(cam.near) + " must be less than far (" + formatFloat(cam.far) + ")");
    }
}

void readOutput(const Reader& r, const Json& v, const std::string& ptr, Job& job) {
    r.object(v, ptr, {"width", "height", "supersample"});
    if (const Json* x = find(v, "width")) job.width = r.integerIn(*x, child(ptr, "width"), 1, kMaxImageSize);
    if (const Json* x = find(v, "height")) job.height = r.integerIn(*x, child(ptr, "height"), 1, kMaxImageSize);
    if (const Json* x = find(v, "supersample")) job.supersample = r.integerIn(*x, child(ptr, "supersample"), 1, kMaxSupersample);
}

// A light given partially keeps the defaults of its other fields.
void readLight(const Reader& r, const Json& v, const std::string& ptr, LightDesc& light) {
    r.object(v, ptr, {"direction", "color", "intensity"});
    if (const Json* x = find(v, "direction")) light.direction = r.direction(*x, child(ptr, "direction"));
    if (const Json* x = find(v, "color")) light.color = r.lightColor(*x, child(ptr, "color"));
    if (const Json* x = find(v, "intensity")) light.intensity = r.numberAtLeast(*x, child(ptr, "intensity"), 0.0f);
}

void readLighting(const Reader& r, const Json& v, const std::string& ptr, Lighting& lighting) {
    r.object(v, ptr, {"key", "fill", "rim"});
    if (const Json* x = find(v, "key")) readLight(r, *x, child(ptr, "key"), lighting.key);
    if (const Json* x = find(v, "fill")) readLight(r, *x, child(ptr, "fill"), lighting.fill);
    if (const Json* x = find(v, "rim")) readLight(r, *x, child(ptr, "rim"), lighting.rim);
}

void readSss(const Reader& r, const Json& v, const std::string& ptr, SssDesc& sss) {
    r.object(v, ptr, {"strength", "width"});
    if (const Json* x = find(v, "strength")) sss.strength = r.numberIn(*x, child(ptr, "strength"), 0.0f, 1.0f);
    if (const Json* x = find(v, "width")) sss.widthMetres = r.numberAtLeast(*x, child(ptr, "width"), 0.0f, true);
}

void readBloom(const Reader& r, const Json& v, const std::string& ptr, BloomDesc& bloom) {
    r.object(v, ptr, {"threshold", "intensity", "radius"});
    if (const Json* x = find(v, "threshold")) bloom.threshold = r.numberAtLeast(*x, child(ptr, "threshold"), 0.0f);
    if (const Json* x = find(v, "intensity")) bloom.intensity = r.numberAtLeast(*x, child(ptr, "intensity"), 0.0f);
    if (const Json* x = find(v, "radius")) bloom.radius = r.numberIn(*x, child(ptr, "radius"), 0.0f, 1.0f);
}

void readDof(const Reader& r, const Json& v, const std::string& ptr, DofDesc& dof) {
    r.object(v, ptr, {"enabled", "focalDistance", "focalRange", "maxBlur"});
    if (const Json* x = find(v, "enabled")) dof.enabled = r.boolean(*x, child(ptr, "enabled"));
    if (const Json* x = find(v, "focalDistance"))
        dof.focalDistance = r.numberAtLeast(*x, child(ptr, "focalDistance"), 0.0f, true);
    if (const Json* x = find(v, "focalRange"))
        dof.focalRange = r.numberAtLeast(*x, child(ptr, "focalRange"), 0.0f, true);
    if (const Json* x = find(v, "maxBlur")) dof.maxBlur = r.numberIn(*x, child(ptr, "maxBlur"), 0.0f, 64.0f);
}

ClipDesc readClip(const Reader& r, const Json& v, const std::string& ptr) {
    r.object(v, ptr, {"name", "weight", "speed", "offset", "loop"});
    ClipDesc clip;
    const Json* name = find(v, "name");
    if (!name) r.fail(ptr, "missing required key \"name\"");
    clip.name = r.nonEmptyString(*name, child(ptr, "name"));
    if (const Json* x = find(v, "weight")) clip.weight = r.numberAtLeast(*x, child(ptr, "weight"), 0.0f);
    if (const Json* x = find(v, "speed")) clip.speed = r.number(*x, child(ptr, "speed"));
    if (const Json* x = find(v, "offset")) clip.offset = r.number(*x, child(ptr, "offset"));
    if (const Json* x = find(v, "loop")) clip.loop = r.boolean(*x, child(ptr, "loop"));
    return clip;
}

// FACS name -> weight, in file order; names matched as morph targets are (ref/scene/facs.h), and two
// spellings of one FACS weight are an error rather than "the last one wins".
void readMorphWeights(const Reader& r, const Json& v, const std::string& ptr,
                      std::vector<std::pair<int, float>>& out) {
    if (!v.is_object()) r.fail(ptr, "expected an object of FACS name: weight, got " + compact(v));
    out.clear();
    for (const auto& [name, weight] : v.items()) {
        const std::string p = child(ptr, name);
        const int index = facsIndex(name);
        if (index < 0) r.fail(p, "unknown FACS name (expected one of the 52 ARKit names, e.g. eyeBlinkLeft)");
        for (const auto& [seen, w] : out)
            if (seen == index)
                r.fail(p, "names " + std::string(kFacsNames[index]) + ", which is already set in this object");
        out.emplace_back(index, r.numberIn(weight, p, 0.0f, 1.0f));
    }
}

void readPose(const Reader& r, const Json& v, const std::string& ptr, PoseDesc& pose) {
    r.object(v, ptr, {"time", "clips", "morphWeights", "file"});
    if (const Json* x = find(v, "time")) pose.time = r.number(*x, child(ptr, "time"));
    if (const Json* x = find(v, "clips")) {
        const std::string p = child(ptr, "clips");
        if (!x->is_array()) r.fail(p, "expected an array of clips, got " + compact(*x));
        pose.clips.clear();
        for (size_t i = 0; i < x->size(); ++i) pose.clips.push_back(readClip(r, (*x)[i], child(p, i)));
        pose.clipsGiven = true;
    }
    if (const Json* x = find(v, "morphWeights")) readMorphWeights(r, *x, child(ptr, "morphWeights"), pose.morphWeights);
    if (const Json* x = find(v, "file")) {
        pose.file = r.path(*x, child(ptr, "file"), {});
        for (std::string_view replaced : {"clips", "time"})
            if (find(v, replaced))
                r.fail(child(ptr, "file"), "cannot be combined with " + child(ptr, replaced) +
                                               ": a pose file replaces the clips and the time");
    }
}

glm::vec4 readBackground(const Reader& r, const Json& v, const std::string& ptr) {
    if (v.is_string()) {
        const auto c = shading::hexToLinearRgba(v.get<std::string>());
        if (!c) r.fail(ptr, "expected a colour \"#rrggbb\" or \"#rrggbbaa\", got " + compact(v));
        return *c;
    }
    if (!v.is_array() || v.size() != 4)
        r.fail(ptr, "expected a colour \"#rrggbb\", \"#rrggbbaa\" or an array of 4 numbers, got " + compact(v));
    glm::vec4 c;
    for (int i = 0; i < 4; ++i) c[i] = r.numberAtLeast(v[i], child(ptr, static_cast<size_t>(i)), 0.0f);
    return c;
}

// One open object or array while parsing, for duplicate-key detection and its pointer.
struct ParseFrame {
    bool isObject = false;
    std::vector<std::string> keys;  // keys seen so far (objects)
    std::string key;                // the current key (objects)
    long index = -1;                // the current element (arrays)
};

// Parses the text, rejecting malformed JSON and duplicate keys (nlohmann would keep the last).
Json parseText(const Reader& r, const std::string& text) {
    std::vector<ParseFrame> stack;
    const auto elementStarts = [&] {
        if (!stack.empty() && !stack.back().isObject) ++stack.back().index;
    };
    const Json::parser_callback_t callback = [&](int, Json::parse_event_t event, Json& parsed) {
        switch (event) {
        case Json::parse_event_t::object_start: elementStarts(); stack.push_back({true, {}, {}, -1}); break;
        case Json::parse_event_t::array_start: elementStarts(); stack.push_back({false, {}, {}, -1}); break;
        case Json::parse_event_t::object_end:
        case Json::parse_event_t::array_end: stack.pop_back(); break;
        case Json::parse_event_t::value: elementStarts(); break;
        case Json::parse_event_t::key: {
            ParseFrame& top = stack.back();
            top.key = parsed.get<std::string>();
            for (const std::string& k : top.keys) {
                if (k != top.key) continue;
                std::string pointer;
                for (const ParseFrame& f : stack)
                    pointer = f.isObject ? child(pointer, f.key) : child(pointer, static_cast<size_t>(f.index));
                r.fail(pointer, "duplicate key");
            }
            top.keys.push_back(top.key);
            break;
        }
        }
        return true;
    };
    try {
        return Json::parse(text, callback);
    } catch (const Json::parse_error& e) {
        // nlohmann's text is "[json.exception.parse_error.101] parse error at line L, column C: why".
        std::string what = e.what();
        if (const size_t p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
        if (what.starts_with("parse error")) what = what.substr(std::string_view("parse error").size());
        const std::string byte = " (byte " + std::to_string(e.byte) + ")";
        if (const size_t p = what.find(": "); what.starts_with(" at line") && p != std::string::npos)
            what = what.substr(0, p) + byte + what.substr(p);
        else
            what += byte;
        r.fail("", "malformed JSON" + what);
    } catch (const Json::exception& e) {
        // Number overflow ("1e400") and the like: no position from nlohmann, so the text it quotes.
        std::string what = e.what();
        if (const size_t p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
        r.fail("", "malformed JSON: " + what);
    }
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
    for (const auto& [index, w] : pose.morphWeights)
        weights[std::string(kFacsNames.at(static_cast<size_t>(index)))] = floatValue(w);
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

Job defaultJob() {
    Job job;
    job.path = "builtin:default";
    return job;
}

Job parseJob(const std::string& jsonText, const std::string& path) {
    const Reader r(path);
    const Json root = parseText(r, jsonText);
    if (!root.is_object()) r.fail("", "expected a JSON object at the top level, got " + compact(root));
    r.object(root, "", {"scene", "environment", "camera", "output", "quality", "lighting", "sss", "bloom", "dof",
                        "pose", "morphOrder", "background"});

    Job job;
    job.path = path;
    if (const Json* x = find(root, "scene")) job.scene = r.path(*x, "/scene", {"builtin:human"});
    if (const Json* x = find(root, "environment")) job.environment = r.path(*x, "/environment", {"builtin:studio"});
    if (const Json* x = find(root, "camera")) readCamera(r, *x, "/camera", job.camera);
    if (const Json* x = find(root, "output")) readOutput(r, *x, "/output", job);
    if (const Json* x = find(root, "quality"))
        job.quality = static_cast<Quality>(r.choice(*x, "/quality", {"high", "medium", "low"}));
    if (const Json* x = find(root, "lighting")) readLighting(r, *x, "/lighting", job.lighting);
    if (const Json* x = find(root, "sss")) readSss(r, *x, "/sss", job.sss);
    if (const Json* x = find(root, "bloom")) readBloom(r, *x, "/bloom", job.bloom);
    if (const Json* x = find(root, "dof")) readDof(r, *x, "/dof", job.dof);
    if (const Json* x = find(root, "pose")) readPose(r, *x, "/pose", job.pose);
    if (const Json* x = find(root, "morphOrder"))
        job.morphOrder = static_cast<MorphOrder>(r.choice(*x, "/morphOrder", {"afterSkinning", "beforeSkinning"}));
    if (const Json* x = find(root, "background")) job.background = readBackground(r, *x, "/background");
    return job;
}

Job loadJob(const std::string& path) {
    return parseJob(readFile(path), path);
}

std::string jobToJson(const Job& job) {
    static constexpr const char* kQuality[] = {"high", "medium", "low"};
    static constexpr const char* kMorphOrder[] = {"afterSkinning", "beforeSkinning"};
    Json j = Json::object();
    j["scene"] = job.scene;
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
    j["pose"] = poseValue(job.pose);
    j["morphOrder"] = kMorphOrder[static_cast<int>(job.morphOrder)];
    j["background"] = Json::array({floatValue(job.background.r), floatValue(job.background.g),
                                   floatValue(job.background.b), floatValue(job.background.a)});
    std::string out;
    writePretty(j, 0, out);
    return out + "\n";
}

}  // namespace ohref::ref
