// ref/frame/profile.h: implementation profiles (docs/profiles.md).
//
// GL ES and WebGL leave some choices that the frame depends on to the implementation: how an fp16
// render target rounds and overflows, how many sub-pixel bits positions snap to, what a 24-bit
// depth attachment really holds, how precisely textures are filtered. A profile names the choices
// of one implementation, each measured there by a probe (`ohref-gles --probe`, `run.mjs --page probe.html`);
// rendering with it makes ohref decide as that implementation does, so that what still differs
// has a named cause. The choices ohref emulates are `emulated`; the others the probe measured are
// kept in `recorded`, as measured, for the reader and for the backends' tolerance files.
//
// A profile is a JSON file (profiles/*.json, built into the binary, or any file):
//   {"profile": "swiftshader",
//    "implementation": {"renderer": "...", "version": "...", "probe": "..."},
//    "emulated": {"fp16Store": {"rounding": "nearestEven", "overflow": "nan", "infinity": "nan",
//                               "subnormals": "kept"},
//                 "subPixelBits": 4, "unorm8Store": {"rounding": "nearestTiesEven"},
//                 "depthStorage": "float32"},
//    "recorded": {...}}
// The reference profile ("reference") is docs/pipeline.md's frame: toward zero, saturating, 8 bits.
#pragma once

#include "raster/formats.h"
#include "ref/scene/job.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace ohref::ref {

struct Profile {
    std::string name = "reference";
    raster::HalfStore halfStore;  // emulated: every RGBA16F/RGB16F store
    int subPixelBits = 8;         // emulated: window x, y snap to 1/2^bits pixel (4…8)
    raster::Unorm8Rounding unorm8 = raster::Unorm8Rounding::NearestTiesUp;  // emulated: every RGBA8 store
    raster::DepthStorage depth = raster::DepthStorage::Unorm24;              // emulated: the depth and shadow buffers
    nlohmann::ordered_json implementation = nlohmann::ordered_json::object();  // what was probed, as written
    nlohmann::ordered_json recorded = nlohmann::ordered_json::object();        // measured, not emulated

    bool isReference() const {
        return halfStore == raster::HalfStore{} && subPixelBits == 8 && unorm8 == raster::Unorm8Rounding::NearestTiesUp &&
               depth == raster::DepthStorage::Unorm24;
    }
};

// The names of the profiles built into the binary (profiles/*.json), "reference" first.
std::vector<std::string> builtinProfileNames();

// A profile by built-in name ("reference", "llvmpipe", "swiftshader") or as a file path (one
// with a '/' or ending in ".json"). "" is the reference. Throws InputError naming the file and the
// field, or the unknown name and the built-in ones.
Profile loadProfile(const std::string& nameOrPath);

// The profile of `job` (its "profile" key): loadProfile, with a failure named
// "<job>: /profile: ...".
Profile jobProfile(const Job& job);

// The profile a command renders with: `option` (--profile, when given; it becomes the job's
// "profile", and a failure is named "--profile: ...") or else the job's own (jobProfile).
Profile commandProfile(Job& job, const std::string& option);

// Parses profile JSON text; `file` names it in messages.
Profile parseProfile(const std::string& text, const std::string& file);

// The profile as its JSON file (what `ohref-gles --probe` writes); parseProfile reads it back equal.
std::string profileToJson(const Profile& profile);

// Makes this process render as `profile` says (raster::setHalfStore, raster::setSubPixelBits,
// raster::setUnorm8Rounding, raster::setDepthStorage).
// Call before any frame work (IBL included) starts, never while a frame renders.
void applyProfile(const Profile& profile);

// The profile applied for a scope, and the one before it restored at its end.
class ProfileScope {
  public:
    explicit ProfileScope(const Profile& profile);
    ~ProfileScope();
    ProfileScope(const ProfileScope&) = delete;
    ProfileScope& operator=(const ProfileScope&) = delete;

  private:
    raster::HalfStore savedStore_;
    int savedBits_;
    raster::Unorm8Rounding savedUnorm8_;
    raster::DepthStorage savedDepth_;
};

}  // namespace ohref::ref
