#include "post/bloom.h"

#include "shading/color.h"
#include "raster/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

namespace ohref::post {

namespace {

using raster::Half;
using raster::ImageView;
using raster::Rgba16f;

// Rows per task: a fixed partition (STYLE.md §7), independent of the thread count.
constexpr int kRowsPerTask = 16;

void checkSameSize(const char* what, int w0, int h0, int w1, int h1) {
    if (w0 != w1 || h0 != h1) {
        std::fprintf(stderr, "ohref: bloom: %s: %dx%d vs %dx%d (expected the same size)\n", what, w0, h0, w1, h1);
        std::abort();
    }
}

void checkNotEmpty(const char* what, int w, int h) {
    if (w < 1 || h < 1) {
        std::fprintf(stderr, "ohref: bloom: %s is %dx%d (expected at least 1x1)\n", what, w, h);
        std::abort();
    }
}

// Runs rowFn(y) for every row, in fixed chunks of kRowsPerTask rows; each row has one writer.
template <class RowFn>
void forEachRow(int height, const RowFn& rowFn) {
    ohref::parallelFor(
        tbb::blocked_range<int>(0, height, kRowsPerTask),
        [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y != rows.end(); ++y) rowFn(y);
        },
        tbb::simple_partitioner());
}

glm::vec4 load(const Rgba16f& p) {
    return {p.r.toFloat(), p.g.toFloat(), p.b.toFloat(), p.a.toFloat()};
}

// An RGBA16F render-target store (ALGORITHMS.md §7.7, §9.5: raster::Half rounds as the GPU does).
Rgba16f store(glm::vec4 c) {
    return {Half::fromFloat(c.r), Half::fromFloat(c.g), Half::fromFloat(c.b), Half::fromFloat(c.a)};
}

// A level being read, widened to float32 once per pass: every half is a float32, so the taps read
// the same values as from the fp16 texels, without converting each texel 8 to 20 times.
struct FloatTexture {
    std::vector<glm::vec4> texels;
    int width = 0;
    int height = 0;

    explicit FloatTexture(ImageView<const Rgba16f> src)
        : texels(static_cast<std::size_t>(src.width) * src.height), width(src.width), height(src.height) {
        forEachRow(height, [&](int y) {
            const Rgba16f* in = src.row(y).data();
            glm::vec4* out = texels.data() + static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x) out[x] = load(in[x]);
        });
    }
    const glm::vec4& operator()(int x, int y) const { return texels[static_cast<std::size_t>(y) * width + x]; }
};

// ALGORITHMS.md §7.5, LINEAR with CLAMP_TO_EDGE (the engine's ping-pong sampler):
// x = u·W − 0.5, i0 = floor(x), α = x − i0, texels clamp(i0, 0, W − 1) and clamp(i0 + 1, 0, W − 1);
// the same in y with β. Blended as mix(mix(t00, t10, α), mix(t01, t11, α), β), mix(a, b, t) =
// a·(1 − t) + b·t, float32 weights without the 8-bit quantization of some GPUs (§9.10).
glm::vec4 sampleLinearClamp(const FloatTexture& src, glm::vec2 uv) {
    const float x = (uv.x * static_cast<float>(src.width)) - 0.5f;
    const float y = (uv.y * static_cast<float>(src.height)) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float alpha = x - fx, beta = y - fy;
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    const int x0 = std::clamp(ix, 0, src.width - 1), x1 = std::clamp(ix + 1, 0, src.width - 1);
    const int y0 = std::clamp(iy, 0, src.height - 1), y1 = std::clamp(iy + 1, 0, src.height - 1);
    const glm::vec4 top = (src(x0, y0) * (1.0f - alpha)) + (src(x1, y0) * alpha);
    const glm::vec4 bottom = (src(x0, y1) * (1.0f - alpha)) + (src(x1, y1) * alpha);
    return (top * (1.0f - beta)) + (bottom * beta);
}

// ALGORITHMS.md §3.1 and §9.2: the halfpixel of the texture being read, h = offset·(0.5/W, 0.5/H).
glm::vec2 halfpixel(ImageView<const Rgba16f> src, float offset) {
    return offset * glm::vec2(0.5f / static_cast<float>(src.width), 0.5f / static_cast<float>(src.height));
}

// The destination's texel-centre UV, ((x + 0.5)/W, (y + 0.5)/H).
glm::vec2 texelCentreUv(int x, int y, int width, int height) {
    return {(static_cast<float>(x) + 0.5f) / static_cast<float>(width),
            (static_cast<float>(y) + 0.5f) / static_cast<float>(height)};
}

