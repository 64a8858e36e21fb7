// ref/facs.h: the 52 FACS (ARKit) blendshape names and how morph target names map onto them.
//
// PIPELINE.md "Inputs": morph targets are matched to the 52 FACS weights by name, in the ARKit
// alphabetical order listed there. Matching (documented in docs/scene.md) ignores case and the
// separators '_', '-', '.', ' ', accepts the side suffixes L/R/_L/_R/Left/Right/_left/_right
// for Left/Right, and strips one common prefix ("blendShape1.", "BS_", "ARKit_", ...): anything
// up to and including the last '.' and a leading "bs"/"arkit" word. `eyeBlink_L`,
// `EyeBlinkLeft` and `blendShape1.eyeBlinkLeft` all name eyeBlinkLeft.
#pragma once

#include <array>
#include <string_view>

namespace ohref::ref {

constexpr int kFacsCount = 52;

extern const std::array<std::string_view, kFacsCount> kFacsNames;

// The FACS index 0..51 that `targetName` names, or -1.
int facsIndex(std::string_view targetName);

}  // namespace ohref::ref
