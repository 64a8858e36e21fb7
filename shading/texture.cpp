#include "shading/texture.h"

#include "shading/color.h"
#include "raster/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace ohref::shading {

namespace {

using raster::Image;
using raster::Rgba32f;
using raster::Rgba8;

// Rows per task when decoding and reducing levels: a constant, so the partition never depends
// on the thread count (docs/architecture.md §7). Each texel has one writer, so any partition gives the same
// bits; the constant only keeps the task count sensible for 4K textures.
constexpr int kRowGrain = 16;

// Texel coordinates are clamped to ±2^30 before the float → int conversion: far beyond any
// texture size (so no result changes for a finite UV that still has sub-texel precision), and
// it keeps floor() of a huge or NaN coordinate (NaN goes to −2^30) from being undefined
// behaviour. It is std::fmin(std::fmax(x, −L), L), which maps NaN to a bound, written as compares
// (the same value for every x, −0 included) so that it inlines instead of calling libm twice.
constexpr float kCoordLimit = 1073741824.0f;

inline float limitCoord(float x) {
    return x >= -kCoordLimit ? (x <= kCoordLimit ? x : kCoordLimit) : -kCoordLimit;
}

// wrapTexel with its in-range case inline: an index inside [0, size) is itself in every mode.
inline int wrapIndex(int i, int size, WrapMode mode) {
    return static_cast<unsigned>(i) < static_cast<unsigned>(size) ? i : wrapTexel(i, size, mode);
}

template <class F>
void forEachRow(int height, F&& f) {
    ohref::parallelFor(
        tbb::blocked_range<int>(0, height, kRowGrain),
        [&](const tbb::blocked_range<int>& r) {
            for (int y = r.begin(); y != r.end(); ++y) f(y);
        },
        tbb::simple_partitioner());
}

glm::vec4 toVec4(const Rgba32f& t) {
    return {t.r, t.g, t.b, t.a};
}

Texture2D buildChain(Image<Rgba32f> level0) {
    Texture2D tex;
    tex.levels.push_back(std::move(level0));
    while (tex.levels.back().width > 1 || tex.levels.back().height > 1)
        tex.levels.push_back(downsampleBox(tex.levels.back()));
    for (const Image<Rgba32f>& level : tex.levels)
        tex.sizes.emplace_back(static_cast<float>(level.width), static_cast<float>(level.height));
    return tex;
}

bool mipmapNearest(MinFilter f) {
    return f == MinFilter::NearestMipmapNearest || f == MinFilter::LinearMipmapNearest;
}

// The per-level filter of a min filter: LINEAR_* filter bilinearly within a level.
bool linearWithinLevel(MinFilter f) {
    return f == MinFilter::Linear || f == MinFilter::LinearMipmapNearest || f == MinFilter::LinearMipmapLinear;
}

glm::vec4 sampleLevel(const Texture2D& tex, const SamplerState& s, int level, bool linear, glm::vec2 uv) {
    return linear ? sampleBilinear(tex, level, s.wrapS, s.wrapT, uv) : sampleNearest(tex, level, s.wrapS, s.wrapT, uv);
}

// GL ES 3.0 §3.8.10-11 level selection and filtering for a given λ (already without bias).
glm::vec4 sampleAtLambda(const Texture2D& tex, const SamplerState& s, glm::vec2 uv, float lambda) {
    assert(!tex.levels.empty() && tex.sizes.size() == tex.levels.size());
    // The magnification switch-over point c (GL ES 3.0 §3.8.11). `!(λ > c)` also sends a NaN λ
    // to magnification rather than into an integer conversion.
    const bool nearestMipmaps =
        s.minFilter == MinFilter::NearestMipmapNearest || s.minFilter == MinFilter::NearestMipmapLinear;
    const float c = s.magLinear && nearestMipmaps ? 0.5f : 0.0f;
    if (!(lambda > c)) return sampleLevel(tex, s, 0, s.magLinear, uv);

    const int q = tex.maxLevel();
    const bool linear = linearWithinLevel(s.minFilter);
    if (s.minFilter == MinFilter::Nearest || s.minFilter == MinFilter::Linear)
        return sampleLevel(tex, s, 0, linear, uv);

    if (mipmapNearest(s.minFilter)) {
        // d = ceil(λ + 1/2) − 1 for 1/2 < λ ≤ q + 1/2, level 0 below, q above: round to nearest.
        int d = 0;
        if (lambda > static_cast<float>(q) + 0.5f)
            d = q;
        else if (lambda > 0.5f)
            d = static_cast<int>(std::ceil(lambda + 0.5f)) - 1;
        return sampleLevel(tex, s, d, linear, uv);
    }

    // *_MIPMAP_LINEAR: λ clamped to maxLevel; levels floor(λ) and floor(λ) + 1 blended by
    // frac(λ) as GLSL's mix, x·(1 − a) + y·a.
    if (lambda >= static_cast<float>(q)) return sampleLevel(tex, s, q, linear, uv);
    const float fl = std::floor(lambda);
    const int d1 = static_cast<int>(fl);
    const float f = lambda - fl;
    const glm::vec4 t1 = sampleLevel(tex, s, d1, linear, uv);
    const glm::vec4 t2 = sampleLevel(tex, s, d1 + 1, linear, uv);
    return t1 * (1.0f - f) + t2 * f;
}

}  // namespace

