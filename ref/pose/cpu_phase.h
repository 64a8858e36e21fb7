// ref/pose/cpu_phase.h: loading a job's scenes and docs/pipeline.md §5.1–5.2 as one call.
//
// `loadScene` turns a job's `scene` (a glTF path or builtin:human) into a Scene and its loader
// warnings; `loadJobScenes` loads every character of the job (docs/job.md `characters`), each
// at its level of detail (ref/scene/lod.h). `runCpuPhase` runs the CPU phase character by
// character, in the job's order: it evaluates the character's pose (or reads it from its
// PoseFrame file), places it by its transform (the pose's joint palette and node world matrices
// are premultiplied by T·R·S; the identity leaves them untouched), skins and morphs every mesh,
// and culls against the job's camera. The characters' posed meshes are then concatenated in
// character order: the input of every later pass (the shadow pass skips culled meshes too).
// Does no rasterization.
#pragma once

#include "ref/pose/cull.h"
#include "ref/scene/gltf_loader.h"
#include "ref/scene/job.h"
#include "ref/pose/pose.h"
#include "ref/scene/scene.h"
#include "ref/pose/skinning.h"

#include <span>
#include <string>
#include <vector>

namespace ohref::ref {

// builtin:human or a .gltf/.glb file (ref/scene/gltf_loader.h). Throws InputError.
LoadResult loadScene(const std::string& sceneSpec, const GltfLoadOptions& options = {});
// The job's scene, loaded as the job says (`skinning.normalizeWeights`, `lod`, `textures`,
// docs/job.md). For the one-character form; a multi-character job's characters are loadJobScenes'.
LoadResult loadScene(const Job& job);
GltfLoadOptions loadOptionsFor(const Job& job);

// Every character's scene, in the job's order, and the loaders' warnings.
struct JobScenes {
    std::vector<Scene> characters;
    std::vector<std::string> warnings;
};
JobScenes loadJobScenes(const Job& job);

struct CpuPhase {
    PoseFrame pose;                // the first character's pose (the only one of a one-character job)
    std::vector<PoseFrame> poses;  // every character's pose, placed by its transform, in order
    PosedScene posed;              // every character's meshes, character by character (PosedMesh::character)
    Camera camera;
    int culledMeshes = 0;
};

// `characters` holds one scene per character of the job (jobCharacters), in order.
CpuPhase runCpuPhase(std::span<const Scene> characters, const Job& job);
// A one-character job.
CpuPhase runCpuPhase(const Scene& scene, const Job& job);

// Character `c`'s pose before its transform places it (poseForJob on characterJob(job, c): a
// `given` pose first, then a pose file, then the clips); in a job of several characters a pose
// error names the character ("job.json: /characters/1/pose/clips/0/name: ..."). `one` is
// characterJob(job, c).
PoseFrame characterPose(const Scene& scene, const Job& job, std::size_t c);
PoseFrame characterPose(const Scene& scene, const Job& job, const Job& one, std::size_t c);

// Premultiplies the pose's palette and node world matrices by `transform` (nothing for the identity).
void placeCharacter(PoseFrame& pose, const CharacterTransform& transform);

}  // namespace ohref::ref
