#include "ref/app/options.h"

#include "ref/frame/ibl_cache.h"
#include "ref/frame/profile.h"
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/scene/environment.h"

#include <CLI/CLI.hpp>
#include <OpenEXR/ImfThreading.h>
#include <tbb/task_arena.h>

#include <cstdio>
#include <filesystem>
#include <map>

namespace ohref::ref {

namespace {

bool isSceneFile(const std::string& path) {
    const std::string ext = std::filesystem::path(path).extension().string();
    return ext == ".gltf" || ext == ".glb" || path.rfind("builtin:human", 0) == 0;
}

}  // namespace

void addRenderOptions(CLI::App& cmd, RenderOptions& o) {
    cmd.add_option("job", o.job, "Job file (default: the built-in default job)");
    cmd.add_option("--threads", o.threads, "Worker threads (default: all cores); the output is the same for any")
        ->check(CLI::Range(1, 1024));
    cmd.add_option("--width", o.width, "Canvas width, overriding the job's")->check(CLI::Range(1, 16384));
    cmd.add_option("--height", o.height, "Canvas height, overriding the job's")->check(CLI::Range(1, 16384));
    cmd.add_option("--quality", o.quality, "Quality preset, overriding the job's")->check(CLI::IsMember({"high", "medium", "low"}));
    cmd.add_option("--supersample", o.supersample, "K: forward pass and SSS at K x the size per axis, box-filtered down (1-8)")
        ->check(CLI::Range(1, 8));
    cmd.add_option("--profile", o.profile,
                   "Render as this implementation does: a built-in profile (reference, llvmpipe, swiftshader) or a profile file");
}

Job jobFromArgument(const std::string& arg, bool sceneAllowed) {
    if (arg.empty() || arg == "builtin:default") return defaultJob();
    if (sceneAllowed && isSceneFile(arg)) {
        Job job = defaultJob();
        job.scene = arg;
        return job;
    }
    return loadJob(arg);
}

Job jobWithSize(const RenderOptions& o) {
    Job job = jobFromArgument(o.job, false);
    if (o.width > 0) job.width = o.width;
    if (o.height > 0) job.height = o.height;
    if (o.supersample > 0) job.supersample = o.supersample;
    if (!o.quality.empty()) job.quality = o.quality == "high" ? Quality::High : o.quality == "medium" ? Quality::Medium : Quality::Low;
    applyProfile(commandProfile(job, o.profile));
    return job;
}

JobScenes loadJobScene(const Job& job, bool quiet) {
    checkJobFiles(job);
    JobScenes loaded = loadJobScenes(job);
    if (!quiet)
        for (const std::string& w : loaded.warnings) std::fprintf(stderr, "ohref: warning: %s\n", w.c_str());
    return loaded;
}

EnvironmentImage loadJobEnvironment(const Job& job) {
    try {
        return loadEnvironment(job.environment);
    } catch (const InputError& e) {
        if (job.path.empty() || job.environment.rfind("builtin:", 0) == 0) throw;
        throw InputError(job.path + ": /environment: " + e.what());
    }
}

void withThreads(int threads, const std::function<void()>& f) {
    const int n = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
    Imf::setGlobalThreadCount(n > 1 ? n : 0);
    if (threads <= 0) return f();
    tbb::task_arena(threads).execute(f);
}

void checkOutputs(const std::vector<FileOption>& outputs, const std::vector<FileOption>& inputs) {
    for (const FileOption& o : outputs)
        if (!o.path.empty()) probeOutput(o.path);
    checkDistinctOutputs(outputs, inputs);
}

void checkDistinctOutputs(const std::vector<FileOption>& outputs, const std::vector<FileOption>& inputs) {
    std::map<std::string, const FileOption*> inputIds, outputIds;
    for (const FileOption& i : inputs) {
        if (i.path.empty()) continue;
        try {
            inputIds.emplace(outputIdentity(i.path), &i);
        } catch (const InputError&) {
            // not a regular file (a FIFO, say): no output can be it, and reading it is its own check
        }
    }
    const auto describe = [](const FileOption& f) { return f.option + " " + f.path; };
    for (const FileOption& o : outputs) {
        if (o.path.empty()) continue;
        const std::string id = outputIdentity(o.path);
        if (const auto in = inputIds.find(id); in != inputIds.end())
            throw InputError(describe(o) + ": is the same file as the input " + describe(*in->second) +
                             "; an output may not replace an input");
        const auto [it, added] = outputIds.emplace(id, &o);
        if (!added)
            throw InputError(describe(*it->second) + " and " + describe(o) +
                             " are the same file; each output needs a file of its own");
    }
}

std::shared_ptr<const shading::IblMaps> loadIbl(const Job& job) {
    checkJobFiles(job);
    const EnvironmentImage env = loadJobEnvironment(job);
    return iblForEnvironment(job.environment, env).maps;
}

void printStats(const Frame& frame) {
    double total = 0.0;
    for (const PassTiming& t : frame.timings) {
        std::fprintf(stderr, "  %-10s %8.2f ms\n", t.pass.c_str(), t.ms);
        total += t.ms;
    }
    std::fprintf(stderr, "  %-10s %8.2f ms\n", "frame", total);
}

}  // namespace ohref::ref
