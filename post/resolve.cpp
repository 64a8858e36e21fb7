#include "post/resolve.h"

#include "raster/check.h"
#include "raster/parallel.h"

#include <glm/glm.hpp>

namespace ohref::post {

namespace {

void checkBlocks(int k, int srcWidth, int srcHeight, int dstWidth, int dstHeight) {
    OHREF_CHECK(k >= 1 && srcWidth == dstWidth * k && srcHeight == dstHeight * k, "resolve: the source is k × the destination");
}

}  // namespace

void resolveBlocks(int k, raster::ImageView<const raster::Rgba16f> src, raster::ImageView<raster::Rgba16f> dst) {
    checkBlocks(k, src.width, src.height, dst.width, dst.height);
    const float inverseArea = 1.0f / static_cast<float>(k * k);
    ohref::parallelRows(dst.height, [&](int y) {
        for (int x = 0; x < dst.width; ++x) {
            glm::vec4 sum(0.0f);
            for (int j = 0; j < k; ++j)
                for (int i = 0; i < k; ++i) {
                    const raster::Rgba16f& p = src(x * k + i, y * k + j);
                    sum += glm::vec4(p.r.toFloat(), p.g.toFloat(), p.b.toFloat(), p.a.toFloat());
                }
            const glm::vec4 mean = sum * inverseArea;
            dst(x, y) = {raster::Half::fromFloat(mean.r), raster::Half::fromFloat(mean.g), raster::Half::fromFloat(mean.b),
                         raster::Half::fromFloat(mean.a)};
        }
    });
}

void resolveCentres(int k, raster::ImageView<const float> src, raster::ImageView<float> dst) {
    checkBlocks(k, src.width, src.height, dst.width, dst.height);
    const int centre = k / 2;
    ohref::parallelRows(dst.height, [&](int y) {
        for (int x = 0; x < dst.width; ++x) dst(x, y) = src(x * k + centre, y * k + centre);
    });
}

}  // namespace ohref::post