Texture2D makeTexture(const Image<Rgba8>& image, bool srgb) {
    if (image.width <= 0 || image.height <= 0 || image.empty())
        throw std::invalid_argument("makeTexture: empty image (" + std::to_string(image.width) + "×" +
                                    std::to_string(image.height) + ")");
    return buildChain(decodeTexels(image, srgb));
}

Image<Rgba32f> decodeTexels(const Image<Rgba8>& image, bool srgb) {
    // docs/algorithms.md §7.6: decode per texel before filtering; sRGB rgb by the exact table, alpha
    // (and linear data) as byte / 255, one correctly rounded float division.
    Image<Rgba32f> level0(image.width, image.height, Rgba32f{});
    forEachRow(image.height, [&](int y) {
        const auto src = image.row(y);
        const auto dst = level0.row(y);
        for (int x = 0; x < image.width; ++x) {
            const Rgba8 p = src[x];
            dst[x] = srgb ? Rgba32f{srgb8ToLinear(p.r), srgb8ToLinear(p.g), srgb8ToLinear(p.b), p.a / 255.0f}
                          : Rgba32f{p.r / 255.0f, p.g / 255.0f, p.b / 255.0f, p.a / 255.0f};
        }
    });
    return level0;
}

Texture2D makeTextureFromLevels(std::vector<Image<Rgba32f>> levels) {
    if (levels.empty() || levels[0].width <= 0 || levels[0].height <= 0 || levels[0].empty())
        throw std::invalid_argument("makeTextureFromLevels: no level 0");
    const int w = levels[0].width, h = levels[0].height;
    int fullChain = 1;
    while ((std::max(w, h) >> fullChain) > 0) ++fullChain;
    if (static_cast<int>(levels.size()) > fullChain)
        throw std::invalid_argument("makeTextureFromLevels: " + std::to_string(levels.size()) +
                                    " levels, the full chain has " + std::to_string(fullChain));
    Texture2D tex;
    for (std::size_t l = 0; l < levels.size(); ++l) {
        const int lw = std::max(1, w >> l), lh = std::max(1, h >> l);
        if (levels[l].width != lw || levels[l].height != lh ||
            levels[l].pixels.size() != static_cast<std::size_t>(lw) * lh)
            throw std::invalid_argument("makeTextureFromLevels: level " + std::to_string(l) + " is " +
                                        std::to_string(levels[l].width) + "×" + std::to_string(levels[l].height) +
                                        ", expected " + std::to_string(lw) + "×" + std::to_string(lh));
        tex.sizes.emplace_back(static_cast<float>(lw), static_cast<float>(lh));
    }
    tex.levels = std::move(levels);
    return tex;
}

