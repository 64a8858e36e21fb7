// fuzz/fuzz_gltf.cpp: glTF 2.0 input, the whole path up to posed geometry.
//
// Feeds the bytes as a .glb (when they start with the "glTF" magic) or a .gltf file, written to
// the process's temporary folder, to ref::loadGltf (tinygltf's parse, then ohref's own
// validation, accessors, meshes, skins, morph targets, images and animations), and the scene it
// gives to the CPU phase ref::runCpuPhase(scene, defaultJob()): pose from the first animation,
// skinning, morphing and culling. An InputError is the expected outcome of bad input; any other
// exception, a crash, a sanitizer report, a leak or a hang is a finding.
// Seeds: fuzz/make-corpus.sh (the exported built-in human, ../shared/assets); dictionary:
// fuzz/gltf.dict.
#include "fuzz/fuzz_util.h"
#include "ref/pose/cpu_phase.h"
#include "ref/scene/gltf_loader.h"
#include "ref/scene/job.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ohref;
    const bool glb = fuzz::startsWith(data, size, "glTF");
    const std::string path = fuzz::writeInput(glb ? "input.glb" : "input.gltf", data, size);
    static const ref::Job job = ref::defaultJob();
    fuzz::expectCleanOrInputError([&] {
        const ref::LoadResult loaded = ref::loadGltf(path);
        const ref::CpuPhase cpu = ref::runCpuPhase(loaded.scene, job);
        (void)cpu;
    });
    return 0;
}
