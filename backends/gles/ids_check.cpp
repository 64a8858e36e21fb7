#include "backends/gles/ids_check.h"

#include "raster/rasterizer.h"
#include "ref/verify/embree/visibility_check.h"

#include <cstdio>

namespace ohref::gles {

namespace {

// Some pixel of the 3×3 neighbourhood of (x, y) holds a different ID than (x, y) does.
bool nearBoundary(const std::vector<std::uint32_t>& ids, int width, int height, int x, int y) {
    const std::uint32_t centre = ids[static_cast<std::size_t>(y) * width + x];
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
            if (ids[static_cast<std::size_t>(ny) * width + nx] != centre) return true;
        }
    return false;
}

}  // namespace

bool IdsReport::passes() const { return agreement() >= ref::kVisibilityMinAgreement && disagreeOffEdge == 0; }

std::string IdsReport::summary() const {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%llu covered, %llu agree (%.4f %%), %llu disagree, %llu off an edge",
                  static_cast<unsigned long long>(coveredEither), static_cast<unsigned long long>(agree), 100.0 * agreement(),
                  static_cast<unsigned long long>(disagree), static_cast<unsigned long long>(disagreeOffEdge));
    return buf;
}

IdsReport compareIds(const std::vector<std::uint32_t>& ohrefSources, const std::vector<std::uint32_t>& glesSources,
                     int width, int height) {
    IdsReport r;
    r.pixels = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * width + x;
            const std::uint32_t a = ohrefSources[i], b = glesSources[i];
            if (a == raster::kNoTriangle && b == raster::kNoTriangle) continue;
            ++r.coveredEither;
            if (a == b) {
                ++r.agree;
                continue;
            }
            ++r.disagree;
            if (nearBoundary(ohrefSources, width, height, x, y) || nearBoundary(glesSources, width, height, x, y)) continue;
            ++r.disagreeOffEdge;
            if (r.firstOffEdge.size() < ref::kVisibilityMaxReported) r.firstOffEdge.push_back({x, y, a, b});
        }
    return r;
}

}  // namespace ohref::gles
