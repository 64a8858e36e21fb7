// post/gpu_math.h: small GLSL functions as GPUs evaluate them, shared by the post passes.
#pragma once

#include <cmath>

namespace ohref::post {

// GLSL clamp(x, 0, 1) / HLSL saturate with the IEEE 754-2008 minNum/maxNum behaviour GPUs
// implement: a NaN argument gives the other operand, so NaN saturates to 0 (glm::clamp keeps it).
inline float saturate(float x) { return std::fmin(std::fmax(x, 0.0f), 1.0f); }

}  // namespace ohref::post
