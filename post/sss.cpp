#include "post/sss.h"
#include "post/gpu_math.h"
#include "post/sss_simd.h"
#include "raster/check.h"
#include "raster/parallel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace ohref::post {

namespace {

using raster::Half;
using raster::ImageView;
using raster::Rgb16f;
using raster::Rgba16f;

// SeparableSSS::gaussian: per channel, rr = r/(0.001 + falloff), exp(−rr²/(2v))/(2·3.14·v), in
// that float32 order; the literal 3.14 is the original's (docs/algorithms.md §2.2 step 3).
glm::vec3 gaussian(float variance, float r, glm::vec3 falloff) {
    glm::vec3 g;
    for (int c = 0; c < 3; ++c) {
        const float rr = r / (0.001f + falloff[c]);
        g[c] = std::exp((-(rr * rr)) / (2.0f * variance)) / ((2.0f * 3.14f) * variance);
    }
    return g;
}

// SeparableSSS::profile: d'Eon 2007's red profile without its 0.233·G(0.0064) term
// (docs/algorithms.md §2.2 step 4), summed left to right as the original's expression.
glm::vec3 profile(float r, glm::vec3 falloff) {
    return (((0.100f * gaussian(0.0484f, r, falloff) + 0.118f * gaussian(0.187f, r, falloff)) +
             0.113f * gaussian(0.567f, r, falloff)) +
            0.358f * gaussian(1.99f, r, falloff)) +
           0.078f * gaussian(7.41f, r, falloff);
}

// A buffer of the pass has SSS_ACCUM's size; the failure (raster/check.h) names both sizes and the
// caller's file and line (__builtin_FILE and __builtin_LINE: GCC and clang 14 have them).
void checkSize(const char* pass, const char* name, int w, int h, int width, int height, const char* file = __builtin_FILE(),
               int line = __builtin_LINE()) {
    if (w == width && h == height) return;
    char what[160];
    std::snprintf(what, sizeof what, "%s: %s is %dx%d but SSS_ACCUM is %dx%d", pass, name, w, h, width, height);
    ohref::checkFailed("w == width && h == height", file, line, what);
}

Rgb16f store(glm::vec3 c) {
    return {Half::fromFloat(c.r), Half::fromFloat(c.g), Half::fromFloat(c.b)};
}

// The inputs of one SSSSBlurPS pass: the colour it blurs (SSS_ACCUM, then the temp RT), the
// skin mask in the stencil's place, and the linear view depth.
struct BlurInputs {
    ImageView<const raster::Rgb32f> colour;  // the RGB16F input decoded (exactly) to float32
    ImageView<const std::uint8_t> skinMask;
    ImageView<const float> viewDepth;
};

glm::vec3 load(const raster::Rgb32f& p) {
    return {p.r, p.g, p.b};
}

// floor(p) for p in [−1, extent] without a libm call: truncation, then one down for negatives.
int floorToInt(float p) {
    const int i = static_cast<int>(p);
    return p < static_cast<float>(i) ? i - 1 : i;
}

// Decodes an RGB16F image into float32 (every half is a float32, so this is exact), once per
// pass, so the taps do not decode halves.
void decode(ImageView<const Rgb16f> in, raster::Image<raster::Rgb32f>& out) {
    if (out.width != in.width || out.height != in.height) out = raster::Image<raster::Rgb32f>(in.width, in.height);
    ohref::parallelRows(in.height, [&](int y) {
        for (int x = 0; x < in.width; ++x) {
            const Rgb16f p = in(x, y);
            out(x, y) = {p.r.toFloat(), p.g.toFloat(), p.b.toFloat()};
        }
    });
}

struct BlurConstants {
    const std::vector<glm::vec4>* kernel;
    float sssWidth;
    float d2pw;
    bool followSurface;
    bool vertical;
};

// docs/algorithms.md §2.3 SSSSBlurPS for one skin pixel, in pixel space with the §9.7 step and the
// per-texel skin substitution described in post/sss.h. The direction and SSSS_FOLLOW_SURFACE are
// template arguments (as the shader's are compile-time), so the tap loop has no branch on them;
// the arithmetic is the same either way.
template <bool kVertical, bool kFollowSurface>
glm::vec3 ssssBlurPixel(const BlurConstants& k, const BlurInputs& in, int x, int y) {
    const glm::vec3 colorM = load(in.colour(x, y));
    const float depthM = in.viewDepth(x, y);
    OHREF_CHECK(depthM > 0.0f && std::isfinite(depthM), "sss: every skin pixel has a finite view depth > 0");
    const float stepPx = sssStepPx(k.sssWidth, k.d2pw, depthM, in.colour.height);
    const int extent = kVertical ? in.colour.height : in.colour.width;
    const float centre = static_cast<float>(kVertical ? y : x);
    const std::vector<glm::vec4>& kernel = *k.kernel;

    // Accumulate the centre sample
    glm::vec3 blurred = colorM * glm::vec3(kernel[0]);
    // Accumulate the other samples: bilinear fetch (CLAMP_TO_EDGE) of colour and depth, with
    // non-skin texels replaced by the centre's colour and depth
    for (std::size_t i = 1; i < kernel.size(); ++i) {
        // Clamping to [−1, extent] changes no fetch (both texels clamp to the edge beyond it) and
        // keeps floor() of a huge step in int range.
        const float p = std::clamp(centre + kernel[i].a * stepPx, -1.0f, static_cast<float>(extent));
        const int i0 = floorToInt(p);
        const float alpha = p - static_cast<float>(i0);
        const int ia = std::clamp(i0, 0, extent - 1);
        const int ib = std::clamp(i0 + 1, 0, extent - 1);
        const int xa = kVertical ? x : ia, ya = kVertical ? ia : y;
        const int xb = kVertical ? x : ib, yb = kVertical ? ib : y;
        const bool skinA = in.skinMask(xa, ya) != 0;
        const bool skinB = in.skinMask(xb, yb) != 0;
        const glm::vec3 ca = skinA ? load(in.colour(xa, ya)) : colorM;
        const glm::vec3 cb = skinB ? load(in.colour(xb, yb)) : colorM;
        glm::vec3 colour = ca * (1.0f - alpha) + cb * alpha;

        // If the difference in depth is huge, lerp the colour back to colorM
        if constexpr (kFollowSurface) {
            const float da = skinA ? in.viewDepth(xa, ya) : depthM;
            const float db = skinB ? in.viewDepth(xb, yb) : depthM;
            const float depth = da * (1.0f - alpha) + db * alpha;
            const float s = sssFollowSurface(k.d2pw, k.sssWidth, depthM, depth);
            colour = colour * (1.0f - s) + colorM * s;
        }
        blurred += glm::vec3(kernel[i]) * colour;
    }
    return blurred;
}

// One pass over the image: skin pixels blurred, every other pixel a copy of the pass's input.
template <bool kVertical, bool kFollowSurface>
void ssssBlurRows(const BlurConstants& k, ImageView<const Rgb16f> colour, const BlurInputs& in, ImageView<Rgb16f> out) {
    ohref::parallelRows(colour.height, [&](int y) {
        for (int x = 0; x < colour.width; ++x)
            out(x, y) = in.skinMask(x, y) != 0 ? store(ssssBlurPixel<kVertical, kFollowSurface>(k, in, x, y)) : colour(x, y);
    });
}

void ssssBlurPass(const BlurConstants& k, ImageView<const Rgb16f> colour, const BlurInputs& in,
                  ImageView<Rgb16f> out) {
    if (k.vertical)
        k.followSurface ? ssssBlurRows<true, true>(k, colour, in, out) : ssssBlurRows<true, false>(k, colour, in, out);
    else
        k.followSurface ? ssssBlurRows<false, true>(k, colour, in, out) : ssssBlurRows<false, false>(k, colour, in, out);
}

}  // namespace

