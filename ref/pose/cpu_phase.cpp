#include "ref/pose/cpu_phase.h"

#include "raster/check.h"
#include "ref/scene/builtin/builtin_human.h"
#include "ref/io/error.h"
#include "ref/pose/pose_file.h"
#include "ref/scene/lod.h"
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
    selectLod(loaded.scene, job.lod);
    if (job.textures == TextureEncoding::Ktx2) compressSceneTextures(loaded.scene);
    return loaded;
}

JobScenes loadJobScenes(const Job& job) {
    JobScenes out;
    const std::size_t count = jobCharacters(job).size();
    for (std::size_t i = 0; i < count; ++i) {
        LoadResult loaded = loadScene(characterJob(job, i));
        out.characters.push_back(std::move(loaded.scene));
        for (std::string& w : loaded.warnings) out.warnings.push_back(std::move(w));
    }
    return out;
}

void placeCharacter(PoseFrame& pose, const CharacterTransform& transform) {
    if (transform.identity()) return;
    const glm::mat4 m = transform.matrix();
    for (glm::mat4& j : pose.joints) j = m * j;
    for (glm::mat4& w : pose.nodeWorld) w = m * w;
}

PoseFrame characterPose(const Scene& scene, const Job& job, std::size_t c) { return characterPose(scene, job, characterJob(job, c), c); }

PoseFrame characterPose(const Scene& scene, const Job& job, const Job& one, std::size_t c) {
    if (job.characters.empty()) return poseForJob(scene, one);
    try {
        return poseForJob(scene, one);
    } catch (const InputError& e) {
        const std::string message = e.what(), own = job.path + ": /pose";
        const std::string at = job.path + ": " + characterPointer(job, c, "pose");
        if (message.rfind(own, 0) == 0) throw InputError(at + message.substr(own.size()));
        throw InputError(at + ": " + message);
    }
}

CpuPhase runCpuPhase(std::span<const Scene> characters, const Job& job) {
    const std::vector<CharacterDesc> descs = jobCharacters(job);
    OHREF_CHECK(characters.size() == descs.size(), "one scene per character of the job");
    CpuPhase cpu;
    cpu.camera = makeCamera(job.camera, job.width, job.height);
    for (std::size_t c = 0; c < characters.size(); ++c) {
        const Job one = characterJob(job, c);
        PoseFrame pose = characterPose(characters[c], job, one, c);
        placeCharacter(pose, descs[c].transform);
        PosedScene posed = skinScene(characters[c], pose, one.morphOrder);
        for (PosedMesh& m : posed.meshes) m.character = static_cast<int>(c);
        cpu.culledMeshes += cullMeshes(posed, cpu.camera);
        for (PosedMesh& m : posed.meshes) cpu.posed.meshes.push_back(std::move(m));
        cpu.poses.push_back(std::move(pose));
    }
    cpu.pose = cpu.poses.front();
    return cpu;
}

CpuPhase runCpuPhase(const Scene& scene, const Job& job) {
    OHREF_CHECK(job.characters.size() <= 1, "a one-character job");
    return runCpuPhase(std::span<const Scene>(&scene, 1), job);
}

}  // namespace ohref::ref
