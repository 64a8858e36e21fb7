// shading/brdf.h: the Cook-Torrance microfacet BRDF of the forward pass, for one light.
//
// docs/algorithms.md §5 "Recommended" (LearnOpenGL `2.2.1.pbr.fs`, i.e. Karis 2013 / UE4) and
// docs/pipeline.md §5.4: GGX D with α = roughness², Smith-Schlick G with k = (roughness + 1)²/8,
// Schlick F, spec = D·G·F/(4·max(n·v, 0)·max(n·l, 0) + 0.0001), Lambert diffuse kD·albedo/π with
// kD = (1 − F)(1 − metallic). Also fresnelSchlickRoughness (docs/algorithms.md §4.5) for the IBL.
//
// The functions keep the GLSL names (lower camel case) so they read side by side with the
// shader, and do their float32 arithmetic in the shader's order (see brdf.cpp). One departure:
// geometrySchlickGGX takes k, not roughness, so the direct (k = (r + 1)²/8) and IBL (k = r²/2,
// docs/algorithms.md §4.2) remaps share it; geometrySmith does the direct remap exactly as the
// shader's GeometrySchlickGGX does.
//
// Not here: light directions and colours (shading/lights), the shadow term (the caller scales
// `radiance` by it), ambient occlusion, IBL lookups and emissive (the forward pass), tone mapping.
// Inputs are assumed finite; N, V and L unit length.
#pragma once

#include <glm/glm.hpp>

namespace ohref::shading {

// π as the float literal the reference uses for the direct BRDF (3.14159265f rounds to the same
// float as the shaders' 3.14159265359).
inline constexpr float kPi = 3.14159265f;

// GGX / Trowbridge-Reitz normal distribution, α = roughness².
float distributionGGX(float NdotH, float roughness);

// Schlick-GGX masking of one direction: x/(x(1 − k) + k).
float geometrySchlickGGX(float NdotX, float k);

// Smith G = G1(n·l)·G1(n·v) with the analytic-light k = (roughness + 1)²/8. NdotV and NdotL are
// the clamped max(dot, 0) values.
float geometrySmith(float NdotV, float NdotL, float roughness);

// Schlick Fresnel: F0 + (1 − F0)·clamp(1 − cosTheta, 0, 1)^5.
glm::vec3 fresnelSchlick(float cosTheta, glm::vec3 F0);

// Lagarde's roughness-aware Fresnel for the ambient term:
// F0 + (max(vec3(1 − roughness), F0) − F0)·clamp(1 − cosTheta, 0, 1)^5.
glm::vec3 fresnelSchlickRoughness(float cosTheta, glm::vec3 F0, float roughness);

// F0 = mix(vec3(0.04), albedo, metallic) (docs/pipeline.md §5.4), as GLSL's mix: x·(1 − a) + y·a.
glm::vec3 baseReflectivity(glm::vec3 albedo, float metallic);

// One light's inputs. `F0` is the caller's baseReflectivity(albedo, metallic), computed once per
// pixel rather than once per light. `radiance` is the light's colour × intensity, already scaled
// by the shadow term where there is one.
struct BrdfInputs {
    glm::vec3 N{0.0f, 0.0f, 1.0f};  // shading normal, unit
    glm::vec3 V{0.0f, 0.0f, 1.0f};  // towards the eye, unit
    glm::vec3 L{0.0f, 0.0f, 1.0f};  // towards the light, unit
    glm::vec3 albedo{1.0f};         // linear
    glm::vec3 F0{0.04f};
    float metallic = 0.0f;
    float roughness = 1.0f;
    glm::vec3 radiance{1.0f};
};

// One light's outgoing radiance, split as the forward pass needs it (the diffuse part also goes
// to SSS_ACCUM, and baked occlusion multiplies only it):
//   diffuse  = ((kD·albedo)/π · radiance)·max(n·l, 0)
//   specular = (spec · radiance)·max(n·l, 0)
// The shader's single Lo = (kD·albedo/π + spec)·radiance·n·l equals diffuse + specular up to
// float rounding (distributing the product is not exact in float; ≤ 1 ulp per term).
struct BrdfResult {
    glm::vec3 diffuse{0.0f};
    glm::vec3 specular{0.0f};
};

// docs/algorithms.md §5 "Recommended", one light.
BrdfResult cookTorrance(const BrdfInputs& in);

}  // namespace ohref::shading
