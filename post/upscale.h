// post/upscale.h: the blit of the LDR image (RGBA8) to the canvas size.
//
// docs/pipeline.md §5.7 ("bilinear when the internal resolution is lower"; quality low renders at
// 50 % and upscales to the canvas). Destination pixel (x, y) samples the source at its centre,
// u = (x + 0.5)/dstW, v = (y + 0.5)/dstH, with docs/algorithms.md §7.5's bilinear and CLAMP_TO_EDGE
// (x_s = u·srcW − 0.5, i0 = floor(x_s), α = frac(x_s), texels clamp(i, 0, W − 1)), on the float
// values code/255, blended as GLSL mix(mix(t00, t10, α), mix(t01, t11, α), β) with
// mix(a, b, t) = a·(1 − t) + b·t, and stored with raster::toUnorm8 (§7.7). Weights are not
// quantized (§9.10). Float32 in that order.
//
// Decisions:
//  * Equal sizes are an exact copy: u·W − 0.5 is then the texel itself, up to float32 round-off
//    in (x + 0.5)/W·W; the copy makes "same size = same bytes" hold by construction.
//  * opaque = true stores alpha 255 (the canvas image has alpha 1, §9.1: the LDR alpha holds the
//    FXAA luma, which must not reach the canvas); opaque = false filters alpha like the colour.
//  * A smaller destination is filtered the same way (no mips): the pipeline never downscales.
//
// Rows are split into fixed chunks, so the output does not depend on the thread count.
#pragma once

#include "raster/formats.h"
#include "raster/image.h"

namespace ohref::post {

// The blit. src and dst must not be empty (checked; abort).
void upscaleBilinear(raster::ImageView<const raster::Rgba8> src, raster::ImageView<raster::Rgba8> dst, bool opaque);

}  // namespace ohref::post
