// post/tonemap.h: HDR_COLOR (RGBA16F) to the LDR image (RGBA8), with the FXAA luma in alpha.
//
// docs/pipeline.md §5.6 and docs/algorithms.md §8.3, §9.1: per pixel, rgb = ACESFilm(hdr.rgb) (Narkowicz
// 2016, the seed's shader), then pow(rgb, 1/2.2) (not the sRGB curve, docs/algorithms.md §7.6), stored
// as unorm8 (raster::toUnorm8, docs/algorithms.md §7.7), and alpha = unorm8 of
// dot(rgbGamma, (0.299, 0.587, 0.114)).
//
// Decisions: the luma is taken from the float gamma-space colour, before quantization, and then
// quantized once like the colour ("luma is quantized to 8 bits like the colour", §9.1), which is
// what the GPU shader writing gl_FragColor.a does; it is not recomputed from the stored bytes. The
// HDR alpha is not read. Exposure is 1 (the job has no exposure key; the Narkowicz fit is used
// pre-exposed, without the blog's 0.6 factor), so TonemapParams is empty for now.
//
// Not here: FXAA (post/fxaa) and the final alpha = 1 of the canvas image (the blit). Every pixel
// is independent; rows are split into fixed chunks, so the output does not depend on the thread
// count.
#pragma once

#include "raster/formats.h"
#include "raster/image.h"

#include <glm/glm.hpp>

namespace ohref::post {

// Nothing to set yet: exposure is fixed at 1 (see above).
struct TonemapParams {};

// Narkowicz 2016, "ACES Filmic Tone Mapping Curve", as the seed's ACESFilm:
// clamp((x(2.51x + 0.03))/(x(2.43x + 0.59) + 0.14), 0, 1) per channel, float32 in that order. The
// clamp returns 0 for a NaN quotient (+INF or −INF input), as GPUs' min/max do.
glm::vec3 ACESFilm(glm::vec3 x);

// The display exponent 1/2.2 as the shader's constant 1.0/2.2 folds in float32 (0.45454544f; the
// double 1/2.2 rounds to the next float up, 0.45454547f).
inline constexpr float kDisplayGammaExponent = 1.0f / 2.2f;

// One pixel of the pass: the RGBA8 value of linear HDR rgb.
raster::Rgba8 tonemapPixel(glm::vec3 hdr);

// The pass. hdrIn and ldrOut must have the same size (checked; abort on mismatch).
void tonemap(const TonemapParams& params, raster::ImageView<const raster::Rgba16f> hdrIn,
             raster::ImageView<raster::Rgba8> ldrOut);

}  // namespace ohref::post