// docs/algorithms.md §2.2: port exactly, including the constant 3.14 (SeparableSSS::calculateKernel).
//   offsets  o_i = −RANGE + i·step, step = 2·RANGE/(n − 1); off_i = RANGE·sign(o_i)·|o_i²|/RANGE²
//   weights  w_i = area_i·P(off_i), area_i = (|off_i − off_{i−1}| + |off_i − off_{i+1}|)/2
//   then the centre moves to index 0, each channel is divided by its sum, and strength s gives
//   w_0 ← (1 − s)·1 + s·w_0, w_i ← s·w_i, so each channel still sums to 1.
std::vector<glm::vec4> sssKernel(int taps, glm::vec3 falloff, glm::vec3 strength) {
    OHREF_CHECK(taps >= 3 && taps % 2 != 0, "sss: a kernel of an odd tap count >= 3");
    const float range = taps > 20 ? 3.0f : 2.0f;
    const float exponent = 2.0f;
    std::vector<glm::vec4> kernel(static_cast<std::size_t>(taps), glm::vec4(0.0f));

    // Calculate the offsets
    const float step = 2.0f * range / static_cast<float>(taps - 1);
    for (int i = 0; i < taps; ++i) {
        const float o = -range + static_cast<float>(i) * step;
        const float sign = o < 0.0f ? -1.0f : 1.0f;
        kernel[i].a = ((range * sign) * std::fabs(std::pow(o, exponent))) / std::pow(range, exponent);
    }
    // Calculate the weights
    for (int i = 0; i < taps; ++i) {
        const float w0 = i > 0 ? std::fabs(kernel[i].a - kernel[i - 1].a) : 0.0f;
        const float w1 = i < taps - 1 ? std::fabs(kernel[i].a - kernel[i + 1].a) : 0.0f;
        const float area = (w0 + w1) / 2.0f;
        const glm::vec3 t = area * profile(kernel[i].a, falloff);
        kernel[i] = glm::vec4(t, kernel[i].a);
    }
    // The offset 0 comes first
    const glm::vec4 centre = kernel[taps / 2];
    for (int i = taps / 2; i > 0; --i) kernel[i] = kernel[i - 1];
    kernel[0] = centre;

    // Normalise each channel by its sum, summed in the new order
    glm::vec3 sum(0.0f);
    for (const glm::vec4& k : kernel) sum += glm::vec3(k);
    for (glm::vec4& k : kernel) k = glm::vec4(glm::vec3(k) / sum, k.a);

    // Tweak by strength: lerp(1, w_0, s) for the centre, lerp(0, w_i, s) for the others
    kernel[0] = glm::vec4((1.0f - strength) * 1.0f + strength * glm::vec3(kernel[0]), kernel[0].a);
    for (int i = 1; i < taps; ++i) kernel[i] = glm::vec4(glm::vec3(kernel[i]) * strength, kernel[i].a);
    return kernel;
}

