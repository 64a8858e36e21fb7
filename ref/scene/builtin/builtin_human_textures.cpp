// ref/scene/builtin/builtin_human_textures.cpp: the skin and eye textures of builtin:human; see the header.
#include "ref/scene/builtin/builtin_human_textures.h"

#include "ref/scene/builtin/builtin_human_bust.h"
#include "ref/scene/builtin/det_math.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace ohref::ref::human {
namespace {

using det::mix;
using det::smoothstep;

// Unorm8 of a value in [0, 1], rounded to nearest.
std::uint8_t unorm8(double x) { return static_cast<std::uint8_t>(std::floor(det::clamp01(x) * 255.0 + 0.5)); }

raster::Rgba8 rgba(double r, double g, double b) { return {unorm8(r), unorm8(g), unorm8(b), 255}; }

struct Texel {
    FaceMasks masks;
    glm::dvec3 base;
};

// Every texel's undisplaced surface point and masks, row by row.
std::vector<Texel> sampleSurface(int size) {
    std::vector<Texel> texels(static_cast<std::size_t>(size) * size);
    std::vector<double> cosPhi(static_cast<std::size_t>(size)), sinPhi(static_cast<std::size_t>(size));
    for (int x = 0; x < size; ++x)
        columnDirection((x + 0.5) / size * kColumns, cosPhi[static_cast<std::size_t>(x)], sinPhi[static_cast<std::size_t>(x)]);
    for (int y = 0; y < size; ++y) {
        const double row = (y + 0.5) / size * kRows;
        for (int x = 0; x < size; ++x) {
            Texel& t = texels[static_cast<std::size_t>(y) * size + x];
            t.base = basePointDir(row, cosPhi[static_cast<std::size_t>(x)], sinPhi[static_cast<std::size_t>(x)]);
            t.masks = faceMasks(t.base);
        }
    }
    return texels;
}

// Fractal value noise, periodic in x with `period` texels.
double fbm(double x, double y, double cell, int period, std::uint32_t seed) {
    const int cells = static_cast<int>(period / cell);
    return 0.6 * det::valueNoise(x / cell, y / cell, cells, seed) +
           0.4 * det::valueNoise(2.0 * x / cell, 2.0 * y / cell, 2 * cells, seed + 1u);
}

// Height of the skin relief, 0..~1: pores (2-texel noise pits) and forehead wrinkles, 7.5 mm apart.
double reliefHeight(const Texel& t, int x, int y, int size) {
    const double pores = det::valueNoise(x / 2.0, y / 2.0, size / 2, 11u);
    const double pits = 1.0 - smoothstep(0.0, 0.35, pores);  // the lowest noise values become pores
    double h = 0.25 * det::valueNoise(x / 6.0, y / 6.0, size / 6, 12u) - 0.5 * pits;
    if (t.masks.forehead > 0.0) {
        const double s = det::sin((t.base.y - kHeadCentreY) * (det::kTwoPi / 0.0075));
        h += 0.8 * t.masks.forehead * (s * s * s * s);  // thin grooves between broad bands
    }
    return h;
}

}  // namespace

