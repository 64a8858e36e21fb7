#include "backends/gles/ids_check.h"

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
    for (int y = 0; y < height; ++y) {
        const std::size_t start = static_cast<std::size_t>(y) * width;
        ref::countIdAgreementRow(ohrefSources.data() + start, glesSources.data() + start, width, y,
                                 [&](int x, std::uint32_t, std::uint32_t) {
                                     return nearBoundary(ohrefSources, width, height, x, y) ||
                                            nearBoundary(glesSources, width, height, x, y);
                                 },
                                 r);
    }
    return r;
}

}  // namespace ohref::gles
