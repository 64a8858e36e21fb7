#include "ref/frame/profile.h"

#include "raster/setup.h"
#include "ref/io/error.h"
#include "ref/io/input_file.h"
#include "ref/io/json_reader.h"

#include <algorithm>
#include <string_view>

namespace ohref::ref {

namespace {

using Json = JsonReader::Json;

struct BuiltinProfile {
    const char* name;
    const char* text;
};

// profiles/*.json, embedded at configure time (CMakeLists.txt, ohref_embed_profiles).
#include "builtin_profiles.inc"

constexpr std::string_view kRounding[] = {"towardZero", "nearestEven"};
constexpr std::string_view kOverflow[] = {"saturate", "infinity", "nan", "infinityOrNaN"};

void readHalfStore(const JsonReader& r, const Json& v, const std::string& ptr, raster::HalfStore& store) {
    const Json& o = r.object(v, ptr, {"rounding", "overflow", "infinity", "subnormals"});
    if (const Json* x = jsonFind(o, "rounding"))
        store.rounding = static_cast<raster::HalfRounding>(r.choice(*x, ptr + "/rounding", {"towardZero", "nearestEven"}));
    if (const Json* x = jsonFind(o, "overflow"))
        store.overflow = static_cast<raster::HalfOverflow>(
            r.choice(*x, ptr + "/overflow", {"saturate", "infinity", "nan", "infinityOrNaN"}));
    if (const Json* x = jsonFind(o, "infinity"))
        store.infinity = static_cast<raster::HalfOverflow>(r.choice(*x, ptr + "/infinity", {"saturate", "infinity", "nan"}));
    if (const Json* x = jsonFind(o, "subnormals"))
        store.flushSubnormals = r.choice(*x, ptr + "/subnormals", {"kept", "flushed"}) == 1;
}

bool isPath(const std::string& s) {
    return s.find('/') != std::string::npos || (s.size() > 5 && s.compare(s.size() - 5, 5, ".json") == 0);
}

}  // namespace

std::vector<std::string> builtinProfileNames() {
    std::vector<std::string> names{"reference"};
    for (const BuiltinProfile& p : kBuiltinProfiles)
        if (std::string_view(p.name) != "reference") names.emplace_back(p.name);
    return names;
}

Profile parseProfile(const std::string& text, const std::string& file) {
    const JsonReader r(file, text);
    const Json& root = r.topObject({"profile", "implementation", "emulated", "recorded"});
    Profile p;
    p.name = r.nonEmptyString(r.required(root, "", "profile", "the profile's name"), "/profile");
    if (const Json* x = jsonFind(root, "implementation")) p.implementation = r.object(*x, "/implementation");
    if (const Json* x = jsonFind(root, "emulated")) {
        const Json& e = r.object(*x, "/emulated", {"fp16Store", "subPixelBits", "unorm8Store", "depthStorage"});
        if (const Json* h = jsonFind(e, "fp16Store")) readHalfStore(r, *h, "/emulated/fp16Store", p.halfStore);
        if (const Json* b = jsonFind(e, "subPixelBits")) p.subPixelBits = r.integerIn(*b, "/emulated/subPixelBits", 4, 8);
        if (const Json* u = jsonFind(e, "unorm8Store")) {
            const Json& o = r.object(*u, "/emulated/unorm8Store", {"rounding"});
            if (const Json* k = jsonFind(o, "rounding"))
                p.unorm8 = static_cast<raster::Unorm8Rounding>(
                    r.choice(*k, "/emulated/unorm8Store/rounding", {"nearestTiesUp", "nearestTiesEven"}));
        }
        if (const Json* d = jsonFind(e, "depthStorage"))
            p.depth = static_cast<raster::DepthStorage>(r.choice(*d, "/emulated/depthStorage", {"unorm24", "float32"}));
    }
    if (const Json* x = jsonFind(root, "recorded")) p.recorded = r.object(*x, "/recorded");
    return p;
}

Profile loadProfile(const std::string& nameOrPath) {
    if (nameOrPath.empty() || nameOrPath == "reference") return Profile{};
    if (isPath(nameOrPath)) return parseProfile(readInputFile(nameOrPath, kMaxJsonFileBytes, "a JSON file"), nameOrPath);
    for (const BuiltinProfile& p : kBuiltinProfiles)
        if (nameOrPath == p.name) return parseProfile(p.text, std::string("profiles/") + p.name + ".json");
    std::string known;
    for (const std::string& n : builtinProfileNames()) known += (known.empty() ? "\"" : ", \"") + n + "\"";
    throw InputError("unknown profile \"" + nameOrPath + "\" (the built-in profiles are " + known +
                     "; a profile file is given by a path ending in .json)");
}

Profile jobProfile(const Job& job) {
    if (job.profile.empty()) return Profile{};
    try {
        return loadProfile(job.profile);
    } catch (const InputError& e) {
        throw InputError(job.path + ": /profile: " + e.what());
    }
}

Profile commandProfile(Job& job, const std::string& option) {
    if (option.empty()) return jobProfile(job);
    try {
        Profile profile = loadProfile(option);
        job.profile = option;
        return profile;
    } catch (const InputError& e) {
        throw InputError(std::string("--profile: ") + e.what());
    }
}

std::string profileToJson(const Profile& p) {
    Json j = Json::object();
    j["profile"] = p.name;
    j["implementation"] = p.implementation;
    Json store = Json::object();
    store["rounding"] = kRounding[static_cast<int>(p.halfStore.rounding)];
    store["overflow"] = kOverflow[static_cast<int>(p.halfStore.overflow)];
    store["infinity"] = kOverflow[static_cast<int>(p.halfStore.infinity)];
    store["subnormals"] = p.halfStore.flushSubnormals ? "flushed" : "kept";
    j["emulated"] = Json::object();
    j["emulated"]["fp16Store"] = store;
    j["emulated"]["subPixelBits"] = p.subPixelBits;
    j["emulated"]["unorm8Store"] = {{"rounding", p.unorm8 == raster::Unorm8Rounding::NearestTiesEven ? "nearestTiesEven" : "nearestTiesUp"}};
    j["emulated"]["depthStorage"] = p.depth == raster::DepthStorage::Float32 ? "float32" : "unorm24";
    j["recorded"] = p.recorded;
    return j.dump(2) + "\n";
}

void applyProfile(const Profile& profile) {
    raster::setHalfStore(profile.halfStore);
    raster::setSubPixelBits(profile.subPixelBits);
    raster::setUnorm8Rounding(profile.unorm8);
    raster::setDepthStorage(profile.depth);
}

ProfileScope::ProfileScope(const Profile& profile)
    : savedStore_(raster::halfStore()), savedBits_(raster::subPixelBits()), savedUnorm8_(raster::unorm8Rounding()),
      savedDepth_(raster::depthStorage()) {
    applyProfile(profile);
}

ProfileScope::~ProfileScope() {
    raster::setHalfStore(savedStore_);
    raster::setSubPixelBits(savedBits_);
    raster::setUnorm8Rounding(savedUnorm8_);
    raster::setDepthStorage(savedDepth_);
}

}  // namespace ohref::ref