// docs/algorithms.md §2.3: 1.0/tan(0.5·radians(SSSS_FOVY)), radians as GLSL's π/180 in float32.
float sssDistanceToProjectionWindow(float fovYDegrees) {
    constexpr float kRadiansPerDegree = 0.017453292519943295f;
    return 1.0f / std::tan(0.5f * (fovYDegrees * kRadiansPerDegree));
}

// docs/algorithms.md §2.3: finalStep = sssWidth·scale·dir, ·= strength source, ·= 1.0/3.0 (the shader's
// folded constant, "as the kernels range from −3 to 3", applied for every tap count).
float sssFinalStep(float sssWidth, float distanceToProjectionWindow, float depthM, float strengthSource) {
    const float scale = distanceToProjectionWindow / depthM;
    float finalStep = sssWidth * scale;
    finalStep *= strengthSource;
    finalStep *= 1.0f / 3.0f;
    return finalStep;
}

// docs/algorithms.md §9.7: step_px = width·(d2pw/depthM)·H/3, the UV step scaled by the height for
// both directions (isotropic in pixels).
float sssStepPx(float sssWidth, float distanceToProjectionWindow, float depthM, int height) {
    return sssFinalStep(sssWidth, distanceToProjectionWindow, depthM, 1.0f) * static_cast<float>(height);
}