SkinTextures buildSkinTextures() {
    constexpr int n = kSkinTextureSize;
    const std::vector<Texel> texels = sampleSurface(n);
    SkinTextures out;
    out.albedo = {"skin_albedo", raster::Image<raster::Rgba8>(n, n), {}};
    out.normal = {"skin_normal", raster::Image<raster::Rgba8>(n, n), {}};
    out.orm = {"skin_orm", raster::Image<raster::Rgba8>(n, n), {}};

    std::vector<double> height(static_cast<std::size_t>(n) * n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
            height[static_cast<std::size_t>(y) * n + x] = reliefHeight(texels[static_cast<std::size_t>(y) * n + x], x, y, n);

    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            const Texel& t = texels[static_cast<std::size_t>(y) * n + x];
            const FaceMasks& m = t.masks;
            const double blotch = fbm(x, y, 24.0, n, 3u) - 0.5;
            const double fine = det::valueNoise(x / 3.0, y / 3.0, n / 3, 5u) - 0.5;

            // Albedo (sRGB): base tone, ±4 % blotches, rosier cheeks, lips, brows.
            const double cheek = m.face * (det::bump(std::abs(t.base.x), t.base.y - kHeadCentreY, 0.045, -0.030, 0.025, 0.022));
            double r = 0.835 + 0.04 * blotch + 0.015 * fine, g = 0.630 + 0.035 * blotch + 0.012 * fine,
                   b = 0.540 + 0.03 * blotch + 0.012 * fine;
            r = mix(r, 0.86, 0.3 * cheek);
            g = mix(g, 0.56, 0.3 * cheek);
            b = mix(b, 0.50, 0.3 * cheek);
            r = mix(r, 0.72, m.lips);
            g = mix(g, 0.38, m.lips);
            b = mix(b, 0.37, m.lips);
            const double brow =
                m.brows > 0.0 ? 0.75 * m.brows * (0.7 + 0.6 * det::valueNoise(x / 1.5, y / 4.0, static_cast<int>(n / 1.5), 7u)) : 0.0;
            r = mix(r, 0.33, brow);
            g = mix(g, 0.24, brow);
            b = mix(b, 0.19, brow);
            out.albedo.image(x, y) = rgba(r, g, b);

            // Normal from central differences: x wraps (u is periodic), y clamps; dh/dy_up is
            // the row above minus the row below, since row 0 is the top of the image.
            const auto h = [&](int xx, int yy) {
                xx = (xx + n) % n;
                yy = yy < 0 ? 0 : (yy >= n ? n - 1 : yy);
                return height[static_cast<std::size_t>(yy) * n + xx];
            };
            constexpr double kBumpStrength = 0.6;
            const double dx = 0.5 * (h(x + 1, y) - h(x - 1, y)), dyUp = 0.5 * (h(x, y - 1) - h(x, y + 1));
            const double nx = -kBumpStrength * dx, ny = -kBumpStrength * dyUp;
            const double len = std::sqrt(nx * nx + ny * ny + 1.0);
            out.normal.image(x, y) = rgba(nx / len * 0.5 + 0.5, ny / len * 0.5 + 0.5, 1.0 / len * 0.5 + 0.5);

            // ORM: occlusion in creases, roughness ~0.5 (lips and forehead a little glossier).
            const double occlusion = 1.0 - 0.45 * m.crease;
            const double roughness = 0.52 + 0.06 * fine + 0.04 * blotch - 0.10 * m.lips - 0.04 * m.forehead;
            out.orm.image(x, y) = rgba(occlusion, roughness, 0.0);
        }
    }
    return out;
}

// Eyeball texture: v = polar angle from the front / π, so the iris (6 mm on a 12 mm ball,
// 30°) is the band v < 1/6 and the pupil (about 10°) v < 0.055; u is the azimuth.
Texture buildEyeTexture() {
    constexpr int n = kEyeTextureSize;
    Texture tex{"eye_albedo", raster::Image<raster::Rgba8>(n, n), {}};
    for (int y = 0; y < n; ++y) {
        const double v = (y + 0.5) / n;
        for (int x = 0; x < n; ++x) {
            const double streak = det::valueNoise(x / 2.0, y / 12.0, n / 2, 21u);
            const double iris = 1.0 - smoothstep(0.150, 0.170, v), pupil = 1.0 - smoothstep(0.045, 0.060, v);
            const double limbus = smoothstep(0.120, 0.160, v) * iris;
            // sclera, a little pinker towards the back
            double r = mix(0.92, 0.90, v), g = mix(0.90, 0.78, v), b = mix(0.87, 0.76, v);
            const double ir = 0.28 + 0.18 * streak, ig = 0.38 + 0.16 * streak, ib = 0.46 + 0.12 * streak;
            r = mix(r, mix(ir, 0.10, limbus), iris);
            g = mix(g, mix(ig, 0.12, limbus), iris);
            b = mix(b, mix(ib, 0.14, limbus), iris);
            r = mix(r, 0.02, pupil);
            g = mix(g, 0.02, pupil);
            b = mix(b, 0.025, pupil);
            tex.image(x, y) = rgba(r, g, b);
        }
    }
    return tex;
}

}  // namespace ohref::ref::human
