#include "post/dof_mask.h"

#include "raster/check.h"
#include "raster/parallel.h"
#include "raster/rasterizer.h"

namespace ohref::post {

void dofBackgroundMask(int k, raster::ImageView<const std::uint32_t> triangleIds, std::span<const std::uint8_t> triangleIsBackground,
                       raster::ImageView<std::uint8_t> mask) {
    OHREF_CHECK(k >= 1 && triangleIds.width == mask.width * k && triangleIds.height == mask.height * k,
                "dof mask: the triangle ids are k × the mask");
    const int centre = k / 2;
    ohref::parallelRows(mask.height, [&](int y) {
        for (int x = 0; x < mask.width; ++x) {
            const std::uint32_t id = triangleIds(x * k + centre, y * k + centre);
            const bool background = id == raster::kNoTriangle || triangleIsBackground[id] != 0;
            mask(x, y) = background ? 1 : 0;
        }
    });
}

}  // namespace ohref::post
