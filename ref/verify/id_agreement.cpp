#include "ref/verify/id_agreement.h"

namespace ohref::ref {

std::vector<std::uint32_t> rasterSources(const Frame& frame) {
    const raster::VisibilityBuffer& vis = frame.buffers.visibility;
    std::vector<std::uint32_t> sources(vis.triangle.size());
    for (std::size_t i = 0; i < sources.size(); ++i)
        sources[i] = vis.triangle[i] == raster::kNoTriangle ? raster::kNoTriangle : frame.buffers.draws.triangles[vis.triangle[i]].source;
    return sources;
}

}  // namespace ohref::ref
