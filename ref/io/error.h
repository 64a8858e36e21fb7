// ref/io/error.h: how bad input travels from the boundary to `main`.
//
// Every check at the boundary (files, glTF, job JSON, pose files, the command line) throws an
// InputError whose message already names the place, what was wrong and what was expected, e.g.
//   "scene.glb: accessor 14 (JOINTS_0): index 73 exceeds skin joints (68)"
//   "job.json: /lighting/key/intensity: expected a number, got \"bright\"".
// `main` catches it, prints "ohref: <message>" and exits with kExitBadInput. Nothing below the
// boundary repairs input silently. Invariants inside the passes are CHECKs (always on) that
// abort with the pass and place (OHREF_CHECK, raster/check.h); they are programming errors,
// not bad input.
#pragma once

#include "raster/check.h"

#include <stdexcept>
#include <string>

namespace ohref {

constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;

// Bad input: a message for the user, ending up as `ohref: <what()>` and exit code 2.
class InputError : public std::runtime_error {
  public:
    explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace ohref
