#include "post/tonemap.h"
#include "post/gpu_math.h"
#include "raster/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ohref::post {

namespace {

// Rows per task: a fixed partition (STYLE.md §7), independent of the thread count.
constexpr int kRowsPerTask = 16;


// Narkowicz 2016, one channel, in the seed's order: (x*(a*x + b)) / (x*(c*x + d) + e).
float acesFilmChannel(float x) {
    constexpr float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
    return saturate((x * ((a * x) + b)) / ((x * ((c * x) + d)) + e));
}

}  // namespace

// Narkowicz 2016, "ACES Filmic Tone Mapping Curve" (the seed's ACESFilm, ALGORITHMS.md §8.3).
glm::vec3 ACESFilm(glm::vec3 x) {
    return {acesFilmChannel(x.r), acesFilmChannel(x.g), acesFilmChannel(x.b)};
}

// ALGORITHMS.md §8.3 then §9.1: ACES, pow(·, 1/2.2) in float (std::pow(float, float)), unorm8;
// the luma is the dot product of the float gamma colour, summed r, g, b in that order.
raster::Rgba8 tonemapPixel(glm::vec3 hdr) {
    const glm::vec3 ldr = ACESFilm(hdr);
    const glm::vec3 gamma(std::pow(ldr.r, kDisplayGammaExponent), std::pow(ldr.g, kDisplayGammaExponent),
                          std::pow(ldr.b, kDisplayGammaExponent));
    const float luma = ((gamma.r * 0.299f) + (gamma.g * 0.587f)) + (gamma.b * 0.114f);
    return {raster::toUnorm8(gamma.r), raster::toUnorm8(gamma.g), raster::toUnorm8(gamma.b),
            raster::toUnorm8(luma)};
}

void tonemap(const TonemapParams& /*params*/, raster::ImageView<const raster::Rgba16f> hdrIn,
             raster::ImageView<raster::Rgba8> ldrOut) {
    if (hdrIn.width != ldrOut.width || hdrIn.height != ldrOut.height) {
        std::fprintf(stderr, "ohref: tonemap: HDR_COLOR is %dx%d but the LDR target is %dx%d\n", hdrIn.width,
                     hdrIn.height, ldrOut.width, ldrOut.height);
        std::abort();
    }
    // Tone-map each row chunk; every pixel has one writer.
    ohref::parallelFor(
        tbb::blocked_range<int>(0, hdrIn.height, kRowsPerTask),
        [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y != rows.end(); ++y) {
                const raster::Rgba16f* in = hdrIn.row(y).data();
                raster::Rgba8* out = ldrOut.row(y).data();
                for (int x = 0; x < hdrIn.width; ++x)
                    out[x] = tonemapPixel({in[x].r.toFloat(), in[x].g.toFloat(), in[x].b.toFloat()});
            }
        },
        tbb::simple_partitioner());
}

}  // namespace ohref::post
