#include "post/dof.h"
#include "post/dof_simd.h"
#include "post/gpu_math.h"
#include "raster/check.h"
#include "raster/parallel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace ohref::post {

namespace {

using raster::Half;
using raster::ImageView;
using raster::Rgba16f;
using raster::Rgba32f;

// GLSL mix(a, b, t) = a·(1 − t) + b·t, per channel.
glm::vec4 mix(glm::vec4 a, glm::vec4 b, float t) {
    const float s = 1.0f - t;
    return {(a.r * s) + (b.r * t), (a.g * s) + (b.g * t), (a.b * s) + (b.b * t), (a.a * s) + (b.a * t)};
}

glm::vec4 toVec(const Rgba32f& c) {
    return {c.r, c.g, c.b, c.a};
}

// floor(x) as an int for |x| < 2³¹, without a libm call in the tap loop: truncation, then one
// step down for negative non-integers. Same value as std::floor.
int floorToInt(float x) {
    const int i = static_cast<int>(x);
    return x < static_cast<float>(i) ? i - 1 : i;
}

// docs/algorithms.md §7.5 bilinear with CLAMP_TO_EDGE at the pixel position p (= u·W, v·H).
glm::vec4 bilinearClamp(ImageView<const Rgba32f> img, float px, float py) {
    const float x = px - 0.5f, y = py - 0.5f;
    const int i0 = floorToInt(x), j0 = floorToInt(y);
    const float a = x - static_cast<float>(i0), b = y - static_cast<float>(j0);
    const int xa = std::clamp(i0, 0, img.width - 1), xb = std::clamp(i0 + 1, 0, img.width - 1);
    const int ya = std::clamp(j0, 0, img.height - 1), yb = std::clamp(j0 + 1, 0, img.height - 1);
    const glm::vec4 top = mix(toVec(img(xa, ya)), toVec(img(xb, ya)), a);
    const glm::vec4 bottom = mix(toVec(img(xa, yb)), toVec(img(xb, yb)), a);
    return mix(top, bottom, b);
}

// docs/algorithms.md §7.5 NEAREST with CLAMP_TO_EDGE at the pixel position p: floor(p) clamped.
bool nearestIsBackground(ImageView<const std::uint8_t> mask, float px, float py) {
    const int x = std::clamp(floorToInt(px), 0, mask.width - 1);
    const int y = std::clamp(floorToInt(py), 0, mask.height - 1);
    return mask(x, y) != 0;
}

// The unit spiral (radius 1): sqrt((i + 0.5)/32) and θ_i's cos and sin, which do not depend on
// the pixel. r_i·cos θ_i is then (sqrt(...)·coc)·cos θ_i, the order of goldenSpiralTap.
struct UnitSpiral {
    std::array<float, kDofTaps> radius, cosTheta, sinTheta;
};

UnitSpiral unitSpiral() {
    UnitSpiral s;
    for (int i = 0; i < kDofTaps; ++i) {
        s.radius[i] = std::sqrt((static_cast<float>(i) + 0.5f) / static_cast<float>(kDofTaps));
        const float theta = static_cast<float>(i) * kGoldenAngle;
        s.cosTheta[i] = std::cos(theta);
        s.sinTheta[i] = std::sin(theta);
    }
    return s;
}

Rgba16f store(glm::vec4 c) {
    return {Half::fromFloat(c.r), Half::fromFloat(c.g), Half::fromFloat(c.b), Half::fromFloat(c.a)};
}

// docs/algorithms.md §9.6: the gathered colour of background pixel (x, y) with CoC coc > 0. The
// centre tap is the texel itself (bilinear at a texel centre, α = β = 0, is that texel exactly).
glm::vec4 gather(const UnitSpiral& spiral, ImageView<const Rgba32f> hdr, ImageView<const std::uint8_t> mask, int x,
                 int y, float coc) {
    const float cx = static_cast<float>(x) + 0.5f, cy = static_cast<float>(y) + 0.5f;
    glm::vec4 sum = toVec(hdr(x, y));
    float weight = 1.0f;
    for (int i = 0; i < kDofTaps; ++i) {
        const float r = spiral.radius[i] * coc;
        const float px = cx + (r * spiral.cosTheta[i]), py = cy + (r * spiral.sinTheta[i]);
        if (!nearestIsBackground(mask, px, py)) continue;
        const glm::vec4 t = bilinearClamp(hdr, px, py);
        sum = {sum.r + t.r, sum.g + t.g, sum.b + t.b, sum.a + t.a};
        weight += 1.0f;
    }
    return {sum.r / weight, sum.g / weight, sum.b / weight, sum.a / weight};
}

template <class A, class B>
bool sameSize(const ImageView<A>& a, const ImageView<B>& b) {
    return a.width == b.width && a.height == b.height;
}

}  // namespace

// docs/algorithms.md §9.6.
float circleOfConfusion(const DofParams& params, float viewDepthMetres) {
    const float outside = std::fabs(viewDepthMetres - params.focalDistance) - params.focalRange;
    return params.maxBlur * saturate(outside / params.focalRange);
}

// docs/algorithms.md §8.2 (Vogel's golden-angle spiral), float32 in the formula's order.
glm::vec2 goldenSpiralTap(int i, int n, float radiusPx) {
    const float r = std::sqrt((static_cast<float>(i) + 0.5f) / static_cast<float>(n)) * radiusPx;
    const float theta = static_cast<float>(i) * kGoldenAngle;
    return {r * std::cos(theta), r * std::sin(theta)};
}

