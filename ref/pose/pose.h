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
    // ohref's addition, glTF's weight of every morph target: per node, one weight per target of
    // its mesh (empty for a node without morph targets). A target that carries a FACS weight
    // (Mesh::targetFacs) holds that weight here too; the FACS weight is the one applied. The
    // others (no FACS name, or a second target for one FACS weight) are applied with these.
    std::vector<std::vector<float>> targetWeights;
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

// One animated local transform state: TRS per node.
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

// The pose of given node locals, FACS weights and target weights (what evaluatePose ends with).
// `targetWeights` may be empty (every node's rest weights); the FACS carriers' entries are set
// from `morphWeights`.
PoseFrame poseFromLocals(const Scene& scene, const std::vector<NodeTrs>& locals,
                         const std::array<float, kFacsCount>& morphWeights, double timestamp,
                         std::vector<std::vector<float>> targetWeights = {});

// A node's rest morph weights (glTF: node.weights, else mesh.weights, else zeros), one per target
// of its mesh; empty for a node without morph targets.
std::vector<float> restTargetWeights(const Scene& scene, int node);

// Sets the entries of FACS carriers in pose.targetWeights from pose.morphWeights, giving nodes
// without entries their rest weights first.
void syncTargetWeights(const Scene& scene, PoseFrame& pose);

// Applies a job's explicit morph weights (clamped to [0, 1]) to `pose`: FACS names to
// morphWeights, other names to the targets of that name that carry no FACS weight. Throws
// InputError for a name no such target has, listing the scene's own target names.
void applyJobMorphWeights(const Scene& scene, const std::vector<MorphWeightDesc>& weights, const std::string& jobPath,
                          PoseFrame& pose);

}  // namespace ohref::ref
