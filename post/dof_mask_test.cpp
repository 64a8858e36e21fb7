// post/dof_mask_test.cpp: DoF's background mask (post/dof_mask.h) from a triangle-id image and a
// per-triangle background flag.
#include "post/dof_mask.h"

#include "raster/rasterizer.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace ohref::post {
namespace {

using raster::Image;
using raster::kNoTriangle;

// Nothing drawn (kNoTriangle) and background triangles are 1; other triangles 0.
TEST(DofMask, MarksTheClearColourAndBackgroundTriangles) {
    Image<std::uint32_t> ids(4, 1);
    ids(0, 0) = kNoTriangle;
    ids(1, 0) = 0;  // a character triangle
    ids(2, 0) = 1;  // a background one
    ids(3, 0) = 2;  // a character triangle
    const std::vector<std::uint8_t> background = {0, 1, 0};
    Image<std::uint8_t> mask(4, 1);
    dofBackgroundMask(1, std::as_const(ids).view(), background, mask.view());
    EXPECT_EQ(mask(0, 0), 1);
    EXPECT_EQ(mask(1, 0), 0);
    EXPECT_EQ(mask(2, 0), 1);
    EXPECT_EQ(mask(3, 0), 0);
}

// Supersampled, a pixel is its block's centre sample: sample (1, 1) of each 2×2 block, (1, 1) of 3×3.
TEST(DofMask, SupersampledPixelsAreTheirCentreSample) {
    for (int k : {2, 3}) {
        Image<std::uint32_t> ids(2 * k, k, 0u);  // every sample a character triangle …
        ids(k / 2, k / 2) = kNoTriangle;         // … but block 0's centre shows the clear colour
        ids(k + k / 2, k / 2) = 0;
        ids(k, 0) = kNoTriangle;  // not block 1's centre: ignored
        const std::vector<std::uint8_t> background = {0};
        Image<std::uint8_t> mask(2, 1);
        dofBackgroundMask(k, std::as_const(ids).view(), background, mask.view());
        EXPECT_EQ(mask(0, 0), 1) << k;
        EXPECT_EQ(mask(1, 0), 0) << k;
    }
}

}  // namespace
}  // namespace ohref::post
