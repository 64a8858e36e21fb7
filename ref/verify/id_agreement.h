// ref/verify/id_agreement.h: how well two triangle-ID images of one frame agree.
//
// Two answers to "which source triangle covers this pixel centre", width × height, row 0 at the
// top, raster::kNoTriangle for none: the rasterizer's (rasterSources), Embree's camera rays
// (ref/verify/embree/visibility_check.h) or the GLES backend's flat IDs (backends/gles/ids_check.h).
// Of the pixels either image covers, the share holding the same ID must be at least 99.9 % and
// no disagreement may lie off an edge. What counts as "on an edge" is each check's own rule
// (within one pixel of a triangle's projected edge; an ID boundary in the 3×3 neighbourhood), so
// the row count below takes it as a function. No Embree here.
#pragma once

#include "ref/frame/frame.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ohref::ref {

inline constexpr double kVisibilityMinAgreement = 0.999;  // of the pixels either image covers
inline constexpr std::size_t kVisibilityMaxReported = 10;  // disagreements off an edge listed

// The counts of one comparison. Mismatch is the caller's record of a pixel, an aggregate
// {x, y, first ID, second ID} (ref::VisibilityMismatch, gles::IdsMismatch).
template <class Mismatch>
struct IdAgreement {
    std::uint64_t pixels = 0;           // width × height
    std::uint64_t coveredEither = 0;    // covered in either image
    std::uint64_t agree = 0;            // of those, the same source triangle
    std::uint64_t disagree = 0;         // coveredEither − agree
    std::uint64_t disagreeOffEdge = 0;  // of those, not on an edge
    std::vector<Mismatch> firstOffEdge;  // up to kVisibilityMaxReported, in row order

    double agreement() const { return coveredEither ? static_cast<double>(agree) / static_cast<double>(coveredEither) : 1.0; }
    bool passes() const { return agreement() >= kVisibilityMinAgreement && disagreeOffEdge == 0; }

    // Adds the counts of later rows (so that rows counted in parallel sum in row order).
    void add(const IdAgreement& later) {
        pixels += later.pixels;
        coveredEither += later.coveredEither;
        agree += later.agree;
        disagree += later.disagree;
        disagreeOffEdge += later.disagreeOffEdge;
        for (const Mismatch& m : later.firstOffEdge)
            if (firstOffEdge.size() < kVisibilityMaxReported) firstOffEdge.push_back(m);
    }
};

// Counts row y of two ID images (`first` and `second` point at that row, `width` IDs each) into
// `row`; onEdge(x, firstId, secondId) says whether a disagreeing pixel lies on an edge.
template <class Mismatch, class OnEdge>
void countIdAgreementRow(const std::uint32_t* first, const std::uint32_t* second, int width, int y, OnEdge&& onEdge,
                         IdAgreement<Mismatch>& row) {
    row.pixels += static_cast<std::uint64_t>(width);
    for (int x = 0; x < width; ++x) {
        const std::uint32_t a = first[x], b = second[x];
        if (a == raster::kNoTriangle && b == raster::kNoTriangle) continue;
        ++row.coveredEither;
        if (a == b) {
            ++row.agree;
            continue;
        }
        ++row.disagree;
        if (onEdge(x, a, b)) continue;
        ++row.disagreeOffEdge;
        if (row.firstOffEdge.size() < kVisibilityMaxReported) row.firstOffEdge.push_back(Mismatch{x, y, a, b});
    }
}

// The rasterizer's answer: the source triangle of each pixel's winner in the frame's
// visibility buffer (row-major, row 0 at the top), raster::kNoTriangle where none.
std::vector<std::uint32_t> rasterSources(const Frame& frame);

}  // namespace ohref::ref
