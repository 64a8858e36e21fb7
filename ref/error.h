// ref/error.h: how bad input travels from the boundary to `main`.
//
// Every check at the boundary (files, glTF, job JSON, pose files, the command line) throws an
// InputError whose message already names the place, what was wrong and what was expected, e.g.
//   "scene.glb: accessor 14 (JOINTS_0): index 73 exceeds skin joints (68)"
//   "job.json: /lighting/key/intensity: expected a number, got \"bright\"".
// `main` catches it, prints "ohref: <message>" and exits with kExitBadInput. Nothing below the
// boundary repairs input silently. Invariants inside the passes are CHECKs (always on) that
// abort with the pass and place; they are programming errors, not bad input.
#pragma once

#include <cstdio>
#include <cstdlib>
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

[[noreturn]] inline void checkFailed(const char* expr, const char* file, int line, const char* what) {
    std::fprintf(stderr, "ohref: internal check failed at %s:%d: %s (%s)\n", file, line, what, expr);
    std::abort();
}

}  // namespace ohref

// Always-on invariant check for pass boundaries (sizes, formats, indices in range).
#define OHREF_CHECK(cond, what) \
    do { if (!(cond)) ::ohref::checkFailed(#cond, __FILE__, __LINE__, what); } while (0)
