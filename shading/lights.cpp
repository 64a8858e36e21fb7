#include "shading/lights.h"

#include "shading/color.h"

#include <cmath>

namespace ohref::shading {

namespace {

bool isFinite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

// PIPELINE.md "Conventions": L = −normalize(direction); radiance = sRGB-decoded colour × intensity.
std::optional<DirectionalLight> makeDirectionalLight(glm::vec3 direction, std::string_view hexColor,
                                                     float intensity) {
    const std::optional<glm::vec3> linear = hexToLinear(hexColor);
    if (!linear || !isFinite(direction) || !std::isfinite(intensity)) return std::nullopt;
    // A direction too short for its square to stay a normal float would normalise to garbage.
    const float lengthSquared = glm::dot(direction, direction);
    if (!(lengthSquared >= 1e-30f) || !std::isfinite(lengthSquared)) return std::nullopt;
    // Negating after normalising gives the same bits as normalize(−direction): negation is exact.
    return DirectionalLight{-glm::normalize(direction), *linear * intensity};
}

std::optional<DirectionalLight> makeDirectionalLight(const LightDesc& desc) {
    return makeDirectionalLight(desc.direction, desc.hexColor, desc.intensity);
}

std::optional<LightRig> makeLightRig(const std::array<LightDesc, 3>& keyFillRim) {
    const auto key = makeDirectionalLight(keyFillRim[0]);
    const auto fill = makeDirectionalLight(keyFillRim[1]);
    const auto rim = makeDirectionalLight(keyFillRim[2]);
    if (!key || !fill || !rim) return std::nullopt;
    return LightRig{*key, *fill, *rim};
}

}  // namespace ohref::shading
