// ref/scene/facs.h: the 52 FACS (ARKit) blendshape names and how morph target names map onto them.
//
// docs/pipeline.md §2: morph targets are matched to the 52 FACS weights by name, in the ARKit
// alphabetical order listed there. Matching (docs/scene.md) ignores case and the separators
// '_', '-', '.', ' '; drops a namespace prefix up to the last '.' ("blendShape1.jawOpen"); then
// tries the name as it is, then with a short side suffix spelled out (a trailing l/r, as in
// "eyeBlink_L" or "eyeBlinkR", only when the name does not match as it is: "mouthFunnel" ends
// in l itself), then the same without a leading "arkit" or "bs" ("BS_mouthSmile_L").
#pragma once

#include <array>
#include <string_view>

namespace ohref::ref {

constexpr int kFacsCount = 52;

extern const std::array<std::string_view, kFacsCount> kFacsNames;

// The FACS index 0..51 that `targetName` names, or -1.
int facsIndex(std::string_view targetName);

}  // namespace ohref::ref
