// ref/scene/builtin/builtin_studio.h: `builtin:studio`, a procedural HDR studio environment.
//
// An equirectangular image (2:1) of a dim grey studio with a vertical gradient, a large soft
// box key above-left-front, a strip light on the right and a rim box behind, with values well
// above 1 (the soft boxes reach 4). Deterministic; the same bits on every machine.
#pragma once

#include "ref/scene/environment.h"

namespace ohref::ref {

// width × width/2 pixels; the default 1024 × 512.
EnvironmentImage builtinStudio(int width = 1024);

}  // namespace ohref::ref
