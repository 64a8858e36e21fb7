// fuzz/fuzz_pose.cpp: PoseFrame files (ref/pose/pose_file.h, docs/pose.md).
//
// Feeds the bytes as PoseFrame JSON to ref::parsePoseFile against the built-in human scene
// (ref::builtinHuman(), built once per process), which checks the sizes of morphWeights, joints
// and nodeWorld against the scene. When it parses, the pose is written with ref::poseToJson and
// parsed again: the text must come back the same (pose files are bit-exact by design). An
// InputError on the first parse is the expected outcome of bad input; anything else (an
// InputError on the round trip, another exception, a crash, a sanitizer report, a leak or a
// hang) is a finding. Seeds: `ohref pose` outputs (fuzz/make-corpus.sh).
#include "fuzz/fuzz_util.h"
#include "ref/scene/builtin/builtin_human.h"
#include "ref/pose/pose_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace ohref;
    static const ref::Scene scene = ref::builtinHuman();
    static const std::string kPath = "fuzz-pose.json";
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::string first;
    try {
        first = ref::poseToJson(ref::parsePoseFile(text, kPath, scene), scene);
    } catch (const InputError&) {
        return 0;
    }
    std::string second;
    try {
        second = ref::poseToJson(ref::parsePoseFile(first, kPath, scene), scene);
    } catch (const InputError& e) {
        fuzz::fail(std::string("poseToJson wrote a pose that parsePoseFile refuses: ") + e.what());
    }
    if (first != second) fuzz::fail("the pose changed in a round trip");
    return 0;
}
