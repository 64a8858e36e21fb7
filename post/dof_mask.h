// post/dof_mask.h: which pixels DoF may blur (docs/pipeline.md §5.6; docs/post.md).
//
// background_mask is 1 where nothing was drawn (the clear colour: kNoTriangle) or where the
// visible triangle belongs to a mesh whose node or an ancestor is `extras.background`, else 0. The
// caller gives the triangle-id image of the rasterizer (raster/rasterizer.h) and, per rasterized
// triangle, whether it is background. At the internal size: supersampled (k > 1), each mask pixel
// is classified by the centre sample (⌊k/2⌋, ⌊k/2⌋) of its k×k block, as the resolve pass's view
// depth is (post/resolve.h). Rows in fixed chunks (ohref::parallelRows).
#pragma once

#include "raster/image.h"

#include <cstdint>
#include <span>

namespace ohref::post {

// triangleIds is k × mask's size (checked); every id other than kNoTriangle indexes
// triangleIsBackground (checked by the caller: the frame validates a given triangle_id first).
void dofBackgroundMask(int k, raster::ImageView<const std::uint32_t> triangleIds, std::span<const std::uint8_t> triangleIsBackground,
                       raster::ImageView<std::uint8_t> mask);

}  // namespace ohref::post
