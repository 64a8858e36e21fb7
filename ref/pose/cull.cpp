#include "ref/pose/cull.h"

#include <glm/gtc/matrix_transform.hpp>

namespace ohref::ref {

Camera makeCamera(const CameraDesc& desc, int width, int height) {
    Camera cam;
    cam.view = glm::lookAt(desc.position, desc.target, desc.up);
    // glm's default: right-handed, clip z in [-1, 1] as OpenGL (docs/pipeline.md §1).
    cam.projection = glm::perspective(glm::radians(desc.fovYDegrees),
                                      static_cast<float>(width) / static_cast<float>(height), desc.near, desc.far);
    return cam;
}

std::array<glm::vec4, 6> frustumPlanes(const glm::mat4& m) {
    // Gribb & Hartmann 2001: with rᵢ the rows of the view-projection matrix, -w <= x <= w gives
    // r₃ + r₀ >= 0 and r₃ - r₀ >= 0, and likewise for y and z (GL's z in [-w, w]).
    const auto row = [&](int i) { return glm::vec4(m[0][i], m[1][i], m[2][i], m[3][i]); };
    const glm::vec4 r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
    return {r3 + r0, r3 - r0, r3 + r1, r3 - r1, r3 + r2, r3 - r2};
}

bool outsideFrustum(const Aabb& box, const std::array<glm::vec4, 6>& planes) {
    if (box.empty()) return true;
    for (const glm::vec4& pl : planes) {
        // The box corner farthest along the plane's normal; if even it is behind, all are.
        const glm::vec3 far(pl.x >= 0.0f ? box.max.x : box.min.x, pl.y >= 0.0f ? box.max.y : box.min.y,
                            pl.z >= 0.0f ? box.max.z : box.min.z);
        if (pl.x * far.x + pl.y * far.y + pl.z * far.z + pl.w < 0.0f) return true;
    }
    return false;
}

int cullMeshes(PosedScene& posed, const Camera& camera) {
    const std::array<glm::vec4, 6> planes = frustumPlanes(camera.viewProjection());
    int culled = 0;
    for (PosedMesh& mesh : posed.meshes) {
        if (mesh.lodGroup >= 0) {
            // An LOD group is tested as one box: the union of its drawn level's meshes.
            Aabb group;
            for (const PosedMesh& other : posed.meshes)
                if (other.character == mesh.character && other.lodGroup == mesh.lodGroup) group.extend(other.worldBounds);
            mesh.culled = outsideFrustum(group, planes);
        } else {
            mesh.culled = outsideFrustum(mesh.worldBounds, planes);
        }
        culled += mesh.culled ? 1 : 0;
    }
    return culled;
}

}  // namespace ohref::ref
