#include "ref/verify/posed_diff.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ohref::ref {

namespace {

// The angle between two vectors in degrees; 0 when either is zero (nothing to compare).
double angleDegrees(glm::dvec3 a, glm::dvec3 b) {
    const double la = glm::length(a), lb = glm::length(b);
    if (!(la > 0.0) || !(lb > 0.0)) return 0.0;
    const double c = std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0);
    return std::acos(c) * 180.0 / 3.14159265358979323846;
}

}  // namespace

PosedDiffReport diffPosedVertices(const PosedVertexFile& test, const PosedVertexFile& reference, const std::string& testPath,
                                  double failMm) {
    if (test.primitives.size() != reference.primitives.size())
        throw InputError(testPath + ": has " + std::to_string(test.primitives.size()) + " primitives, the reference " +
                         std::to_string(reference.primitives.size()));
    PosedDiffReport r;
    r.primitives = test.primitives.size();
    double sumMm = 0.0;
    bool first = true;
    for (std::size_t p = 0; p < test.primitives.size(); ++p) {
        const PosedVertexPrimitive &t = test.primitives[p], &f = reference.primitives[p];
        if (t.node != f.node || t.mesh != f.mesh || t.primitive != f.primitive || t.vertexCount() != f.vertexCount())
            throw InputError(testPath + ": primitive " + std::to_string(p) + " is node " + std::to_string(t.node) + " mesh " +
                             std::to_string(t.mesh) + " primitive " + std::to_string(t.primitive) + " with " +
                             std::to_string(t.vertexCount()) + " vertices; the reference's is node " + std::to_string(f.node) +
                             " mesh " + std::to_string(f.mesh) + " primitive " + std::to_string(f.primitive) + " with " +
                             std::to_string(f.vertexCount()));
        for (std::size_t v = 0; v < t.vertexCount(); ++v) {
            const float* a = &t.vertices[v * kPosedFloatsPerVertex];
            const float* b = &f.vertices[v * kPosedFloatsPerVertex];
            // NaN on either side counts as an infinite error.
            double mm = 1000.0 * glm::length(glm::dvec3(a[0], a[1], a[2]) - glm::dvec3(b[0], b[1], b[2]));
            if (std::isnan(mm)) mm = INFINITY;
            sumMm += mm;
            if (first || mm > r.maxMm) {
                first = false;
                r.maxMm = mm;
                r.worstPrimitive = p;
                r.worstVertex = v;
                r.worstNode = t.node, r.worstMesh = t.mesh, r.worstMeshPrimitive = t.primitive;
            }
            r.maxNormalDegrees = std::max(r.maxNormalDegrees, angleDegrees({a[3], a[4], a[5]}, {b[3], b[4], b[5]}));
            r.maxTangentDegrees = std::max(r.maxTangentDegrees, angleDegrees({a[6], a[7], a[8]}, {b[6], b[7], b[8]}));
            ++r.vertices;
        }
    }
    r.meanMm = r.vertices ? sumMm / static_cast<double>(r.vertices) : 0.0;
    r.pass = r.maxMm <= failMm;
    return r;
}

int runPosedDiff(const DiffOptions& o) {
    const PosedVertexFile test = readPosedVertices(o.test), reference = readPosedVertices(o.reference);
    const double failMm = std::isnan(o.fail) ? 0.0 : o.fail;
    const PosedDiffReport r = diffPosedVertices(test, reference, o.test, failMm);
    std::printf("posed_vertices %s: %zu vertices in %zu primitives, position max %.6g mm mean %.6g mm (worst: primitive %zu "
                "[node %u mesh %u primitive %u] vertex %zu), normal max %.4g deg, tangent max %.4g deg (fail above %g mm)\n",
                r.pass ? "pass" : "FAIL", r.vertices, r.primitives, r.maxMm, r.meanMm, r.worstPrimitive, r.worstNode, r.worstMesh,
                r.worstMeshPrimitive, r.worstVertex, r.maxNormalDegrees, r.maxTangentDegrees, failMm);
    if (!o.jsonOut.empty()) {
        nlohmann::ordered_json j;
        j["test"] = o.test;
        j["reference"] = o.reference;
        j["pass"] = r.pass;
        j["primitives"] = r.primitives;
        j["vertices"] = r.vertices;
        j["positionMaxMm"] = r.maxMm;
        j["positionMeanMm"] = r.meanMm;
        j["worst"] = {{"primitive", r.worstPrimitive}, {"node", r.worstNode}, {"mesh", r.worstMesh},
                      {"meshPrimitive", r.worstMeshPrimitive}, {"vertex", r.worstVertex}};
        j["normalMaxDegrees"] = r.maxNormalDegrees;
        j["tangentMaxDegrees"] = r.maxTangentDegrees;
        j["failMm"] = failMm;
        writeFileAtomic(o.jsonOut, j.dump(2) + "\n");
    }
    return r.pass ? 0 : 1;
}

}  // namespace ohref::ref
