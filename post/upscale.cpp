#include "post/upscale.h"
#include "raster/check.h"
#include "raster/parallel.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ohref::post {

namespace {

using raster::Rgba8;

// GLSL mix(a, b, t) = a·(1 − t) + b·t.
float mix(float a, float b, float t) {
    return (a * (1.0f - t)) + (b * t);
}

// One axis of docs/algorithms.md §7.5 with CLAMP_TO_EDGE: the two texels and α for destination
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

// code/255 for every code (raster::fromUnorm8's values, looked up instead of divided per tap).
struct Unorm8Table {
    float value[256];
    Unorm8Table() {
        for (int c = 0; c < 256; ++c) value[c] = raster::fromUnorm8(static_cast<std::uint8_t>(c));
    }
};

// docs/algorithms.md §7.5: mix(mix(t00, t10, α), mix(t01, t11, α), β) of one channel's codes.
std::uint8_t blend(const Unorm8Table& t, std::uint8_t c00, std::uint8_t c10, std::uint8_t c01, std::uint8_t c11,
                   float alpha, float beta) {
    const float top = mix(t.value[c00], t.value[c10], alpha);
    const float bottom = mix(t.value[c01], t.value[c11], alpha);
    return raster::toUnorm8(mix(top, bottom, beta));
}

}  // namespace

// docs/pipeline.md §5.7 with docs/algorithms.md §7.5.
void upscaleBilinear(raster::ImageView<const Rgba8> src, raster::ImageView<Rgba8> dst, bool opaque) {
    OHREF_CHECK(src.width > 0 && src.height > 0 && dst.width > 0 && dst.height > 0,
                "blit: a source and a canvas of at least 1x1");
    const bool copy = src.width == dst.width && src.height == dst.height;
    // The column axes are the same for every row: computed once per pass.
    std::vector<Axis> columns(static_cast<std::size_t>(dst.width));
    for (int x = 0; x < dst.width; ++x) columns[static_cast<std::size_t>(x)] = axis(x, dst.width, src.width);
    const Unorm8Table table;
    // Filter (or copy) each row; every pixel has one writer.
    ohref::parallelRows(dst.height, [&](int y) {
        Rgba8* out = dst.row(y).data();
        if (copy) {
            const Rgba8* in = src.row(y).data();
            for (int x = 0; x < dst.width; ++x) out[x] = {in[x].r, in[x].g, in[x].b, opaque ? std::uint8_t{255} : in[x].a};
            return;
        }
        const Axis ay = axis(y, dst.height, src.height);
        const Rgba8* row0 = src.row(ay.i0).data();
        const Rgba8* row1 = src.row(ay.i1).data();
        for (int x = 0; x < dst.width; ++x) {
            const Axis& ax = columns[static_cast<std::size_t>(x)];
            const Rgba8 &t00 = row0[ax.i0], &t10 = row0[ax.i1], &t01 = row1[ax.i0], &t11 = row1[ax.i1];
            const float a = ax.alpha, b = ay.alpha;
            out[x] = {blend(table, t00.r, t10.r, t01.r, t11.r, a, b), blend(table, t00.g, t10.g, t01.g, t11.g, a, b),
                      blend(table, t00.b, t10.b, t01.b, t11.b, a, b),
                      opaque ? std::uint8_t{255} : blend(table, t00.a, t10.a, t01.a, t11.a, a, b)};
        }
    });
}

}  // namespace ohref::post
