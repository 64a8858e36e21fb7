// ref/pose/cpu_phase.h: loading a job's scene and docs/pipeline.md §5.1–5.2 as one call.
//
// `loadScene` turns a job's `scene` (a glTF path or builtin:human) into a Scene and its loader
// warnings. `runCpuPhase` evaluates the pose (or reads it from the job's PoseFrame file), skins
// and morphs every mesh, and culls against the job's camera: the input of every later pass
// (the shadow pass skips culled meshes too). Does no rasterization.
#pragma once

#include "ref/pose/cull.h"
#include "ref/scene/gltf_loader.h"
#include "ref/scene/job.h"
#include "ref/pose/pose.h"
#include "ref/scene/scene.h"
#include "ref/pose/skinning.h"

#include <string>

namespace ohref::ref {

// builtin:human or a .gltf/.glb file (ref/scene/gltf_loader.h). Throws InputError.
LoadResult loadScene(const std::string& sceneSpec, const GltfLoadOptions& options = {});
// The job's scene, loaded as the job says (`skinning.normalizeWeights`, docs/job.md).
LoadResult loadScene(const Job& job);
GltfLoadOptions loadOptionsFor(const Job& job);

struct CpuPhase {
    PoseFrame pose;
    PosedScene posed;
    Camera camera;
    int culledMeshes = 0;
};

CpuPhase runCpuPhase(const Scene& scene, const Job& job);

}  // namespace ohref::ref