// ALGORITHMS.md §3.1 Up, before the store: the axis taps at ±2h (weight 1), then the diagonal
// taps at (±h.x, ±h.y) (weight 2), summed in the order §3.1 writes them, divided by 12. (KWin's
// shader interleaves axis and diagonal taps around the circle; the engine's shader is not in the
// spec, so §3.1's grouping is the reference. The orders differ by float32 round-off only.)
glm::vec4 kawaseUpTaps(const FloatTexture& texture, glm::vec2 uv, glm::vec2 h) {
    const glm::vec2 h2 = 2.0f * h;
    glm::vec4 axis = sampleLinearClamp(texture, uv + glm::vec2(-h2.x, 0.0f));
    axis += sampleLinearClamp(texture, uv + glm::vec2(h2.x, 0.0f));
    axis += sampleLinearClamp(texture, uv + glm::vec2(0.0f, h2.y));
    axis += sampleLinearClamp(texture, uv + glm::vec2(0.0f, -h2.y));
    glm::vec4 diagonal = sampleLinearClamp(texture, uv + glm::vec2(-h.x, h.y));
    diagonal += sampleLinearClamp(texture, uv + glm::vec2(h.x, h.y));
    diagonal += sampleLinearClamp(texture, uv + glm::vec2(h.x, -h.y));
    diagonal += sampleLinearClamp(texture, uv + glm::vec2(-h.x, -h.y));
    return (axis + (2.0f * diagonal)) / 12.0f;
}

// Resizes img to w × h unless it already has that size (its pixels are then overwritten).
void ensureSize(raster::Image<Rgba16f>& img, int w, int h) {
    if (img.width != w || img.height != h) img = raster::Image<Rgba16f>(w, h);
}

}  // namespace

// ALGORITHMS.md §9.2: offset = 1 + 2·radius.
float bloomOffset(float radius) {
    return 1.0f + (2.0f * radius);
}

// ALGORITHMS.md §9.2 and PIPELINE.md step 5: Rec.709 luminance of the linear colour, kept when it
// exceeds the threshold (strictly greater; a NaN luminance is not greater, so it gives black).
void bloomBrightPass(float threshold, ImageView<const Rgba16f> src, ImageView<Rgba16f> dst) {
    checkSameSize("bright pass", src.width, src.height, dst.width, dst.height);
    forEachRow(src.height, [&](int y) {
        const Rgba16f* in = src.row(y).data();
        Rgba16f* out = dst.row(y).data();
        for (int x = 0; x < src.width; ++x) {
            const glm::vec3 c(in[x].r.toFloat(), in[x].g.toFloat(), in[x].b.toFloat());
            out[x] = shading::luminanceRec709(c) > threshold ? in[x] : Rgba16f{};
        }
    });
}

// ALGORITHMS.md §3.1 Down (Bjørge 2015; KWin's blur shader order): 4·centre, then the diagonals
// −h, +h, (h.x, −h.y), (−h.x, h.y), divided by 8. With a 2:1 ratio and offset 1 this is a 2×2 box.
void kawaseDown(ImageView<const Rgba16f> src, float offset, ImageView<Rgba16f> dst) {
    checkNotEmpty("down source", src.width, src.height);
    const glm::vec2 h = halfpixel(src, offset);
    const FloatTexture texture(src);
    forEachRow(dst.height, [&](int y) {
        Rgba16f* out = dst.row(y).data();
        for (int x = 0; x < dst.width; ++x) {
            const glm::vec2 uv = texelCentreUv(x, y, dst.width, dst.height);
            glm::vec4 sum = sampleLinearClamp(texture, uv) * 4.0f;
            sum += sampleLinearClamp(texture, uv - h);
            sum += sampleLinearClamp(texture, uv + h);
            sum += sampleLinearClamp(texture, uv + glm::vec2(h.x, -h.y));
            sum += sampleLinearClamp(texture, uv + glm::vec2(-h.x, h.y));
            out[x] = store(sum / 8.0f);
        }
    });
}

// ALGORITHMS.md §3.1 Up (Bjørge 2015), stored once.
void kawaseUp(ImageView<const Rgba16f> src, float offset, ImageView<Rgba16f> dst) {
    checkNotEmpty("up source", src.width, src.height);
    const glm::vec2 h = halfpixel(src, offset);
    const FloatTexture texture(src);
    forEachRow(dst.height, [&](int y) {
        Rgba16f* out = dst.row(y).data();
        for (int x = 0; x < dst.width; ++x)
            out[x] = store(kawaseUpTaps(texture, texelCentreUv(x, y, dst.width, dst.height), h));
    });
}

