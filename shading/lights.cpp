#include "shading/lights.h"

#include "shading/color.h"

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace ohref::shading {

namespace {

bool isFinite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string describe(glm::vec3 v) {
    return "[" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + "]";
}

}  // namespace

// docs/pipeline.md §1: L = −normalize(direction); radiance = sRGB-decoded colour × intensity.
DirectionalLight makeDirectionalLight(glm::vec3 direction, std::string_view hexColor, float intensity) {
    const std::optional<glm::vec3> linear = hexToLinear(hexColor);
    if (!linear)
        throw std::invalid_argument("light colour \"" + std::string(hexColor) + "\": expected \"#rrggbb\"");
    // A squared length that overflows or is not a normal float would normalise to garbage.
    const float lengthSquared = glm::dot(direction, direction);
    if (!isFinite(direction) || !std::isfinite(lengthSquared) ||
        !(lengthSquared >= std::numeric_limits<float>::min()))
        throw std::invalid_argument("light direction " + describe(direction) +
                                    ": expected a finite vector of non-zero length");
    if (!std::isfinite(intensity))
        throw std::invalid_argument("light intensity " + std::to_string(intensity) + ": expected a finite number");
    // Negating after normalising gives the same bits as normalize(−direction): negation is exact.
    return DirectionalLight{-glm::normalize(direction), *linear * intensity};
}

LightRig makeLightRig(const std::array<glm::vec3, 3>& directions, const std::array<std::string_view, 3>& hexColors,
                      const std::array<float, 3>& intensities) {
    return LightRig{makeDirectionalLight(directions[0], hexColors[0], intensities[0]),
                    makeDirectionalLight(directions[1], hexColors[1], intensities[1]),
                    makeDirectionalLight(directions[2], hexColors[2], intensities[2])};
}

}  // namespace ohref::shading
