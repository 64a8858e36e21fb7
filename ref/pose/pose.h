// ref/pose/pose.h: pose evaluation, the first half of docs/pipeline.md §5.1.
//
// Samples the scene's animations at the job's time (glTF LINEAR, STEP and CUBICSPLINE;
// rotations by slerp, cubic rotations normalised), blends several clips by weight, applies the
// job's explicit FACS weights, and produces the PoseFrame: the skinning palette, the 52 FACS
// weights, and the world matrices of the mesh nodes. Does not skin or cull (ref/pose/skinning.h,
// ref/pose/cull.h).
#pragma once

#include "ref/scene/facs.h"
#include "ref/scene/job.h"
#include "ref/scene/scene.h"

#include <glm/glm.hpp>

#include <array>
#include <vector>

namespace ohref::ref {

// docs/pipeline.md §2: a pose the reference and a GPU backend can share.
struct PoseFrame {
    // The joint palette, world(joint) × inverseBind(joint), for every skin in order: skin 0's
    // joints first, then skin 1's, ... (`paletteOffset` gives where each skin starts).
    std::vector<glm::mat4> joints;
    // The FACS order of ref/scene/facs.h. A job's weights are in [0, 1]; weights sampled from a
    // clip are as sampled (a CUBICSPLINE clip may overshoot), never clamped (docs/pose.md).
    std::array<float, kFacsCount> morphWeights{};
    double timestamp = 0.0;                         // seconds
    // ohref's addition: the world matrix of every node, so that unskinned meshes (and the
    // backdrop) are placed the same way by every consumer of the pose. May be empty in a pose
    // file, meaning the scene's rest pose.
    std::vector<glm::mat4> nodeWorld;
};

// Where skin `s` starts in PoseFrame::joints.
int paletteOffset(const Scene& scene, int skin);
int paletteSize(const Scene& scene);

// World matrices of all nodes from their local matrices (rest pose or animated).
std::vector<glm::mat4> worldMatrices(const Scene& scene, const std::vector<glm::mat4>& local);

// One animated local transform state: TRS per node and the FACS weights.
struct NodeTrs {
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};
};

// Samples one glTF sampler at time t (clamped to its key range), writing `components` floats.
// Rotations (`isRotation`) are slerped (LINEAR, from normalised keys) and every rotation sample is
// normalised, whichever interpolation or branch produced it; other outputs are not clamped.
void sampleAnimation(const AnimationSampler& sampler, float t, bool isRotation, float* out);

// Evaluates the job's pose on the scene: clips at pose.time blended by weight, then the explicit
// morph weights. Throws InputError for an unknown clip name (naming the job and the clip).
PoseFrame evaluatePose(const Scene& scene, const PoseDesc& pose, const std::string& jobPath);

// The pose of given node locals and FACS weights (what evaluatePose ends with).
PoseFrame poseFromLocals(const Scene& scene, const std::vector<NodeTrs>& locals,
                         const std::array<float, kFacsCount>& morphWeights, double timestamp);

}  // namespace ohref::ref
