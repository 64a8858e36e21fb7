#include "ref/pose/cpu_phase.h"

#include "ref/scene/builtin/builtin_human.h"
#include "ref/io/error.h"
#include "ref/pose/pose_file.h"
#include "ref/scene/texture_file.h"

namespace ohref::ref {

LoadResult loadScene(const std::string& sceneSpec, const GltfLoadOptions& options) {
    if (sceneSpec == "builtin:human") return LoadResult{builtinHuman(), {}};
    if (sceneSpec.rfind("builtin:", 0) == 0) throw InputError(sceneSpec + ": unknown built-in scene (expected builtin:human)");
    return loadGltf(sceneSpec, options);
}

GltfLoadOptions loadOptionsFor(const Job& job) { return GltfLoadOptions{job.skinning.normalizeWeights}; }

LoadResult loadScene(const Job& job) {
    LoadResult loaded = loadScene(job.scene, loadOptionsFor(job));
    if (job.textures == TextureEncoding::Ktx2) compressSceneTextures(loaded.scene);
    return loaded;
}

CpuPhase runCpuPhase(const Scene& scene, const Job& job) {
    CpuPhase cpu;
    cpu.pose = poseForJob(scene, job);
    cpu.posed = skinScene(scene, cpu.pose, job.morphOrder);
    cpu.camera = makeCamera(job.camera, job.width, job.height);
    cpu.culledMeshes = cullMeshes(cpu.posed, cpu.camera);
    return cpu;
}

}  // namespace ohref::ref
