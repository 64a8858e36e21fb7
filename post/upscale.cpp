#include "post/upscale.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ohref::post {

namespace {

using raster::Rgba8;

// Rows per task: a fixed partition (STYLE.md §7), independent of the thread count.
constexpr int kRowsPerTask = 16;

// GLSL mix(a, b, t) = a·(1 − t) + b·t.
float mix(float a, float b, float t) {
    return (a * (1.0f - t)) + (b * t);
}

// One axis of ALGORITHMS.md §7.5 with CLAMP_TO_EDGE: the two texels and α for destination
// index i of dstSize over srcSize texels, u = (i + 0.5)/dstSize, x = u·srcSize − 0.5.
struct Axis {
    int i0, i1;
    float alpha;
};

Axis axis(int i, int dstSize, int srcSize) {
    const float u = (static_cast<float>(i) + 0.5f) / static_cast<float>(dstSize);
    const float x = (u * static_cast<float>(srcSize)) - 0.5f;
    const float fx = std::floor(x);
    const int i0 = static_cast<int>(fx);
    return {std::clamp(i0, 0, srcSize - 1), std::clamp(i0 + 1, 0, srcSize - 1), x - fx};
}

float channel(const Rgba8& c, int k) {
    const std::uint8_t codes[4] = {c.r, c.g, c.b, c.a};
    return raster::fromUnorm8(codes[k]);
}

}  // namespace

// PIPELINE.md step 7 with ALGORITHMS.md §7.5.
void upscaleBilinear(raster::ImageView<const Rgba8> src, raster::ImageView<Rgba8> dst, bool opaque) {
    if (src.width <= 0 || src.height <= 0 || dst.width <= 0 || dst.height <= 0) {
        std::fprintf(stderr, "ohref: blit: empty image (source %dx%d, canvas %dx%d)\n", src.width, src.height,
                     dst.width, dst.height);
        std::abort();
    }
    const bool copy = src.width == dst.width && src.height == dst.height;
    // Filter (or copy) each row chunk; every pixel has one writer.
    tbb::parallel_for(
        tbb::blocked_range<int>(0, dst.height, kRowsPerTask),
        [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y != rows.end(); ++y) {
                Rgba8* out = dst.row(y).data();
                if (copy) {
                    const Rgba8* in = src.row(y).data();
                    for (int x = 0; x < dst.width; ++x) out[x] = {in[x].r, in[x].g, in[x].b, opaque ? std::uint8_t{255} : in[x].a};
                    continue;
                }
                const Axis ay = axis(y, dst.height, src.height);
                for (int x = 0; x < dst.width; ++x) {
                    const Axis ax = axis(x, dst.width, src.width);
                    const Rgba8 &t00 = src(ax.i0, ay.i0), &t10 = src(ax.i1, ay.i0);
                    const Rgba8 &t01 = src(ax.i0, ay.i1), &t11 = src(ax.i1, ay.i1);
                    std::uint8_t c[4];
                    for (int k = 0; k < 4; ++k) {
                        const float top = mix(channel(t00, k), channel(t10, k), ax.alpha);
                        const float bottom = mix(channel(t01, k), channel(t11, k), ax.alpha);
                        c[k] = raster::toUnorm8(mix(top, bottom, ay.alpha));
                    }
                    out[x] = {c[0], c[1], c[2], opaque ? std::uint8_t{255} : c[3]};
                }
            }
        },
        tbb::simple_partitioner());
}

}  // namespace ohref::post
