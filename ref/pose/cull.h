// ref/pose/cull.h: frustum culling, the second half of docs/pipeline.md §5.1, and the job's camera.
//
// Each mesh's world AABB of its skinned, morphed vertices is tested against the 6 planes of the
// camera frustum (OpenGL clip space, z in [-1, 1]); a box entirely outside one plane is culled
// and every later pass skips it, the shadow pass included. Conservative like the engine's test:
// a box that straddles two planes outside a frustum corner is kept.
#pragma once

#include "ref/scene/job.h"
#include "ref/pose/skinning.h"

#include <glm/glm.hpp>

#include <array>

namespace ohref::ref {

// The job's camera as matrices (right-handed, GL clip space).
struct Camera {
    glm::mat4 view{1.0f};
    glm::mat4 projection{1.0f};
    glm::mat4 viewProjection() const { return projection * view; }
};

Camera makeCamera(const CameraDesc& desc, int width, int height);

// Frustum planes (a, b, c, d) with a·x + b·y + c·z + d >= 0 inside, from a view-projection
// matrix (Gribb & Hartmann 2001, "Fast Extraction of Viewing Frustum Planes"). Order: left,
// right, bottom, top, near, far.
std::array<glm::vec4, 6> frustumPlanes(const glm::mat4& viewProjection);

// True when the box lies entirely outside one of the planes.
bool outsideFrustum(const Aabb& box, const std::array<glm::vec4, 6>& planes);

// Marks the culled meshes of `posed`; returns how many were culled. The meshes of one LOD group
// (PosedMesh::lodGroup, per character) are tested as the union of their boxes and culled together.
int cullMeshes(PosedScene& posed, const Camera& camera);

}  // namespace ohref::ref