Texture2D makeTexture(Image<Rgba32f> level0) {
    if (level0.width <= 0 || level0.height <= 0 || level0.empty())
        throw std::invalid_argument("makeTexture: empty image (" + std::to_string(level0.width) + "×" +
                                    std::to_string(level0.height) + ")");
    return buildChain(std::move(level0));
}

// docs/pipeline.md §5.4: "mips built by a 2×2 box filter in linear space". Odd sizes: see
// texture.h (block at (2x, 2y), coordinates clamped to the source level).
Image<Rgba32f> downsampleBox(const Image<Rgba32f>& src) {
    const int w = std::max(1, src.width / 2);
    const int h = std::max(1, src.height / 2);
    Image<Rgba32f> dst(w, h, Rgba32f{});
    forEachRow(h, [&](int y) {
        const auto row0 = src.row(std::min(2 * y, src.height - 1));
        const auto row1 = src.row(std::min(2 * y + 1, src.height - 1));
        const auto out = dst.row(y);
        for (int x = 0; x < w; ++x) {
            const int x0 = std::min(2 * x, src.width - 1);
            const int x1 = std::min(2 * x + 1, src.width - 1);
            const Rgba32f& a = row0[x0];
            const Rgba32f& b = row0[x1];
            const Rgba32f& c = row1[x0];
            const Rgba32f& d = row1[x1];
            out[x] = Rgba32f{(((a.r + b.r) + c.r) + d.r) * 0.25f, (((a.g + b.g) + c.g) + d.g) * 0.25f,
                             (((a.b + b.b) + c.b) + d.b) * 0.25f, (((a.a + b.a) + c.a) + d.a) * 0.25f};
        }
    });
    return dst;
}

// GL ES 3.0 table 3.20, on integer texel coordinates.
int wrapTexel(int i, int size, WrapMode mode) {
    switch (mode) {
        case WrapMode::Repeat: {
            const int m = i % size;
            return m < 0 ? m + size : m;
        }
        case WrapMode::ClampToEdge:
            return std::clamp(i, 0, size - 1);
        case WrapMode::MirroredRepeat: {
            // (size − 1) − mirror((i mod 2·size) − size), mirror(a) = a ≥ 0 ? a : −(1 + a).
            const int period = 2 * size;
            int m = i % period;
            if (m < 0) m += period;
            const int a = m - size;
            return (size - 1) - (a >= 0 ? a : -(1 + a));
        }
    }
    return 0;
}

// docs/algorithms.md §7.5 NEAREST: i = floor(u·W_l), then wrap (same in v; row 0 is v = 0).
glm::vec4 sampleNearest(const Texture2D& tex, int level, WrapMode wrapS, WrapMode wrapT, glm::vec2 uv) {
    assert(level >= 0 && level <= tex.maxLevel());
    const Image<Rgba32f>& img = tex.levels[level];
    const glm::vec2 size = tex.sizes[level];
    const int i = wrapIndex(static_cast<int>(std::floor(limitCoord(uv.x * size.x))), img.width, wrapS);
    const int j = wrapIndex(static_cast<int>(std::floor(limitCoord(uv.y * size.y))), img.height, wrapT);
    return toVec4(img(i, j));
}

