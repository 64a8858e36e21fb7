// shading/lights.h: the engine's three-point directional lighting (key, fill, rim) as shading
// values.
//
// PIPELINE.md "Conventions" and "Defaults": a light's `direction` is the direction the light
// travels, so the unit vector towards the light is L = −normalize(direction); its hex colour is
// sRGB-encoded and decoded with the exact sRGB curve (shading/color.h hexToLinear); radiance =
// linear colour × intensity, the irradiance on a surface facing the light. The key light is the
// one the shadow map is rendered from (PIPELINE.md step 3) and the one its PCF term attenuates.
//
// Plain values in, plain values out: this unit knows nothing of the job (ref/job.h parses and
// validates the JSON and reports errors with their place); it returns nullopt for what it cannot
// turn into a light, and never repairs a value. Not here: the BRDF (shading/brdf), shadows.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <optional>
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

// A light as the job gives it (PIPELINE.md "Defaults": e.g. [-1,-1,-1], "#fff5e6", 1.0).
struct LightDesc {
    glm::vec3 direction{0.0f, 0.0f, -1.0f};  // the direction the light travels, any length > 0
    std::string_view hexColor = "#ffffff";   // "#rrggbb" (or "#rrggbbaa"; alpha ignored)
    float intensity = 1.0f;
};

// toLight = −normalize(direction) in float (glm: v·(1/sqrt(v·v))), radiance = hexToLinear(hex) ×
// intensity. nullopt when the colour does not parse (shading/color.h parseHexColor), or the
// direction is not finite or has zero length, or the intensity is not finite.
std::optional<DirectionalLight> makeDirectionalLight(glm::vec3 direction, std::string_view hexColor,
                                                     float intensity);
std::optional<DirectionalLight> makeDirectionalLight(const LightDesc& desc);

// The rig from the job's three lights, given in the order key, fill, rim; nullopt when any of
// them is rejected by makeDirectionalLight.
std::optional<LightRig> makeLightRig(const std::array<LightDesc, 3>& keyFillRim);

}  // namespace ohref::shading