// docs/algorithms.md §2.3 SSSS_FOLLOW_SURFACE: saturate(300·d2pw·sssWidth·|depthM − depth|), left to right.
float sssFollowSurface(float distanceToProjectionWindow, float sssWidth, float depthM, float depth) {
    return saturate(((kSssFollowSurfaceScale * distanceToProjectionWindow) * sssWidth) * std::fabs(depthM - depth));
}

namespace {

// The checks and constants both forms of a pass share.
BlurConstants blurConstants(const SssParams& params, SssDirection direction, ImageView<const Rgb16f> in,
                            ImageView<const std::uint8_t> skinMask, ImageView<const float> viewDepth,
                            ImageView<Rgb16f> out, const std::vector<glm::vec4>& kernel) {
    const int w = in.width, h = in.height;
    const char* pass = direction == SssDirection::Horizontal ? "sss horizontal" : "sss vertical";
    checkSize(pass, "skinMask", skinMask.width, skinMask.height, w, h);
    checkSize(pass, "viewDepth", viewDepth.width, viewDepth.height, w, h);
    checkSize(pass, "output", out.width, out.height, w, h);
    return {&kernel, params.widthMetres, sssDistanceToProjectionWindow(params.fovYDegrees), params.followSurface,
            direction == SssDirection::Vertical};
}

// The pass's input as float planes (post/sss_simd.h), each skin pixel's depth checked as
// ssssBlurPixel checks it.
void decodePlanes(ImageView<const Rgb16f> in, ImageView<const std::uint8_t> skinMask, ImageView<const float> viewDepth,
                  SssPlanes& planes) {
    const std::size_t n = static_cast<std::size_t>(in.width) * in.height;
    const std::size_t size = sssPlaneFloats(in.width, in.height);
    if (planes.values.capacity() < size) planes.values = raster::PixelVector<float>();  // no copy of stale planes
    planes.values.resize(size);
    planes.width = in.width;
    planes.height = in.height;
    float* r = planes.values.data();
    float *g = r + n, *b = g + n, *depth = b + n;
    std::fill(depth + n, depth + n + kSssPlanePadding, kSssNotSkin);
    ohref::parallelRows(in.height, [&](int y) {
        const std::size_t row = static_cast<std::size_t>(y) * in.width;
        for (int x = 0; x < in.width; ++x) {
            const Rgb16f p = in(x, y);
            r[row + x] = p.r.toFloat();
            g[row + x] = p.g.toFloat();
            b[row + x] = p.b.toFloat();
            const bool skin = skinMask(x, y) != 0;
            const float d = viewDepth(x, y);
            if (skin) OHREF_CHECK(d > 0.0f && std::isfinite(d), "sss: every skin pixel has a finite view depth > 0");
            depth[row + x] = skin ? d : kSssNotSkin;
        }
    });
}

}  // namespace

void sssBlurPassReference(const SssParams& params, SssDirection direction, ImageView<const Rgb16f> in,
                          ImageView<const std::uint8_t> skinMask, ImageView<const float> viewDepth, ImageView<Rgb16f> out) {
    const std::vector<glm::vec4> kernel = sssKernel(params.taps, params.falloff, params.kernelStrength);
    const BlurConstants k = blurConstants(params, direction, in, skinMask, viewDepth, out, kernel);
    raster::Image<raster::Rgb32f> decoded;
    decode(in, decoded);
    ssssBlurPass(k, in, {std::as_const(decoded).view(), skinMask, viewDepth}, out);
}

std::size_t sssPlaneFloats(int width, int height) {
    return 4 * static_cast<std::size_t>(width) * height + kSssPlanePadding;
}

