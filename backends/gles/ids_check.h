// backends/gles/ids_check.h: rasterization agreement between ohref and the GLES backend.
//
// Both sides render the job's triangles unlit with flat IDs: ohref its visibility buffer
// (ref::renderFrame, mapped from rasterized setups to source triangles by ref::rasterSources),
// the backend `--mode ids` (source numbers drawBase[d] + t from a flat varying). Of the pixels
// either side covers, the share with the same source triangle must be at least 99.9 %
// (ref::kVisibilityMinAgreement), and every disagreement must lie on an edge: a pixel is on an
// edge when some pixel of its 3×3 neighbourhood holds a different ID than it in either image
// (an ID boundary: a triangle edge or a silhouette). The fill rule (top-left in ohref's image
// orientation, the GPU's in its own), sub-pixel snapping and depth ties between surfaces that
// interpenetrate only move such pixels. The counting is ref/verify/id_agreement.h's.
#pragma once

#include "ref/verify/id_agreement.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ohref::gles {

struct IdsMismatch {
    int x = 0, y = 0;  // image orientation, row 0 at the top
    std::uint32_t ohref = 0, gles = 0;
};

// The counts (first: ohref, second: the backend), up to ref::kVisibilityMaxReported pixels off an edge.
struct IdsReport : ref::IdAgreement<IdsMismatch> {
    std::string summary() const;  // one line
};

// ohrefSources and glesSources: width × height source IDs, row 0 at the top, kNoTriangle = none.
IdsReport compareIds(const std::vector<std::uint32_t>& ohrefSources, const std::vector<std::uint32_t>& glesSources,
                     int width, int height);

}  // namespace ohref::gles