namespace {

// The pass's checks; false when there is nothing to do (an empty image).
bool checkDof(const DofParams& params, float clearDepthMetres, ImageView<const Rgba16f> hdrIn,
              ImageView<const std::uint8_t> backgroundMask, ImageView<const float> viewDepth, ImageView<Rgba16f> hdrOut) {
    OHREF_CHECK(sameSize(hdrIn, backgroundMask) && sameSize(hdrIn, viewDepth) && sameSize(hdrIn, hdrOut),
                "dof: hdrIn, backgroundMask, viewDepth and hdrOut of one size");
    if (hdrIn.width == 0 || hdrIn.height == 0) return false;
    OHREF_CHECK(static_cast<const void*>(hdrIn.data) != static_cast<const void*>(hdrOut.data),
                "dof: hdrOut is not hdrIn (the gather reads neighbours)");
    OHREF_CHECK(std::isfinite(params.focalDistance) && std::isfinite(params.focalRange) && std::isfinite(params.maxBlur) &&
                    params.focalRange > 0.0f && params.maxBlur >= 0.0f && std::isfinite(clearDepthMetres),
                "dof: parameters finite with focalRange > 0 and maxBlur >= 0");
    return true;
}

// A background pixel's CoC; a depth that is not a finite positive number is the far plane.
float pixelCoc(const DofParams& params, float clearDepthMetres, float d) {
    const bool drawn = std::isfinite(d) && d > 0.0f;
    return circleOfConfusion(params, drawn ? d : clearDepthMetres);
}

}  // namespace

void dofReference(const DofParams& params, float clearDepthMetres, ImageView<const Rgba16f> hdrIn,
         ImageView<const std::uint8_t> backgroundMask, ImageView<const float> viewDepth, ImageView<Rgba16f> hdrOut) {
    if (!checkDof(params, clearDepthMetres, hdrIn, backgroundMask, viewDepth, hdrOut)) return;

    // One float32 copy of hdrIn (exact: every half is a float), so the 33·4 fetches per pixel do
    // not convert halves.
    raster::Image<Rgba32f> hdr(hdrIn.width, hdrIn.height);
    ohref::parallelRows(hdrIn.height, [&](int y) {
        for (int x = 0; x < hdrIn.width; ++x) {
            const Rgba16f& c = hdrIn(x, y);
            hdr(x, y) = {c.r.toFloat(), c.g.toFloat(), c.b.toFloat(), c.a.toFloat()};
        }
    });

    // Gather each background pixel; copy character pixels and pixels in focus. One writer per pixel.
    const UnitSpiral spiral = unitSpiral();
    const ImageView<const Rgba32f> hdrView = std::as_const(hdr).view();
    ohref::parallelRows(hdrIn.height, [&](int y) {
        for (int x = 0; x < hdrIn.width; ++x) {
            hdrOut(x, y) = hdrIn(x, y);
            if (backgroundMask(x, y) == 0) continue;
            const float coc = pixelCoc(params, clearDepthMetres, viewDepth(x, y));
            if (!(coc > 0.0f)) continue;
            hdrOut(x, y) = store(gather(spiral, hdrView, backgroundMask, x, y, coc));
        }
    });
}

std::size_t dofScratchFloats(int width, int height) {
    return 5 * static_cast<std::size_t>(width) * height + kDofPlanePadding;
}

void dof(const DofParams& params, float clearDepthMetres, ImageView<const Rgba16f> hdrIn,
         ImageView<const std::uint8_t> backgroundMask, ImageView<const float> viewDepth, DofScratch& scratch,
         ImageView<Rgba16f> hdrOut) {
    if (!checkDof(params, clearDepthMetres, hdrIn, backgroundMask, viewDepth, hdrOut)) return;

    // hdrIn as float32 planes (exact) and each pixel's CoC (−1 on character pixels), so the
    // vector gather reads plain arrays (post/dof_simd.h). The scratch keeps its pages between
    // calls: resizing within the capacity allocates and touches nothing.
    const int w = hdrIn.width, h = hdrIn.height;
    const std::size_t n = static_cast<std::size_t>(w) * h;
    const std::size_t size = dofScratchFloats(w, h);
    if (scratch.planes.capacity() < size) scratch.planes = raster::PixelVector<float>();  // no copy of stale planes
    scratch.planes.resize(size);
    float *r = scratch.planes.data(), *g = r + n, *b = g + n, *a = b + n, *coc = a + n;
    std::fill(coc + n, coc + n + kDofPlanePadding, 0.0f);
    ohref::parallelRows(h, [&](int y) {
        const std::size_t row = static_cast<std::size_t>(y) * w;
        for (int x = 0; x < w; ++x) {
            const Rgba16f& c = hdrIn(x, y);
            r[row + x] = c.r.toFloat();
            g[row + x] = c.g.toFloat();
            b[row + x] = c.b.toFloat();
            a[row + x] = c.a.toFloat();
            coc[row + x] = backgroundMask(x, y) != 0 ? pixelCoc(params, clearDepthMetres, viewDepth(x, y)) : -1.0f;
        }
    });

    // Gather each background pixel whose CoC is > 0; copy the others. One writer per pixel.
    const UnitSpiral spiral = unitSpiral();
    const DofRowArgs args{r, g, b, a, coc, w, h, spiral.radius.data(), spiral.cosTheta.data(),
                          spiral.sinTheta.data(), hdrIn.data, hdrIn.stride, hdrOut.data, hdrOut.stride};
    ohref::parallelRows(h, [&](int y) { dofRowSimd(args, y); });
}

}  // namespace ohref::post
