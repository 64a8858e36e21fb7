#include "shading/brdf.h"

namespace ohref::shading {

namespace {

// (1 − cosθ) clamped to [0, 1], raised to the 5th power. The shader's pow(x, 5.0) is
// exp2(5·log2(x)) on GPUs, whose accuracy GLSL leaves open; the reference uses the exact
// product (x²·x²)·x, in that order, instead (≤ 2 float roundings; agrees with the §5 and §4.5
// test values to 1e-7 relative).
float schlickWeight(float cosTheta) {
    const float x = glm::clamp(1.0f - cosTheta, 0.0f, 1.0f);
    const float x2 = x * x;
    return (x2 * x2) * x;
}

}  // namespace

// LearnOpenGL 2.2.1.pbr.fs DistributionGGX (Walter et al. 2007, α = roughness² per Karis 2013).
float distributionGGX(float NdotH, float roughness) {
    const float a = roughness * roughness;
    const float a2 = a * a;
    const float NdotH2 = NdotH * NdotH;
    float denom = (NdotH2 * (a2 - 1.0f)) + 1.0f;
    denom = (kPi * denom) * denom;
    return a2 / denom;
}

// LearnOpenGL 2.2.1.pbr.fs GeometrySchlickGGX, with k passed in (header: the one departure).
float geometrySchlickGGX(float NdotX, float k) {
    return NdotX / ((NdotX * (1.0f - k)) + k);
}

// LearnOpenGL 2.2.1.pbr.fs GeometrySmith: ggx1 (light) · ggx2 (view), k = (r + 1)²/8 (Karis 2013).
float geometrySmith(float NdotV, float NdotL, float roughness) {
    const float r = roughness + 1.0f;
    const float k = (r * r) / 8.0f;
    const float ggx2 = geometrySchlickGGX(NdotV, k);
    const float ggx1 = geometrySchlickGGX(NdotL, k);
    return ggx1 * ggx2;
}

// LearnOpenGL 2.2.1.pbr.fs fresnelSchlick (Schlick 1994).
glm::vec3 fresnelSchlick(float cosTheta, glm::vec3 F0) {
    return F0 + ((glm::vec3(1.0f) - F0) * schlickWeight(cosTheta));
}

// LearnOpenGL 2.2.1.pbr.fs fresnelSchlickRoughness (Lagarde 2011), docs/algorithms.md §4.5.
glm::vec3 fresnelSchlickRoughness(float cosTheta, glm::vec3 F0, float roughness) {
    return F0 + ((glm::max(glm::vec3(1.0f - roughness), F0) - F0) * schlickWeight(cosTheta));
}

// LearnOpenGL 2.2.1.pbr.fs: F0 = mix(vec3(0.04), albedo, metallic); GLSL mix is x·(1 − a) + y·a.
glm::vec3 baseReflectivity(glm::vec3 albedo, float metallic) {
    return (glm::vec3(0.04f) * (1.0f - metallic)) + (albedo * metallic);
}

// docs/algorithms.md §5 "Recommended" (LearnOpenGL 2.2.1.pbr.fs main loop body), in its order:
// H = normalize(V + L); D, G, F; spec = (D·G·F)/(4·n·v·n·l + 1e-4); kD = (1 − F)(1 − metallic).
BrdfResult cookTorrance(const BrdfInputs& in) {
    const glm::vec3 H = glm::normalize(in.V + in.L);
    const float NdotV = glm::max(glm::dot(in.N, in.V), 0.0f);
    const float NdotL = glm::max(glm::dot(in.N, in.L), 0.0f);

    const float NDF = distributionGGX(glm::max(glm::dot(in.N, H), 0.0f), in.roughness);
    const float G = geometrySmith(NdotV, NdotL, in.roughness);
    const glm::vec3 F = fresnelSchlick(glm::max(glm::dot(H, in.V), 0.0f), in.F0);

    // The shader's NDF * G * F: the scalar product first, then the vector.
    const glm::vec3 numerator = (NDF * G) * F;
    const float denominator = ((4.0f * NdotV) * NdotL) + 0.0001f;
    const glm::vec3 specular = numerator / denominator;

    const glm::vec3 kD = (glm::vec3(1.0f) - F) * (1.0f - in.metallic);
    const glm::vec3 diffuse = (kD * in.albedo) / kPi;

    return {(diffuse * in.radiance) * NdotL, (specular * in.radiance) * NdotL};
}

}  // namespace ohref::shading
