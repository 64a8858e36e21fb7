// shading/lights.h: the engine's three-point directional lighting (key, fill, rim) as shading
// values.
//
// docs/pipeline.md §1 and "Defaults": a light's `direction` is the direction the light
// travels, so the unit vector towards the light is L = −normalize(direction); its hex colour is
// sRGB-encoded and decoded with the exact sRGB curve (shading/color.h hexToLinear); radiance =
// linear colour × intensity, the irradiance on a surface facing the light. The key light is the
// one the shadow map is rendered from (docs/pipeline.md §5.3) and the one its PCF term attenuates.
//
// Plain values in, plain values out: this unit knows nothing of the job (ref/scene/job.cpp parses and
// validates the JSON and reports errors with their place). What cannot be turned into a light
// (a bad colour, a zero or non-finite direction, a non-finite intensity) throws
// std::invalid_argument naming the value, and is never repaired; after the job parser's checks
// that is a programming error. Not here: the BRDF (shading/brdf), shadows.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <string_view>

namespace ohref::shading {

struct DirectionalLight {
    glm::vec3 toLight{0.0f, 0.0f, 1.0f};  // unit, world space, from the surface towards the light
    glm::vec3 radiance{0.0f};             // linear RGB, colour × intensity
};

// key, fill and rim, in that order wherever they are listed.
struct LightRig {
    DirectionalLight key, fill, rim;
};

// toLight = −normalize(direction) in float (glm: v·(1/sqrt(v·v))), radiance = hexToLinear(hex) ×
// intensity (shading/color.h: "#rrggbb" or "#rrggbbaa", alpha ignored). Throws
// std::invalid_argument when the colour does not parse, the direction is not finite or its
// squared length is not a finite normal float, or the intensity is not finite.
DirectionalLight makeDirectionalLight(glm::vec3 direction, std::string_view hexColor, float intensity);

// The rig from the job's three lights, each array in the order key, fill, rim (docs/pipeline.md
// "Defaults"). Throws as makeDirectionalLight does.
LightRig makeLightRig(const std::array<glm::vec3, 3>& directions, const std::array<std::string_view, 3>& hexColors,
                      const std::array<float, 3>& intensities);

}  // namespace ohref::shading
