// ref/verify/posed_diff.h: `ohref diff` of two posed vertex files (ref/pose/posed_vertices.h; docs/diff.md).
//
// A backend's skinning is judged by its transform-feedback buffer against ohref's: per vertex the
// distance between the positions (reported in millimetres; the scene is in metres) and the angles
// between the normals and between the tangents' xyz (degrees; a zero vector on either side is not
// compared). The files must describe the same primitives (node, mesh, primitive index, vertex
// count, in order), else it is an InputError naming the first that differs. The comparison passes
// when the largest position error is at most `failMm`.
#pragma once

#include "ref/verify/diff.h"
#include "ref/pose/posed_vertices.h"

#include <cstddef>
#include <string>

namespace ohref::ref {

struct PosedDiffReport {
    std::size_t primitives = 0, vertices = 0;
    double maxMm = 0.0, meanMm = 0.0;
    std::size_t worstPrimitive = 0, worstVertex = 0;  // the vertex with the largest position error
    std::uint32_t worstNode = 0, worstMesh = 0, worstMeshPrimitive = 0;
    double maxNormalDegrees = 0.0, maxTangentDegrees = 0.0;
    bool pass = false;
};

PosedDiffReport diffPosedVertices(const PosedVertexFile& test, const PosedVertexFile& reference, const std::string& testPath,
                                  double failMm);

// diffPosedVertices of options.test and options.reference with options.fail in millimetres (NaN:
// 0, exact), the summary on stdout and options.jsonOut; 0 when it passes, 1 when not.
int runPosedDiff(const DiffOptions& options);

}  // namespace ohref::ref
