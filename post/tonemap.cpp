#include "post/tonemap.h"
#include "post/gpu_math.h"
#include "raster/check.h"
#include "raster/parallel.h"

#include <cmath>
#include <cstdint>

namespace ohref::post {

namespace {

// Narkowicz 2016, one channel, in the seed's order: (x*(a*x + b)) / (x*(c*x + d) + e).
float acesFilmChannel(float x) {
    constexpr float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
    return saturate((x * ((a * x) + b)) / ((x * ((c * x) + d)) + e));
}

// One channel to display space: pow(ACES(x), 1/2.2) in float (std::pow(float, float)). The pixel
// function and the pass's table both use it, so they agree by construction.
float gammaChannel(float x) {
    return std::pow(acesFilmChannel(x), kDisplayGammaExponent);
}

}  // namespace

// Narkowicz 2016, "ACES Filmic Tone Mapping Curve" (the seed's ACESFilm, docs/algorithms.md §8.3).
glm::vec3 ACESFilm(glm::vec3 x) {
    return {acesFilmChannel(x.r), acesFilmChannel(x.g), acesFilmChannel(x.b)};
}

// docs/algorithms.md §8.3 then §9.1: ACES, pow(·, 1/2.2) in float (std::pow(float, float)), unorm8;
// the luma is the dot product of the float gamma colour, summed r, g, b in that order.
raster::Rgba8 tonemapPixel(glm::vec3 hdr) {
    const glm::vec3 gamma(gammaChannel(hdr.r), gammaChannel(hdr.g), gammaChannel(hdr.b));
    const float luma = ((gamma.r * 0.299f) + (gamma.g * 0.587f)) + (gamma.b * 0.114f);
    return {raster::toUnorm8(gamma.r), raster::toUnorm8(gamma.g), raster::toUnorm8(gamma.b),
            raster::toUnorm8(luma)};
}

// The pass's per-channel table: every RGBA16F channel value is one of 65536 halves, and a channel's
// gamma value depends on that channel alone, so gammaChannel is computed once per half and looked
// up per pixel, with the channel's unorm8 code beside it. Only the luma mixes channels; it is
// summed from the looked-up floats exactly as tonemapPixel sums them. Built on first use (a
// function-local static: thread-safe).
namespace {

struct GammaTable {
    float gamma[65536];
    std::uint8_t code[2][65536];  // per raster::Unorm8Rounding
    GammaTable() {
        for (std::uint32_t bits = 0; bits < 65536; ++bits) {
            const float x = raster::halfBitsToFloat(static_cast<std::uint16_t>(bits));
            gamma[bits] = gammaChannel(x);
            code[0][bits] = raster::toUnorm8(gamma[bits], raster::Unorm8Rounding::NearestTiesUp);
            code[1][bits] = raster::toUnorm8(gamma[bits], raster::Unorm8Rounding::NearestTiesEven);
        }
    }
};

const GammaTable& gammaTable() {
    static const GammaTable table;
    return table;
}

}  // namespace

void tonemap(const TonemapParams& /*params*/, raster::ImageView<const raster::Rgba16f> hdrIn,
             raster::ImageView<raster::Rgba8> ldrOut) {
    OHREF_CHECK(hdrIn.width == ldrOut.width && hdrIn.height == ldrOut.height,
                "tonemap: the LDR target has HDR_COLOR's size");
    const GammaTable& table = gammaTable();
    const std::uint8_t* code = table.code[raster::unorm8Rounding() == raster::Unorm8Rounding::NearestTiesEven ? 1 : 0];
    // Tone-map each row (fixed chunks of kRowsPerTask rows); every pixel has one writer. Equal to
    // tonemapPixel per pixel (tonemap_test.cpp checks every half of each channel and the luma).
    ohref::parallelRows(hdrIn.height, [&](int y) {
        const raster::Rgba16f* in = hdrIn.row(y).data();
        raster::Rgba8* out = ldrOut.row(y).data();
        for (int x = 0; x < hdrIn.width; ++x) {
            const std::uint16_t r = in[x].r.bits, g = in[x].g.bits, b = in[x].b.bits;
            const float luma = ((table.gamma[r] * 0.299f) + (table.gamma[g] * 0.587f)) + (table.gamma[b] * 0.114f);
            out[x] = {code[r], code[g], code[b], raster::toUnorm8(luma)};
        }
    });
}

}  // namespace ohref::post
