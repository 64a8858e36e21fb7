// ref/scene/builtin/builtin_studio.cpp: builtin:studio, a procedural equirectangular HDR studio.
//
// Pixel (x, y) of a W × W/2 image looks along the direction of its centre, inverting the
// mapping of docs/algorithms.md §9.8 (u = 0.5 + atan2(d.z, d.x)/2π, v = acos(d.y)/π from the top):
//     θ = v·π, φ = (u - 0.5)·2π, d = (sin θ cos φ, cos θ, sin θ sin φ).
// The radiance there is a grey room (0.015 at the floor, 0.04 at the horizon, 0.08 overhead) plus
// three soft-edged rectangular light boxes, each given by the direction it lies in and its
// half-sizes in the tangent plane of that direction (gnomonic coordinates a/c, b/c):
//   key    towards (+1, +1, +1) (the default key light travels (-1,-1,-1)), 0.45 × 0.30, 4 (irradiance about as strong as the key light);
//   strip  towards (-1, 0.5, 1) (where the fill light comes from), 0.07 × 0.55, 2.4, cool;
//   rim    towards (0, 0.35, -1) (the rim light travels (0,0,1)), 0.30 × 0.18, 3.
// Deterministic: sin/cos from ref/scene/builtin/det_math.h, otherwise only +, -, *, /, sqrt in double.
#include "ref/scene/builtin/builtin_studio.h"

#include "ref/scene/builtin/det_math.h"

#include <glm/glm.hpp>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace ohref::ref {
namespace {

struct LightBox {
    glm::dvec3 towards;   // direction from the centre of the scene to the box (not normalised)
    double halfA, halfB;  // half-sizes along the box's horizontal and vertical tangent axes
    double softness;      // width of the soft edge, same units
    glm::dvec3 radiance;
};

const std::array<LightBox, 3> kBoxes = {{
    {{1.0, 1.0, 1.0}, 0.45, 0.30, 0.10, {4.0, 3.88, 3.68}},
    {{-1.0, 0.5, 1.0}, 0.07, 0.55, 0.04, {2.2, 2.36, 2.52}},
    {{0.0, 0.35, -1.0}, 0.30, 0.18, 0.06, {3.0, 3.0, 3.0}},
}};

glm::dvec3 normalized(const glm::dvec3& v) { return v / std::sqrt(glm::dot(v, v)); }

// A box's orthonormal frame: forward k, a horizontal axis (perpendicular to +Y), and up.
struct BoxFrame {
    glm::dvec3 k, a, b;
};

BoxFrame boxFrame(const LightBox& box) {
    BoxFrame f;
    f.k = normalized(box.towards);
    f.a = normalized(glm::cross(glm::dvec3(0.0, 1.0, 0.0), f.k));
    f.b = glm::cross(f.k, f.a);
    return f;
}

// 1 inside the box, smoothly 0 beyond its soft edge (in gnomonic coordinates), 0 behind it.
double boxMask(const LightBox& box, const BoxFrame& f, const glm::dvec3& d) {
    const double c = glm::dot(d, f.k);
    if (c <= 0.0) return 0.0;
    const double a = std::abs(glm::dot(d, f.a) / c), b = std::abs(glm::dot(d, f.b) / c);
    const double e = 0.5 * box.softness;
    return (1.0 - det::smoothstep(box.halfA - e, box.halfA + e, a)) * (1.0 - det::smoothstep(box.halfB - e, box.halfB + e, b));
}

// The room: darker floor, brighter ceiling, a smooth gradient through the horizon.
double roomRadiance(double dy) {
    if (dy < 0.0) return det::mix(0.04, 0.015, det::smoothstep(0.0, -0.5, dy));
    return det::mix(0.04, 0.08, det::smoothstep(0.0, 0.9, dy));
}

}  // namespace

EnvironmentImage builtinStudio(int width) {
    if (width < 2 || width % 2 != 0) throw std::invalid_argument("builtinStudio: width must be even and at least 2");
    const int height = width / 2;
    EnvironmentImage image(width, height);

    std::array<BoxFrame, 3> frames;
    for (std::size_t i = 0; i < kBoxes.size(); ++i) frames[i] = boxFrame(kBoxes[i]);

    // Column angles once: φ = (u - 0.5)·2π at the pixel centre.
    std::vector<double> cosPhi(static_cast<std::size_t>(width)), sinPhi(static_cast<std::size_t>(width));
    for (int x = 0; x < width; ++x) {
        const double u = (x + 0.5) / width;
        det::sinCos((u - 0.5) * det::kTwoPi, sinPhi[static_cast<std::size_t>(x)], cosPhi[static_cast<std::size_t>(x)]);
    }

    for (int y = 0; y < height; ++y) {
        double sinTheta, cosTheta;
        det::sinCos((y + 0.5) / height * det::kPi, sinTheta, cosTheta);
        const double room = roomRadiance(cosTheta);
        for (int x = 0; x < width; ++x) {
            const glm::dvec3 d(sinTheta * cosPhi[static_cast<std::size_t>(x)], cosTheta, sinTheta * sinPhi[static_cast<std::size_t>(x)]);
            glm::dvec3 radiance(room);
            for (std::size_t i = 0; i < kBoxes.size(); ++i) {
                const double m = boxMask(kBoxes[i], frames[i], d);
                if (m > 0.0) radiance += m * kBoxes[i].radiance;
            }
            image(x, y) = {static_cast<float>(radiance.x), static_cast<float>(radiance.y), static_cast<float>(radiance.z)};
        }
    }
    return image;
}

}  // namespace ohref::ref
