// ref/app/options.h: what the `ohref` commands that render share (docs/cli.md): the render
// options and their common flags, the JOB argument, the scene load that prints its warnings,
// the worker-thread arena, the output-folder check, the job's IBL and the --stats lines.
#pragma once

#include "ref/frame/frame.h"
#include "ref/pose/cpu_phase.h"
#include "ref/scene/environment.h"
#include "ref/scene/job.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace ohref::ref {

struct RenderOptions {
    std::string job;
    std::string exrOut;
    std::string pngOut;
    int threads = 0;  // 0: all cores
    int width = 0, height = 0;  // 0: the job's
    bool stats = false;
    bool quiet = false;
    std::vector<std::string> aovs;  // empty: all
    std::string passesSheet;
    std::string quality;  // "": the job's
    int supersample = 0;  // 0: the job's
    std::string profile;  // --profile NAME|FILE; "": the job's (docs/profiles.md)
    std::string from, inputsFile;          // render --from PASS --inputs FILE
    std::vector<std::string> inputSpecs;   // --input BUFFER=FILE[:LAYER]
    std::string maxMemory;                 // --max-memory; "": three quarters of the machine's RAM
    std::string frames;                    // --frames A:B[:STEP]: a sequence
    double fps = 24.0;
    bool resume = false;
    std::string poses;                     // --poses FILE: a pose stream (ref/pose/pose_stream.h) drives the sequence
    bool posesHoldLast = false;            // --poses-hold-last
    std::string shard;                     // --shard I/N or auto (sequences)
    int shardCount = 0;
};

// The options every rendering command takes: the JOB argument, --threads, --width, --height,
// --quality, --supersample and --profile, bound to `o`.
void addRenderOptions(CLI::App& cmd, RenderOptions& o);

// A JOB argument: a job file, nothing (the default job), or (for `info`) a scene file.
Job jobFromArgument(const std::string& arg, bool sceneAllowed);

// The job of `o.job` with the overrides of --width, --height, --supersample, --quality and
// --profile; the job's implementation profile (ref/frame/profile.h) is then applied to the process,
// before anything of the frame (the IBL maps included) is computed.
Job jobWithSize(const RenderOptions& o);

// The job's scenes, one per character (loadJobScenes), after checkJobFiles (ref/scene/job.h): a
// scene, environment or pose file that is not a regular file within its limit is refused naming
// the job and the field. Warnings are printed as "ohref: warning: ..." on stderr unless `quiet`.
JobScenes loadJobScene(const Job& job, bool quiet);
// The job's environment; a refusal names the job and /environment
// ("job.json: /environment: env.hdr: 100000x100000 texels, above the limit ...").
EnvironmentImage loadJobEnvironment(const Job& job);

// Runs `f` with at most `threads` worker threads (0: as many as the machine has).
// Also sizes OpenEXR's compression threads: EXR line blocks are compressed independently, so
// the file's bytes do not depend on it (tested by the determinism tests of ref/output).
void withThreads(int threads, const std::function<void()>& f);

// A file a command writes (or reads), for the checks before any work: the option that names
// it ("-o", "--png", "--png (frame 12)") and its path.
struct FileOption {
    std::string option;
    std::string path;  // "": not given, skipped
};

// Before any work (docs/cli.md "Outputs"): each output can be written (ref/io/atomic_file.h
// probeOutput: a regular file or a new one, in a folder where its temporary can be created),
// and checkDistinctOutputs.
void checkOutputs(const std::vector<FileOption>& outputs, const std::vector<FileOption>& inputs = {});

// No two outputs are one file, and no output is one of the inputs: paths compared as they
// resolve (symbolic links followed, the device and inode of existing files, the weakly
// canonical path of new ones). Throws InputError naming both options.
void checkDistinctOutputs(const std::vector<FileOption>& outputs, const std::vector<FileOption>& inputs = {});

// The job's environment and its image-based light (cached: ref/frame/ibl_cache.h).
std::shared_ptr<const shading::IblMaps> loadIbl(const Job& job);

// --stats: each pass's wall time and the frame's, on stderr.
void printStats(const Frame& frame);

}  // namespace ohref::ref