void sssBlurPass(const SssParams& params, SssDirection direction, ImageView<const Rgb16f> in,
                 ImageView<const std::uint8_t> skinMask, ImageView<const float> viewDepth, SssPlanes& decoded,
                 ImageView<Rgb16f> out) {
    const std::vector<glm::vec4> kernel = sssKernel(params.taps, params.falloff, params.kernelStrength);
    const BlurConstants k = blurConstants(params, direction, in, skinMask, viewDepth, out, kernel);
    decodePlanes(in, skinMask, viewDepth, decoded);

    // The kernel as plain arrays, and sssFollowSurface's constant products in its order
    std::vector<float> weights(4 * kernel.size());
    const std::size_t taps = kernel.size();
    for (std::size_t i = 0; i < taps; ++i) {
        weights[i] = kernel[i].r;
        weights[taps + i] = kernel[i].g;
        weights[2 * taps + i] = kernel[i].b;
        weights[3 * taps + i] = kernel[i].a;
    }
    const std::size_t n = static_cast<std::size_t>(in.width) * in.height;
    const float* planes = decoded.values.data();
    const SssRowArgs args{planes, planes + n, planes + 2 * n, planes + 3 * n, in.width, in.height,
                          weights.data(), weights.data() + taps, weights.data() + 2 * taps, weights.data() + 3 * taps,
                          static_cast<int>(taps), k.sssWidth, k.d2pw, (kSssFollowSurfaceScale * k.d2pw) * k.sssWidth,
                          k.followSurface, k.vertical, in.data, in.stride, out.data, out.stride};
    ohref::parallelRows(in.height, [&](int y) { sssBlurRowSimd(args, y); });
}

void sssBlur(const SssParams& params, ImageView<const Rgb16f> sssAccum, ImageView<const std::uint8_t> skinMask,
             ImageView<const float> viewDepth, SssScratch& scratch, ImageView<Rgb16f> sssBlurred) {
    const int w = sssAccum.width, h = sssAccum.height;
    checkSize("sss", "sssBlurred", sssBlurred.width, sssBlurred.height, w, h);
    if (scratch.horizontal.width != w || scratch.horizontal.height != h)
        scratch.horizontal = raster::Image<Rgb16f>(w, h);
    // dir = (1, 0) into the temp RT, then (0, 1) from it into SSS_BLURRED (§2.3)
    sssBlurPass(params, SssDirection::Horizontal, sssAccum, skinMask, viewDepth, scratch.decoded, scratch.horizontal.view());
    sssBlurPass(params, SssDirection::Vertical, std::as_const(scratch.horizontal).view(), skinMask, viewDepth, scratch.decoded,
                sssBlurred);
}

// docs/pipeline.md §5.5: HDR_COLOR += strength·(blurred − SSS_ACCUM) on skin pixels, per channel
// hdr + (strength·(blurred − accum)) in float32, one RGBA16F store.
void sssComposite(const SssParams& params, ImageView<const Rgba16f> hdrIn, ImageView<const Rgb16f> sssAccum,
                  ImageView<const Rgb16f> sssBlurred, ImageView<const std::uint8_t> skinMask,
                  ImageView<Rgba16f> hdrOut) {
    const int w = sssAccum.width, h = sssAccum.height;
    checkSize("sss composite", "hdrIn", hdrIn.width, hdrIn.height, w, h);
    checkSize("sss composite", "sssBlurred", sssBlurred.width, sssBlurred.height, w, h);
    checkSize("sss composite", "skinMask", skinMask.width, skinMask.height, w, h);
    checkSize("sss composite", "hdrOut", hdrOut.width, hdrOut.height, w, h);
    const float strength = params.strength;
    const auto mixChannel = [strength](Half hdr, Half blurred, Half accum) {
        return Half::fromFloat(hdr.toFloat() + strength * (blurred.toFloat() - accum.toFloat()));
    };
    ohref::parallelRows(h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            const Rgba16f in = hdrIn(x, y);
            if (skinMask(x, y) == 0) {
                hdrOut(x, y) = in;
                continue;
            }
            const Rgb16f b = sssBlurred(x, y), a = sssAccum(x, y);
            hdrOut(x, y) = {mixChannel(in.r, b.r, a.r), mixChannel(in.g, b.g, a.g), mixChannel(in.b, b.b, a.b), in.a};
        }
    });
}

}  // namespace ohref::post
