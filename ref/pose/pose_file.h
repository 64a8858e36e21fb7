// ref/pose/pose_file.h: PoseFrame files, so a GPU backend and ohref can share the very same pose.
//
// A pose file is JSON (docs/pose.md):
//   { "timestamp": 1.25,
//     "morphWeights": [52 finite numbers, the FACS order of ref/scene/facs.h],
//     "targetWeights": {"<node>": [one number per morph target of the node's mesh]},  // optional
//     "joints": [16 numbers per palette joint, column-major, skins in order],
//     "nodeWorld": [16 numbers per node, column-major] }   // optional: rest pose when absent
// Numbers are written with the shortest text that reads back to the same float32, so a pose
// written and read again is bit-identical. Reading checks the sizes against the scene and names
// the file and the JSON path of any problem. Also here: the job's pose, from its clips or its file.
#pragma once

#include "ref/io/json_reader.h"
#include "ref/scene/job.h"
#include "ref/pose/pose.h"
#include "ref/scene/scene.h"

#include <string>

namespace ohref::ref {

// targetWeights is written for the nodes whose mesh has targets that carry no FACS weight.
std::string poseToJson(const PoseFrame& pose, const Scene& scene);

// Throws InputError "<path>: <json path>: <problem>".
PoseFrame parsePoseFile(const std::string& jsonText, const std::string& path, const Scene& scene);
PoseFrame loadPoseFile(const std::string& path, const Scene& scene);
// One PoseFrame object `v` at JSON pointer `at` of a document `r` read (a pose stream's line, or
// one character of it: ref/pose/pose_stream.h); the same keys and checks as a pose file.
PoseFrame parsePoseObject(const JsonReader& r, const JsonReader::Json& v, const std::string& at, const Scene& scene);

// The job's pose: the PoseFrame it was handed (`pose.given`, a pose stream's), else its
// PoseFrame file when `pose.file` is set, else its clips at `pose.time`; then the job's explicit
// morph weights (applyJobMorphWeights).
PoseFrame poseForJob(const Scene& scene, const Job& job);

}  // namespace ohref::ref
