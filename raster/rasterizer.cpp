#include "raster/rasterizer.h"

#include "raster/formats.h"
#include "raster/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>

namespace ohref::raster {

VisibilityBuffer::VisibilityBuffer(int w, int h)
    : width(w), height(h), depth(static_cast<std::size_t>(w) * h), triangle(static_cast<std::size_t>(w) * h) {
    clear();
}

void VisibilityBuffer::clear() {
    parallelFill(depth.data(), depth.size(), toDepthCode(1.0f));
    parallelFill(triangle.data(), triangle.size(), kNoTriangle);
}

namespace {

std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

void rowSpan(const TriangleSetup& t, int py, int& xl, int& xr) {
    // With X = 256·px + 128, edge i covers px where 256·a·px + r >= 0, r = a·128 + b·Y + c + bias.
    std::int64_t lo = t.minX, hi = t.maxX;
    const std::int64_t Y = py * kSubPixelScale + kSubPixelScale / 2;
    for (int i = 0; i < 3; ++i) {
        const std::int64_t r = t.a[i] * (kSubPixelScale / 2) + t.b[i] * Y + t.c[i] + t.bias[i];
        const std::int64_t step = t.a[i] * kSubPixelScale;
        if (step > 0) lo = std::max(lo, -floorDiv(r, step));         // px >= ceil(-r / step)
        else if (step < 0) hi = std::min(hi, floorDiv(r, -step));    // px <= floor(r / -step)
        else if (r < 0) hi = lo - 1;                                  // a horizontal edge the row is outside
    }
    xl = static_cast<int>(lo);
    xr = static_cast<int>(hi);
}

void rasterizeVisibility(std::span<const TriangleSetup> triangles, VisibilityBuffer& vis, const CoverageTest& coverage) {
    const int bands = (vis.height + kBandHeight - 1) / kBandHeight;
    // Bin every triangle, in submission order, into the bands its pixel box touches.
    std::vector<std::vector<std::uint32_t>> bins(bands);
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        const TriangleSetup& t = triangles[i];
        for (int b = t.minY / kBandHeight; b <= t.maxY / kBandHeight && b < bands; ++b)
            bins[b].push_back(static_cast<std::uint32_t>(i));
    }
    ohref::parallelFor(
        tbb::blocked_range<int>(0, bands, 1),
        [&](const tbb::blocked_range<int>& range) {
            for (int band = range.begin(); band != range.end(); ++band) {
                const int y0 = band * kBandHeight, y1 = std::min(vis.height, y0 + kBandHeight) - 1;
                for (const std::uint32_t index : bins[band]) {
                    const TriangleSetup& t = triangles[index];
                    const double inv = 1.0 / static_cast<double>(t.area2);
                    for (int y = std::max(y0, t.minY); y <= std::min(y1, t.maxY); ++y) {
                        int xl, xr;
                        rowSpan(t, y, xl, xr);
                        if (xl > xr) continue;
                        // Step the exact edge values along the span; depth is linear in them.
                        std::int64_t e0 = edgeAt(t, 0, xl, y), e1 = edgeAt(t, 1, xl, y), e2 = edgeAt(t, 2, xl, y);
                        const std::int64_t d0 = t.a[0] * kSubPixelScale, d1 = t.a[1] * kSubPixelScale,
                                           d2 = t.a[2] * kSubPixelScale;
                        std::uint32_t* depthRow = vis.depth.data() + static_cast<std::size_t>(y) * vis.width;
                        std::uint32_t* triRow = vis.triangle.data() + static_cast<std::size_t>(y) * vis.width;
                        for (int x = xl; x <= xr; ++x, e0 += d0, e1 += d1, e2 += d2) {
                            const double z = (static_cast<double>(e0) * inv * t.z[0] +
                                              static_cast<double>(e1) * inv * t.z[1]) +
                                             static_cast<double>(e2) * inv * t.z[2];
                            const std::uint32_t code = toDepthCode(static_cast<float>(z));
                            if (code < depthRow[x] &&  // GL_LESS, after the fragment's discard
                                (!t.alphaTested || !coverage.covered || coverage.covered(coverage.context, index, x, y))) {
                                depthRow[x] = code;
                                triRow[x] = index;
                            }
                        }
                    }
                }
            }
        },
        tbb::simple_partitioner());
}

}  // namespace ohref::raster
