// post/resolve.h: the supersampled frame down to the internal size (docs/post.md "Supersampling").
//
// With output.supersample K > 1 the raster, forward and SSS passes run at K × the internal size in
// each axis; the resolve pass then gives the post stack its internal-size inputs:
//   resolveBlocks  — each K×K block of the HDR averaged in linear light, all four channels: the
//                    samples summed in float32 in row-major sample order, times 1/K² (float32),
//                    one fp16 store (raster::Half, round toward zero as a render target);
//   resolveCentres — each block's centre sample (⌊K/2⌋, ⌊K/2⌋) of a float image (the view depth,
//                    for DoF, which runs at the internal size; a depth is not averaged).
// Rows are split into fixed chunks (ohref::parallelRows); the output does not depend on the
// thread count.
#pragma once

#include "raster/formats.h"
#include "raster/image.h"

namespace ohref::post {

// dst is src's size divided by k (checked: src is exactly k × dst in each axis).
void resolveBlocks(int k, raster::ImageView<const raster::Rgba16f> src, raster::ImageView<raster::Rgba16f> dst);
void resolveCentres(int k, raster::ImageView<const float> src, raster::ImageView<float> dst);

}  // namespace ohref::post