// docs/algorithms.md §7.5 bilinear: x = u·W_l − 0.5, i0 = floor(x), α = frac(x) (same in y), texels
// i0 and i0 + 1 after wrap, weighted as GL ES 3.0 eq. 3.23 and summed in its order:
// (1−α)(1−β)·τ00 + α(1−β)·τ10 + (1−α)β·τ01 + αβ·τ11. No weight quantization (§9.10).
glm::vec4 sampleBilinear(const Texture2D& tex, int level, WrapMode wrapS, WrapMode wrapT, glm::vec2 uv) {
    assert(level >= 0 && level <= tex.maxLevel());
    const Image<Rgba32f>& img = tex.levels[level];
    const glm::vec2 size = tex.sizes[level];
    const float x = limitCoord(uv.x * size.x - 0.5f);
    const float y = limitCoord(uv.y * size.y - 0.5f);
    const float fx = std::floor(x);
    const float fy = std::floor(y);
    const float alpha = x - fx;
    const float beta = y - fy;
    const int i0 = static_cast<int>(fx);
    const int j0 = static_cast<int>(fy);
    const int ia = wrapIndex(i0, img.width, wrapS);
    const int ib = wrapIndex(i0 + 1, img.width, wrapS);
    const int ja = wrapIndex(j0, img.height, wrapT);
    const int jb = wrapIndex(j0 + 1, img.height, wrapT);
    const float w00 = (1.0f - alpha) * (1.0f - beta);
    const float w10 = alpha * (1.0f - beta);
    const float w01 = (1.0f - alpha) * beta;
    const float w11 = alpha * beta;
    return ((toVec4(img(ia, ja)) * w00 + toVec4(img(ib, ja)) * w10) + toVec4(img(ia, jb)) * w01) +
           toVec4(img(ib, jb)) * w11;
}

// docs/algorithms.md §7.4: ρ = max(sqrt(dudx² + dvdx²), sqrt(dudy² + dvdy²)), u and v in texels of
// level 0; λ = log2(ρ) with no bias (§9.10).
float textureLod(const Texture2D& tex, glm::vec2 dUVdx, glm::vec2 dUVdy) {
    assert(!tex.sizes.empty());
    const glm::vec2 size = tex.sizes[0];
    const float dudx = dUVdx.x * size.x;
    const float dvdx = dUVdx.y * size.y;
    const float dudy = dUVdy.x * size.x;
    const float dvdy = dUVdy.y * size.y;
    const float rhoX = std::sqrt(dudx * dudx + dvdx * dvdx);
    const float rhoY = std::sqrt(dudy * dudy + dvdy * dvdy);
    return std::log2(std::max(rhoX, rhoY));
}

glm::vec4 sampleGrad(const Texture2D& tex, const SamplerState& sampler, glm::vec2 uv, glm::vec2 dUVdx,
                     glm::vec2 dUVdy) {
    return sampleAtLambda(tex, sampler, uv, textureLod(tex, dUVdx, dUVdy));
}

glm::vec4 sampleLod(const Texture2D& tex, const SamplerState& sampler, glm::vec2 uv, float lod) {
    return sampleAtLambda(tex, sampler, uv, lod);
}

// KHR_texture_transform: uv' = T·R·S·uv, rotation per the extension's prose (texture.h).
TextureTransform makeTextureTransform(glm::vec2 offset, float rotation, glm::vec2 scale) {
    return {offset, std::cos(rotation), std::sin(rotation), scale};
}

glm::vec2 applyTextureTransformToDerivative(const TextureTransform& t, glm::vec2 dUV) {
    const glm::vec2 s = dUV * t.scale;
    return {t.cosRotation * s.x + t.sinRotation * s.y, -t.sinRotation * s.x + t.cosRotation * s.y};
}

glm::vec2 applyTextureTransform(const TextureTransform& t, glm::vec2 uv) {
    return applyTextureTransformToDerivative(t, uv) + t.offset;
}

glm::vec2 applyTextureTransform(glm::vec2 uv, glm::vec2 offset, float rotation, glm::vec2 scale) {
    return applyTextureTransform(makeTextureTransform(offset, rotation, scale), uv);
}

glm::vec2 applyTextureTransformToDerivative(glm::vec2 dUV, float rotation, glm::vec2 scale) {
    return applyTextureTransformToDerivative(makeTextureTransform(glm::vec2(0.0f), rotation, scale), dUV);
}

}  // namespace ohref::shading