// ALGORITHMS.md §3.2 step 3 and §9.2, the additive chain: U_k = Up(U_{k+1}) + L_k. The sum is
// formed in float32 and rounded to fp16 once, as a shader that reads L_k and returns the sum does.
void kawaseUpAdd(ImageView<const Rgba16f> src, float offset, ImageView<const Rgba16f> add,
                 ImageView<Rgba16f> dst) {
    checkNotEmpty("up source", src.width, src.height);
    checkSameSize("up addend", add.width, add.height, dst.width, dst.height);
    const glm::vec2 h = halfpixel(src, offset);
    const FloatTexture texture(src);
    forEachRow(dst.height, [&](int y) {
        const Rgba16f* level = add.row(y).data();
        Rgba16f* out = dst.row(y).data();
        for (int x = 0; x < dst.width; ++x)
            out[x] = store(kawaseUpTaps(texture, texelCentreUv(x, y, dst.width, dst.height), h) + load(level[x]));
    });
}

// ALGORITHMS.md §3.2 with §9.2's choices (see bloom.h): bright pass, 4 Downs, the additive Up
// chain, a last Up to the internal size, then HDR += intensity·bloom.
// hdr.rgb + intensity·bloom.rgb in float32, one fp16 store; alpha is hdrIn's bits. Each pixel
// is read then written by the same iteration, so hdrOut may alias hdrIn.
void bloomComposite(float intensity, ImageView<const Rgba16f> hdrIn, ImageView<const Rgba16f> glowIn,
                    ImageView<Rgba16f> hdrOut) {
    checkSameSize("hdrIn vs hdrOut", hdrIn.width, hdrIn.height, hdrOut.width, hdrOut.height);
    checkSameSize("hdrIn vs bloom", hdrIn.width, hdrIn.height, glowIn.width, glowIn.height);
    forEachRow(hdrIn.height, [&](int y) {
        const Rgba16f* in = hdrIn.row(y).data();
        const Rgba16f* glow = glowIn.row(y).data();
        Rgba16f* out = hdrOut.row(y).data();
        for (int x = 0; x < hdrIn.width; ++x) {
            const glm::vec4 c = load(in[x]), b = load(glow[x]);
            const Half a = in[x].a;
            out[x] = {Half::fromFloat(c.r + (intensity * b.r)), Half::fromFloat(c.g + (intensity * b.g)),
                      Half::fromFloat(c.b + (intensity * b.b)), a};
        }
    });
}

void bloom(const BloomParams& params, ImageView<const Rgba16f> hdrIn, BloomScratch& scratch,
           ImageView<Rgba16f> hdrOut) {
    checkSameSize("hdrIn vs hdrOut", hdrIn.width, hdrIn.height, hdrOut.width, hdrOut.height);
    checkNotEmpty("hdrIn", hdrIn.width, hdrIn.height);
    const float offset = bloomOffset(params.radius);

    // Bright pass at the internal size (L0)
    ensureSize(scratch.bright, hdrIn.width, hdrIn.height);
    bloomBrightPass(params.threshold, hdrIn, scratch.bright.view());

    // L1..L4, each Down from the level above, sizes max(1, floor(size/2))
    ImageView<const Rgba16f> above = std::as_const(scratch.bright).view();
    for (raster::Image<Rgba16f>& level : scratch.down) {
        ensureSize(level, bloomLevelSize(above.width), bloomLevelSize(above.height));
        kawaseDown(above, offset, level.view());
        above = std::as_const(level).view();
    }

    // U4 = L4; U_k = Up(U_{k+1}) + L_k for k = 3, 2, 1 (up[k] holds U_{k+1})
    scratch.up[3] = scratch.down[3];
    for (int k = 2; k >= 0; --k) {
        const raster::Image<Rgba16f>& level = scratch.down[k];
        ensureSize(scratch.up[k], level.width, level.height);
        kawaseUpAdd(std::as_const(scratch.up[k + 1]).view(), offset, level.view(), scratch.up[k].view());
    }

    // bloom = Up(U1) at the internal size
    ensureSize(scratch.bloom, hdrIn.width, hdrIn.height);
    kawaseUp(std::as_const(scratch.up[0]).view(), offset, scratch.bloom.view());

    bloomComposite(params.intensity, hdrIn, std::as_const(scratch.bloom).view(), hdrOut);
}

}  // namespace ohref::post
