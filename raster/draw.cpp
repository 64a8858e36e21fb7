#include "raster/draw.h"
#include "raster/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>

namespace ohref::raster {

namespace {

constexpr std::uint32_t kTriangleChunk = 4096;

}  // namespace

std::uint32_t AssembledDraws::drawOf(std::uint32_t source) const {
    return static_cast<std::uint32_t>(std::upper_bound(drawBase.begin(), drawBase.end(), source) - drawBase.begin()) - 1;
}

glm::vec4 transformToClip(const glm::mat4& m, const glm::vec3& p) { return ((m[0] * p.x + m[1] * p.y) + m[2] * p.z) + m[3]; }

AssembledDraws assembleDraws(std::span<const DrawCall> draws, const glm::mat4& viewProjection, int width, int height) {
    AssembledDraws out;
    std::uint32_t total = 0;
    for (const DrawCall& d : draws) {
        out.drawBase.push_back(total);
        total += static_cast<std::uint32_t>(d.indices.size() / 3);
    }
    out.drawBase.push_back(total);

    // Vertices to clip space, per draw.
    std::vector<std::vector<glm::vec4>> clip(draws.size());
    for (std::size_t d = 0; d < draws.size(); ++d) {
        clip[d].resize(draws[d].positions.size());
        ohref::parallelFor(
            tbb::blocked_range<std::size_t>(0, clip[d].size(), 4096),
            [&](const tbb::blocked_range<std::size_t>& r) {
                for (std::size_t v = r.begin(); v != r.end(); ++v) clip[d][v] = transformToClip(viewProjection, draws[d].positions[v]);
            },
            tbb::simple_partitioner());
    }

    // Clip and set up fixed chunks of source triangles; concatenate in chunk order.
    const std::uint32_t chunks = (total + kTriangleChunk - 1) / kTriangleChunk;
    std::vector<std::vector<TriangleSetup>> parts(chunks);
    ohref::parallelFor(
        tbb::blocked_range<std::uint32_t>(0, chunks, 1),
        [&](const tbb::blocked_range<std::uint32_t>& r) {
            for (std::uint32_t chunk = r.begin(); chunk != r.end(); ++chunk) {
                const std::uint32_t begin = chunk * kTriangleChunk, end = std::min(total, begin + kTriangleChunk);
                std::vector<TriangleSetup>& part = parts[chunk];
                part.reserve(end - begin);
                std::uint32_t d = out.drawOf(begin);
                for (std::uint32_t s = begin; s < end; ++s) {
                    while (s >= out.drawBase[d + 1]) ++d;  // next draw (skipping empty ones)
                    const std::uint32_t t = s - out.drawBase[d];
                    const std::span<const std::uint32_t> idx = draws[d].indices;
                    const std::size_t first = part.size();
                    assembleTriangle(clip[d][idx[3 * t]], clip[d][idx[3 * t + 1]], clip[d][idx[3 * t + 2]], s, width, height,
                                     draws[d].cull, part);
                    for (std::size_t i = first; i < part.size(); ++i) {
                        part[i].alphaTested = draws[d].alphaTested;
                        part[i].draw = d;
                    }
                }
            }
        },
        tbb::simple_partitioner());
    std::size_t count = 0;
    for (const auto& p : parts) count += p.size();
    out.triangles.reserve(count);
    for (const auto& p : parts) out.triangles.insert(out.triangles.end(), p.begin(), p.end());
    return out;
}

}  // namespace ohref::raster
