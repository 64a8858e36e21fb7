#include "ref/scene/tangents.h"

#include <cmath>

namespace ohref::ref {

namespace {

// Any unit vector perpendicular to n: X (or Y when n is close to X) with its n part removed.
glm::vec3 anyPerpendicular(const glm::vec3& n) {
    const glm::vec3 axis = std::fabs(n.x) > 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    return glm::normalize(axis - n * glm::dot(n, axis));
}

}  // namespace

std::vector<glm::vec4> generateTangents(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                                        const std::vector<glm::vec2>& uv, const std::vector<std::uint32_t>& indices) {
    std::vector<glm::vec3> tan(positions.size(), glm::vec3(0.0f));
    std::vector<glm::vec3> bitan(positions.size(), glm::vec3(0.0f));

    // Accumulate each triangle's UV-derivative frame (Lengyel 2001) on its three vertices.
    for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
        const std::uint32_t a = indices[i], b = indices[i + 1], c = indices[i + 2];
        const glm::vec3 e1 = positions[b] - positions[a];
        const glm::vec3 e2 = positions[c] - positions[a];
        // t = 1 - v, so dt = -dv.
        const float s1 = uv[b].x - uv[a].x, t1 = -(uv[b].y - uv[a].y);
        const float s2 = uv[c].x - uv[a].x, t2 = -(uv[c].y - uv[a].y);
        const float r = (s1 * t2) - (s2 * t1);
        if (r == 0.0f || !std::isfinite(r)) continue;
        const glm::vec3 t = ((e1 * t2) - (e2 * t1)) / r;
        const glm::vec3 bt = ((e2 * s1) - (e1 * s2)) / r;
        for (std::uint32_t v : {a, b, c}) {
            tan[v] += t;
            bitan[v] += bt;
        }
    }

    // Gram-Schmidt against the normal, handedness from the accumulated bitangent.
    std::vector<glm::vec4> out(positions.size());
    for (std::size_t v = 0; v < positions.size(); ++v) {
        const glm::vec3& n = normals[v];
        const glm::vec3 t = tan[v] - n * glm::dot(n, tan[v]);
        const float len = glm::length(t);
        if (!(len > 1e-12f) || !std::isfinite(len)) {
            out[v] = glm::vec4(anyPerpendicular(n), 1.0f);
            continue;
        }
        const glm::vec3 unit = t / len;
        const float w = glm::dot(glm::cross(n, unit), bitan[v]) < 0.0f ? -1.0f : 1.0f;
        out[v] = glm::vec4(unit, w);
    }
    return out;
}

}  // namespace ohref::ref
