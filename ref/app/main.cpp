// ref/app/main.cpp: the `ohref` command line (docs/cli.md).
//
// Every command that takes a JOB uses the built-in default job (builtin:human in
// builtin:studio) when none is given. Bad input ends as "ohref: <file>: <place>: <problem>"
// on stderr and exit code 2; outputs are written atomically, so a failed run leaves no file.
#include "ref/io/atomic_file.h"
#include "ref/pose/cpu_phase.h"
#include "ref/scene/environment.h"
#include "ref/io/error.h"
#include "ref/scene/facs.h"
#include "ref/frame/frame.h"
#include "ref/verify/diff.h"
#include "ref/frame/frame_output.h"
#include "ref/verify/golden.h"
#include "ref/scene/gltf_export.h"
#include "ref/frame/ibl_cache.h"
#include "ref/scene/job.h"
#include "ref/scene/limits.h"
#include "ref/frame/memory_plan.h"
#include "ref/io/output.h"
#include "ref/app/pass_command.h"
#include "ref/verify/posed_diff.h"
#include "ref/pose/posed_vertices.h"
#include "ref/app/progress.h"
#include "ref/pose/pose_file.h"
#include "ref/verify/embree/shadow_check.h"
#include "ref/verify/shard.h"
#include "ref/verify/embree/visibility_check.h"

#include <CLI/CLI.hpp>
#include <OpenEXR/ImfThreading.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace ohref::ref {
namespace {

bool isSceneFile(const std::string& path) {
    const std::string ext = std::filesystem::path(path).extension().string();
    return ext == ".gltf" || ext == ".glb" || path.rfind("builtin:human", 0) == 0;
}

// A JOB argument: a job file, nothing (the default job), or (for `info`) a scene file.
Job jobFromArgument(const std::string& arg, bool sceneAllowed) {
    if (arg.empty() || arg == "builtin:default") return defaultJob();
    if (sceneAllowed && isSceneFile(arg)) {
        Job job = defaultJob();
        job.scene = arg;
        return job;
    }
    return loadJob(arg);
}

LoadResult loadSceneReporting(const std::string& spec) {
    LoadResult loaded = loadScene(spec);
    for (const std::string& w : loaded.warnings) std::fprintf(stderr, "ohref: warning: %s\n", w.c_str());
    return loaded;
}

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

std::string joinedNames(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

double msSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

int commandPose(const std::string& jobArg, const std::string& out) {
    const Job job = jobFromArgument(jobArg, false);
    const LoadResult loaded = loadSceneReporting(job.scene);
    const PoseFrame pose = poseForJob(loaded.scene, job);
    writeFileAtomic(out, poseToJson(pose));
    std::printf("ohref: wrote %s (%zu joints, t = %g s)\n", out.c_str(), pose.joints.size(), pose.timestamp);
    return 0;
}

int commandExportScene(const std::string& sceneArg, const std::string& jobArg, const std::string& dir) {
    Job job = jobFromArgument(jobArg, false);
    if (!sceneArg.empty()) job.scene = sceneArg;
    const LoadResult loaded = loadSceneReporting(job.scene);
    const EnvironmentImage env = loadEnvironment(job.environment);

    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(dir + ": cannot create the output folder: " + ec.message());
    const std::string stem =
        job.scene == "builtin:human" ? std::string("human") : std::filesystem::path(job.scene).stem().string();
    const std::string envStem = job.environment == "builtin:studio"
                                    ? std::string("studio")
                                    : std::filesystem::path(job.environment).stem().string();
    const std::filesystem::path folder(dir);
    exportGlb(loaded.scene, (folder / (stem + ".glb")).string());
    writeEnvironmentExr(env, (folder / (envStem + ".exr")).string());
    // The exported job names the exported files, relative to itself; a pose file is inlined
    // as the pose it gives, so the folder is self-contained.
    Job exported = job;
    exported.scene = stem + ".glb";
    exported.environment = envStem + ".exr";
    if (!job.pose.file.empty()) {
        writeFileAtomic((folder / "pose.json").string(), poseToJson(poseForJob(loaded.scene, job)));
        exported.pose.file = "pose.json";
        exported.pose.morphWeights.clear();
    }
    writeFileAtomic((folder / "job.json").string(), jobToJson(exported));
    std::printf("ohref: wrote %s/{%s.glb, %s.exr, job.json}\n", dir.c_str(), stem.c_str(), envStem.c_str());
    return 0;
}

int commandInfo(const std::string& arg) {
    const Job job = jobFromArgument(arg, true);
    auto start = std::chrono::steady_clock::now();
    const LoadResult loaded = loadSceneReporting(job.scene);
    const double loadMs = msSince(start);
    const Scene& scene = loaded.scene;

    std::size_t prims = 0, tris = 0, verts = 0, targets = 0, facsMapped = 0;
    for (const Mesh& m : scene.meshes) {
        for (const Primitive& p : m.primitives) {
            ++prims;
            tris += p.indices.size() / 3;
            verts += p.positions.size();
        }
        if (!m.primitives.empty()) targets += m.primitives[0].targets.size();
        for (int f : m.targetFacs) facsMapped += f >= 0 ? 1 : 0;
    }
    std::size_t joints = 0, sss = 0;
    for (const Skin& s : scene.skins) joints += s.joints.size();
    for (const Material& m : scene.materials) sss += m.sss ? 1 : 0;
    std::printf("scene        %s (loaded in %.1f ms)\n", scene.source.c_str(), loadMs);
    std::printf("nodes        %zu\nmeshes       %zu (%zu primitives, %zu triangles, %zu vertices)\n", scene.nodes.size(),
                scene.meshes.size(), prims, tris, verts);
    std::printf("morphs       %zu targets, %zu mapped to FACS\n", targets, facsMapped);
    std::printf("skins        %zu (%zu joints)\nmaterials    %zu (%zu skin)\ntextures     %zu\n", scene.skins.size(), joints,
                scene.materials.size(), sss, scene.textures.size());
    for (const Animation& a : scene.animations)
        std::printf("animation    \"%s\" %.3f s, %zu channels\n", a.name.c_str(), a.duration(), a.channels.size());

    start = std::chrono::steady_clock::now();
    const CpuPhase cpu = runCpuPhase(scene, job);
    const double cpuMs = msSince(start);
    std::printf("cpu phase    %.1f ms (pose, skinning, culling) at t = %g s\n", cpuMs, cpu.pose.timestamp);
    for (const PosedMesh& m : cpu.posed.meshes) {
        const Aabb& b = m.worldBounds;
        std::printf("  node %-3d %-24s %s%s [%.3f %.3f %.3f] .. [%.3f %.3f %.3f]\n", m.node,
                    ("\"" + scene.nodes[m.node].name + "\"").c_str(), m.culled ? "culled " : "visible",
                    m.background ? " background" : "", b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z);
    }
    std::printf("culled       %d of %zu meshes\n", cpu.culledMeshes, cpu.posed.meshes.size());
    return 0;
}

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
    std::string from, inputsFile;          // render --from PASS --inputs FILE
    std::vector<std::string> inputSpecs;   // --input BUFFER=FILE[:LAYER]
    std::string maxMemory;                 // --max-memory; "": three quarters of the machine's RAM
    std::string frames;                    // --frames A:B[:STEP]: a sequence
    double fps = 24.0;
    bool resume = false;
    std::string shard;                     // --shard I/N or auto (sequences)
    int shardCount = 0;
};

// Runs `f` with at most `threads` worker threads (0: as many as the machine has).
// Also sizes OpenEXR's compression threads: EXR line blocks are compressed independently, so
// the file's bytes do not depend on it (tested by the determinism tests of ref/output).
template <class F>
void withThreads(int threads, F&& f) {
    const int n = threads > 0 ? threads : tbb::this_task_arena::max_concurrency();
    Imf::setGlobalThreadCount(n > 1 ? n : 0);
    if (threads <= 0) return f();
    tbb::task_arena(threads).execute(f);
}

// Fails early, before any rendering, when an output's folder does not exist.
void checkOutputFolder(const std::string& path) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
        throw InputError(path + ": cannot write: no such folder " + parent.string());
}

Job jobWithSize(const RenderOptions& o) {
    Job job = jobFromArgument(o.job, false);
    if (o.width > 0) job.width = o.width;
    if (o.height > 0) job.height = o.height;
    if (o.supersample > 0) job.supersample = o.supersample;
    if (!o.quality.empty()) job.quality = o.quality == "high" ? Quality::High : o.quality == "medium" ? Quality::Medium : Quality::Low;
    return job;
}

// The job's environment and its image-based light (cached: ref/frame/ibl_cache.h).
std::shared_ptr<const shading::IblMaps> loadIbl(const Job& job) {
    const EnvironmentImage env = loadEnvironment(job.environment);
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

// The --max-memory limit (default: three quarters of the machine's RAM); throws InputError, with
// the estimate and the limit, when the job's planned peak is above it. Returns the limit.
std::uint64_t checkMemory(const Job& job, const MemoryPlan& memory, const std::string& maxMemory) {
    const std::uint64_t limit = maxMemory.empty() ? defaultMemoryLimit() : parseByteSize(maxMemory);
    if (memory.total() > limit)
        throw InputError(job.path + ": needs an estimated " + formatBytes(memory.total()) + " at its peak, above --max-memory " +
                         formatBytes(limit) +
                         (maxMemory.empty() ? " (three quarters of this machine's " + formatBytes(physicalMemoryBytes()) + ")" : std::string()) +
                         "; lower output.width/height or output.supersample, or raise --max-memory");
    return limit;
}

int commandSequence(RenderOptions o);

int commandRender(RenderOptions o) {
    if (!o.frames.empty()) return commandSequence(o);
    if (o.resume || !o.shard.empty()) throw InputError(o.resume ? "--resume: needs --frames" : "--shard: needs --frames");
    const Job job = jobWithSize(o);
    if (o.exrOut.empty()) o.exrOut = "ohref.exr";
    if (o.pngOut.empty()) o.pngOut = std::filesystem::path(o.exrOut).replace_extension(".png").string();
    checkOutputFolder(o.exrOut);
    checkOutputFolder(o.pngOut);
    if (!o.passesSheet.empty()) checkOutputFolder(o.passesSheet);
    if (!o.inputsFile.empty() && o.from.empty()) throw InputError("--inputs " + o.inputsFile + ": needs --from PASS");
    if (!o.from.empty() && o.inputsFile.empty() && o.inputSpecs.empty())
        throw InputError("--from " + o.from + ": needs the buffers to start from (--inputs FILE.exr or --input BUFFER=FILE)");
    // Everything about the inputs is checked before the scene is loaded.
    const PassRun run = planPassRun(job, {o.from, !o.from.empty(), o.inputSpecs, o.inputsFile});
    auto start = std::chrono::steady_clock::now();
    const LoadResult loaded = o.quiet ? loadScene(job.scene) : loadSceneReporting(job.scene);
    // The environment is an input like the scene: loaded before the memory is planned.
    std::optional<EnvironmentImage> environment;
    if (run.runs("forward")) environment = loadEnvironment(job.environment);
    const double loadMs = msSince(start);
    const MemoryPlan memory = planMemory(loaded.scene, job, run.passes, run.toRun, processResidentBytes());
    const std::uint64_t limit = checkMemory(job, memory, o.maxMemory);
    if (!o.quiet && job.supersample > 1 && job.quality != Quality::Low)
        std::fprintf(stderr, "ohref: supersample %d: FXAA is skipped (each pixel is the mean of %d samples)\n", job.supersample,
                     job.supersample * job.supersample);
    if (!o.quiet && !run.given.empty()) std::fprintf(stderr, "ohref: %s: %s\n", o.from.empty() ? "render" : ("from " + o.from).c_str(), run.describe().c_str());
    const std::vector<ProgressStage> stages = frameStages(job, run.passes, run.toRun);
    std::optional<ProgressLine> progress;  // cleared before the summary is printed
    progress.emplace(!o.quiet && ::isatty(STDERR_FILENO), stages);
    Frame frame;
    std::shared_ptr<const shading::IblMaps> ibl;
    withThreads(o.threads, [&] {
        if (environment) ibl = iblForEnvironment(job.environment, *environment).maps;
        FrameRequest request{run.first, run.last, &run.given, [&](int ordinal) { progress->begin(0, ordinal); }};
        frame = runFrame(loaded.scene, job, ibl.get(), request);
    });
    progress->begin(0, static_cast<int>(stages.size()) - 1);
    start = std::chrono::steady_clock::now();
    StringMetadata extra;
    if (!o.from.empty()) extra.push_back({"ohref:from", o.from});
    writeFrameExr(frame, job, o.exrOut, o.aovs, extra);
    writePng(o.pngOut, frame.buffers.finalImage);
    if (!o.passesSheet.empty()) writePassesSheet(frame, o.passesSheet);
    const double writeMs = msSince(start);
    progress.reset();
    if (o.stats) {
        std::fprintf(stderr, "  %-10s %8.2f ms (not part of the frame)\n", "load", loadMs);
        printStats(frame);
        std::fprintf(stderr, "  %-10s %8.2f ms (not part of the frame)\n", "write", writeMs);
        const std::uint64_t peak = processPeakResidentBytes();
        std::fprintf(stderr, "  memory (limit %s):\n%s    %-44s %12s (estimate %+.1f %%)\n", formatBytes(limit).c_str(),
                     memory.describe().c_str(), "measured peak (resident)", formatBytes(peak).c_str(),
                     100.0 * (static_cast<double>(memory.total()) - static_cast<double>(peak)) / static_cast<double>(peak));
    }
    if (!o.quiet) std::printf("ohref: wrote %s and %s (%dx%d)\n", o.exrOut.c_str(), o.pngOut.c_str(), job.width, job.height);
    return 0;
}

// The frame numbers of --frames A:B[:STEP] (inclusive).
std::vector<int> parseFrames(const std::string& text) {
    int a = 0, b = 0, step = 1;
    char extra = 0;
    const int n = std::sscanf(text.c_str(), "%d:%d:%d%c", &a, &b, &step, &extra);
    const bool twoParts = n == 2 && text.find(':', text.find(':') + 1) == std::string::npos;
    if (!((n == 3) || twoParts) || a < 0 || b < a || step < 1)
        throw InputError("--frames " + text + ": expected A:B or A:B:STEP with 0 <= A <= B and STEP >= 1");
    std::vector<int> frames;
    for (long long f = a; f <= b; f += step) frames.push_back(static_cast<int>(f));
    return frames;
}

// An output name pattern with exactly one printf integer conversion (%d, %04d).
std::string framePath(const std::string& pattern, int frame) {
    char out[4096];
    std::snprintf(out, sizeof out, pattern.c_str(), frame);
    return out;
}

void checkFramePattern(const std::string& option, const std::string& pattern) {
    int conversions = 0;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') continue;
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        while (j < pattern.size() && (std::isdigit(static_cast<unsigned char>(pattern[j])) || pattern[j] == '0')) ++j;
        if (j >= pattern.size() || pattern[j] != 'd')
            throw InputError(option + " " + pattern + ": only %d or %0Nd may follow a %");
        ++conversions;
        i = j;
    }
    if (conversions != 1) throw InputError(option + " " + pattern + ": needs exactly one %d (or %04d) for the frame number");
}

// `ohref render --frames A:B[:STEP] --fps F`: the job's animation at t = frame/F, one EXR and PNG a
// frame, the IBL computed once; --resume skips frames whose files exist (written atomically, so
// a file that exists is complete); --shard renders a deterministic share.
int commandSequence(RenderOptions o) {
    const Job base = jobWithSize(o);
    if (!base.pose.file.empty())
        throw InputError("--frames: " + base.path + " takes its pose from " + base.pose.file + ", which has no time to animate");
    if (!o.from.empty() || !o.inputSpecs.empty()) throw InputError("--frames: cannot be combined with --from or --input");
    if (!(o.fps > 0.0) || !std::isfinite(o.fps)) throw InputError("--fps: must be a positive number of frames per second");
    const std::vector<int> all = parseFrames(o.frames);
    const Shard shard = o.shard.empty() ? Shard{} : parseShard(o.shard, o.shardCount);
    const std::vector<int> frames = takeShard(all, shard);
    if (o.exrOut.empty()) o.exrOut = "ohref.%04d.exr";
    checkFramePattern("-o", o.exrOut);
    if (o.pngOut.empty()) o.pngOut = std::filesystem::path(o.exrOut).replace_extension(".png").string();
    checkFramePattern("--png", o.pngOut);
    checkOutputFolder(framePath(o.exrOut, 0));
    checkOutputFolder(framePath(o.pngOut, 0));

    const PassRun run = planPassRun(base, {});
    const auto start = std::chrono::steady_clock::now();
    const LoadResult loaded = o.quiet ? loadScene(base.scene) : loadSceneReporting(base.scene);
    const EnvironmentImage environment = loadEnvironment(base.environment);
    checkMemory(base, planMemory(loaded.scene, base, run.passes, run.toRun, processResidentBytes()), o.maxMemory);
    std::vector<int> todo;
    int skipped = 0;
    std::error_code ec;
    for (int f : frames) {
        if (o.resume && std::filesystem::is_regular_file(framePath(o.exrOut, f), ec) &&
            std::filesystem::is_regular_file(framePath(o.pngOut, f), ec)) {
            ++skipped;
            continue;
        }
        todo.push_back(f);
    }
    const std::vector<ProgressStage> stages = frameStages(base, run.passes, run.toRun);
    std::optional<ProgressLine> progress;
    progress.emplace(!o.quiet && ::isatty(STDERR_FILENO), stages, static_cast<int>(todo.size()));
    std::shared_ptr<const shading::IblMaps> ibl;
    withThreads(o.threads, [&] {
        ibl = iblForEnvironment(base.environment, environment).maps;  // once for the whole run
        for (std::size_t i = 0; i < todo.size(); ++i) {
            Job job = base;
            job.pose.time = static_cast<float>(static_cast<double>(todo[i]) / o.fps);
            FrameRequest request{0, -1, nullptr, [&](int ordinal) { progress->begin(static_cast<int>(i), ordinal); }};
            const Frame frame = runFrame(loaded.scene, job, ibl.get(), request);
            progress->begin(static_cast<int>(i), static_cast<int>(stages.size()) - 1);
            writeFrameExr(frame, job, framePath(o.exrOut, todo[i]), o.aovs, {{"ohref:frame", std::to_string(todo[i])}});
            writePng(framePath(o.pngOut, todo[i]), frame.buffers.finalImage);
        }
    });
    progress.reset();
    if (!o.quiet)
        std::printf("ohref: rendered %zu frames of %s%s at %g fps (%d skipped: their files exist) in %.1f s: %s\n", todo.size(),
                    o.frames.c_str(), shard.count > 1 ? (" shard " + shardLabel(shard)).c_str() : "", o.fps, skipped,
                    msSince(start) / 1000.0, o.exrOut.c_str());
    return 0;
}

// `ohref pass NAME`: one pass (or a kPasses group) on given buffers; its outputs under render's
// names (the skinning pass writes the posed vertex file).
int commandPass(const std::string& name, RenderOptions o) {
    const Job job = jobWithSize(o);
    const PassRun run = planPassRun(job, {name, false, o.inputSpecs, ""});
    const std::vector<std::string> outputs = run.outputs();
    const bool vertices = contains(outputs, "posed_vertices");
    if (o.exrOut.empty()) o.exrOut = vertices ? "posed_vertices.ohpv" : name + ".exr";
    checkOutputFolder(o.exrOut);
    const LoadResult loaded = o.quiet ? loadScene(job.scene) : loadSceneReporting(job.scene);
    if (!o.quiet) std::fprintf(stderr, "ohref: pass %s: %s\n", name.c_str(), run.describe().c_str());
    Frame frame;
    std::shared_ptr<const shading::IblMaps> ibl;
    withThreads(o.threads, [&] {
        if (run.runs("forward")) ibl = loadIbl(job);
        frame = runFrame(loaded.scene, job, ibl.get(), {run.first, run.last, &run.given, {}});
    });
    if (vertices) {
        writePosedVertices(o.exrOut, posedVertices(frame.cpu.posed));
    } else {
        writeFrameExr(frame, job, o.exrOut, outputs, {{"ohref:pass", name}});
    }
    if (o.stats) printStats(frame);
    if (!o.quiet) std::printf("ohref: wrote %s (%s)\n", o.exrOut.c_str(), joinedNames(outputs).c_str());
    return 0;
}

// `ohref bench`: renders the job's frame `frames` times after one warm-up and reports the
// median wall time of each pass and of the whole frame.
int commandBench(const RenderOptions& o, int frames) {
    const Job job = jobWithSize(o);
    const LoadResult loaded = loadScene(job.scene);
    const std::shared_ptr<const shading::IblMaps> ibl = loadIbl(job);
    std::map<std::string, std::vector<double>> perPass;
    std::vector<std::string> order;
    std::vector<double> totals;
    withThreads(o.threads, [&] {
        for (int i = -1; i < frames; ++i) {
            const auto start = std::chrono::steady_clock::now();
            const Frame frame = renderFrame(loaded.scene, job, ibl.get());
            const double ms = msSince(start);
            if (i < 0) continue;  // warm-up
            totals.push_back(ms);
            for (const PassTiming& t : frame.timings) {
                if (perPass[t.pass].empty() && i == 0) order.push_back(t.pass);
                perPass[t.pass].push_back(t.ms);
            }
        }
    });
    const auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    };
    std::printf("ohref bench: %s, %dx%d, %d frames, %s threads (median ms)\n", job.scene.c_str(), job.width, job.height,
                frames, o.threads > 0 ? std::to_string(o.threads).c_str() : "all");
    for (const std::string& pass : order) std::printf("  %-10s %8.2f\n", pass.c_str(), median(perPass[pass]));
    std::printf("  %-10s %8.2f\n", "frame", median(totals));
    return 0;
}

// The checks' common part: renders the job's frame (no IBL: visibility and shadows do not read it)
// and times `check(frame)`, both with the requested threads.
template <class Check>
auto renderAndCheck(const RenderOptions& o, const Job& job, const Scene& scene, Frame& frame, double& checkMs, Check&& check) {
    decltype(check(frame)) report;
    withThreads(o.threads, [&] {
        frame = renderFrame(scene, job);
        const auto start = std::chrono::steady_clock::now();
        report = check(frame);
        checkMs = msSince(start);
    });
    return report;
}

// `ohref check-visibility`: renders the job's frame and compares its triangle-ID buffer with
// Embree's camera rays (ref/verify/embree/visibility_check.h). Exit 0 when it passes, 1 when it does not.
int commandCheckVisibility(const RenderOptions& o) {
    const Job job = jobWithSize(o);
    const LoadResult loaded = loadSceneReporting(job.scene);
    Frame frame;
    double checkMs = 0.0;
    const VisibilityReport r = renderAndCheck(o, job, loaded.scene, frame, checkMs,
                                              [&](const Frame& f) { return checkVisibility(loaded.scene, job, f); });
    const auto source = [](std::uint32_t s) { return s == raster::kNoTriangle ? std::string("none") : std::to_string(s); };
    std::printf("ohref check-visibility: %s, %dx%d (Embree check %.1f ms)\n", job.scene.c_str(), job.width, job.height, checkMs);
    std::printf("  pixels             %llu\n", static_cast<unsigned long long>(r.pixels));
    std::printf("  covered            %llu\n", static_cast<unsigned long long>(r.coveredEither));
    std::printf("  agreement          %.4f %% (%llu pixels)\n", 100.0 * r.agreement(), static_cast<unsigned long long>(r.agree));
    std::printf("  disagree on edges  %llu", static_cast<unsigned long long>(r.disagree - r.disagreeOffEdge));
    if (r.maxOnEdgeDistancePx > 0.0)
        std::printf(" (farthest %.3f px from an edge, pixel (%d, %d): raster triangle %s, embree triangle %s)", r.maxOnEdgeDistancePx,
                    r.farthestOnEdge.x, r.farthestOnEdge.y, source(r.farthestOnEdge.rasterSource).c_str(),
                    source(r.farthestOnEdge.embreeSource).c_str());
    std::printf("\n");
    std::printf("  disagree off edges %llu\n", static_cast<unsigned long long>(r.disagreeOffEdge));
    for (const VisibilityMismatch& m : r.firstOffEdge)
        std::printf("    pixel (%d, %d): raster triangle %s, embree triangle %s\n", m.x, m.y, source(m.rasterSource).c_str(),
                    source(m.embreeSource).c_str());
    std::printf("ohref check-visibility: %s (needs >= %.1f %% and none off edges)\n", r.passes() ? "pass" : "FAIL",
                100.0 * kVisibilityMinAgreement);
    return r.passes() ? 0 : 1;
}

// `ohref check-shadows`: renders the job's frame (its shadow pass included) and compares the
// frame's shadow map's 1×1 term with Embree shadow rays at every lit surface pixel
// (ref/verify/embree/shadow_check.h). Exit 0 when the agreement away from shadow edges is at least 99 %, 1 when
// it is not.
int commandCheckShadows(const RenderOptions& o) {
    const Job job = jobWithSize(o);
    const LoadResult loaded = loadSceneReporting(job.scene);
    Frame frame;
    double checkMs = 0.0;
    const ShadowCheckReport r = renderAndCheck(o, job, loaded.scene, frame, checkMs, [&](const Frame& f) {
        return checkShadows(loaded.scene, f, f.buffers.shadowFit, f.buffers.shadowMap);
    });
    double shadowMs = 0.0;
    for (const PassTiming& t : frame.timings)
        if (t.pass == "shadow") shadowMs = t.ms;
    const auto count = [](std::uint64_t n) { return static_cast<unsigned long long>(n); };
    const int size = frame.buffers.shadowMap.size;
    std::printf("ohref check-shadows: %s, %dx%d, shadow map %dx%d, r = %.4f (shadow pass %.1f ms, Embree check %.1f ms)\n",
                job.scene.c_str(), job.width, job.height, size, size, frame.buffers.shadowFit.radius, shadowMs, checkMs);
    std::printf("  covered pixels       %llu\n", count(r.covered));
    std::printf("  facing away (N.L<=0) %llu (not compared: both unlit)\n", count(r.facingAway));
    std::printf("  compared             %llu (map 1x1 shadows %llu, rays shadow %llu)\n", count(r.compared), count(r.mapShadowed),
                count(r.rayShadowed));
    std::printf("  away from edges      %llu, agreement %.4f %% (map only %llu, ray only %llu, of which %llu within the bias)\n",
                count(r.offEdge()), 100.0 * r.agreementOffEdge(), count(r.mapOnlyOffEdge), count(r.rayOnlyOffEdge),
                count(r.rayOnlyWithinBiasOffEdge));
    std::printf("  at edges (0<3x3<1)   %llu, agreement %.4f %%\n", count(r.edge), 100.0 * r.agreementAtEdge());
    for (const ShadowMismatch& m : r.firstOffEdge)
        std::printf("    pixel (%d, %d): %s, 3x3 term %.3f\n", m.x, m.y,
                    m.mapShadowed ? "map shadowed, ray lit" : "map lit, ray shadowed", m.pcf3x3);
    std::printf("ohref check-shadows: %s (needs >= %.1f %% away from edges)\n", r.passes() ? "pass" : "FAIL",
                100.0 * kShadowMinAgreementOffEdge);
    return r.passes() ? 0 : 1;
}

int run(int argc, char** argv) {
    CLI::App app{"ohref: the CPU reference renderer of the OpenHuman frame"};
    app.require_subcommand(1);

    app.set_version_flag("--version", std::string("ohref ") + OHREF_VERSION);
    bool allowOutsideUris = false;
    app.add_flag("--allow-outside-uris", allowOutsideUris,
                 "Let a glTF read files outside its own folder (absolute paths, ..); URLs are never read");
    app.fallthrough();  // the flag may follow the command too

    RenderOptions ro;
    const auto addRenderOptions = [&](CLI::App* cmd) {
        cmd->add_option("job", ro.job, "Job file (default: the built-in default job)");
        cmd->add_option("--threads", ro.threads, "Worker threads (default: all cores); the output is the same for any")
            ->check(CLI::Range(1, 1024));
        cmd->add_option("--width", ro.width, "Canvas width, overriding the job's")->check(CLI::Range(1, 16384));
        cmd->add_option("--height", ro.height, "Canvas height, overriding the job's")->check(CLI::Range(1, 16384));
        cmd->add_option("--quality", ro.quality, "Quality preset, overriding the job's")->check(CLI::IsMember({"high", "medium", "low"}));
        cmd->add_option("--supersample", ro.supersample, "K: forward pass and SSS at K x the size per axis, box-filtered down (1-8)")
            ->check(CLI::Range(1, 8));
    };
    CLI::App* render = app.add_subcommand("render", "Render a job's frame into an EXR (every buffer as a layer) and a PNG");
    addRenderOptions(render);
    render->add_option("-o,--output", ro.exrOut, "Output EXR (default: ohref.exr)");
    render->add_option("--png", ro.pngOut, "Output PNG of the final image (default: the EXR's name with .png)");
    render->add_flag("--stats", ro.stats, "Print each pass's wall time");
    render->add_flag("--quiet", ro.quiet, "Print nothing but errors");
    render->add_option("--aov", ro.aovs, "Buffers (EXR layers) to write, comma-separated (default: all)")->delimiter(',');
    render->add_option("--passes-sheet", ro.passesSheet, "Also write a labelled PNG of every pass's buffer side by side");
    render->add_option("--max-memory", ro.maxMemory, "Refuse a job whose estimated peak memory is above this (16G, 512M; default: 3/4 of RAM)");
    render->add_option("--frames", ro.frames, "A:B[:STEP]: render frames A..B of the job's animation, one file each (-o with %04d)");
    render->add_option("--fps", ro.fps, "Frames per second of --frames (default 24): frame f is at t = f/fps");
    render->add_flag("--resume", ro.resume, "With --frames: skip frames whose EXR and PNG exist");
    CLI::Option* renderShard = render->add_option("--shard", ro.shard, "With --frames: render share I/N (0-based) of the frames, or `auto`");
    render->add_option("--shard-count", ro.shardCount, "N for --shard auto in a Kubernetes indexed Job")->check(CLI::PositiveNumber)->needs(renderShard);
    render->add_option("--from", ro.from, "Run the frame from this pass on (ohref passes lists them), from --inputs");
    render->add_option("--inputs", ro.inputsFile, "EXR holding the buffers --from's passes read (layers named as ohref names them)");
    render->add_option("--input", ro.inputSpecs, "BUFFER=FILE[:LAYER]: use this buffer instead of the reference's (repeatable)");

    std::string passName;
    bool passesJson = false;
    CLI::App* passesCmd = app.add_subcommand("passes", "List the job's passes with the buffers each reads and writes");
    addRenderOptions(passesCmd);
    passesCmd->add_flag("--json", passesJson, "As JSON");
    CLI::App* passCmd = app.add_subcommand("pass", "Run one pass (or a group: sss, bloom) on given input buffers");
    passCmd->add_option("name", passName, "Pass name (ohref passes lists them)")->required();
    addRenderOptions(passCmd);
    passCmd->add_option("--input", ro.inputSpecs, "BUFFER=FILE[:LAYER]: an input buffer (repeatable; the others are the reference's)");
    passCmd->add_option("-o,--output", ro.exrOut, "Output EXR of the pass's buffers (the skinning pass: a posed vertex file)");
    passCmd->add_flag("--stats", ro.stats, "Print the wall time of what ran");
    passCmd->add_flag("--quiet", ro.quiet, "Print nothing but errors");

    int benchFrames = 5;
    CLI::App* bench = app.add_subcommand("bench", "Render a job's frame repeatedly and report median ms per pass");
    addRenderOptions(bench);
    bench->add_option("--frames", benchFrames, "Timed frames after one warm-up (default 5)")->check(CLI::Range(1, 1000));

    std::string poseJob, poseOut = "pose.json";
    CLI::App* pose = app.add_subcommand("pose", "Evaluate a job's pose and write its PoseFrame as JSON");
    pose->add_option("job", poseJob, "Job file (default: the built-in default job)");
    pose->add_option("-o,--output", poseOut, "Output PoseFrame JSON");

    std::string exportScene, exportJob, exportDir;
    CLI::App* exportCmd = app.add_subcommand(
        "export-scene", "Write a scene as .glb, its environment as .exr and job.json, for a GPU backend");
    exportCmd->add_option("scene", exportScene, "builtin:human or a glTF file (default: the job's scene)");
    exportCmd->add_option("--job", exportJob, "Job whose environment, camera and settings go into job.json");
    exportCmd->add_option("-o,--output", exportDir, "Output folder")->required();

    std::string infoArg;
    CLI::App* info = app.add_subcommand("info", "Summarise a scene or job and run its CPU phase (pose, skinning, culling)");
    info->add_option("job-or-scene", infoArg, "Job file, .gltf/.glb, or builtin:human (default: the built-in job)");

    CLI::App* checkVis = app.add_subcommand(
        "check-visibility", "Compare the frame's triangle-ID buffer with Embree camera rays; print the agreement");
    addRenderOptions(checkVis);

    CLI::App* checkShadowsCmd = app.add_subcommand(
        "check-shadows", "Compare the shadow map's hard term with Embree shadow rays; print the agreement");
    addRenderOptions(checkShadowsCmd);

    DiffOptions diffOptions;
    CLI::App* diff = app.add_subcommand("diff", "Compare a test image (EXR layers, PNG, ...) with a reference: exit 0 within tolerance, 1 not, 2 trouble");
    diff->add_option("test", diffOptions.test, "Test image")->required();
    diff->add_option("reference", diffOptions.reference, "Reference image")->required();
    diff->add_option("--layer", diffOptions.layers, "Layer to compare (repeatable; `all`: every shared layer, the default)");
    diff->add_flag("--raw", diffOptions.raw, "Compare HDR layers as stored, not after ACES + gamma");
    diff->add_option("--ulp", diffOptions.ulp, "Half-float layers: accept up to N half steps")->check(CLI::Range(0, 1 << 15));
    diff->add_option("--shift", diffOptions.shift, "Accept a pixel matched within N pixels in the other image")->check(CLI::Range(0, 64));
    diff->add_option("--fail", diffOptions.fail, "Per-channel absolute error above which a pixel fails (default: exact)");
    diff->add_option("--warn", diffOptions.warn, "Per-channel absolute error to report the share of");
    diff->add_option("--allowed-fail-share", diffOptions.allowedFailShare, "Share of failing pixels a layer may have")->check(CLI::Range(0.0, 1.0));
    diff->add_option("--tolerances", diffOptions.tolerancesFile, "Tolerance file (JSON, per layer; docs/diff.md)");
    diff->add_option("--heatmap", diffOptions.heatmapPng, "Write a heatmap PNG of the error");
    diff->add_option("--json", diffOptions.jsonOut, "Write every metric as JSON");
    diff->add_option("--flip-ppd", diffOptions.flipPpd, "FLIP pixels per degree (default 67)");

    GoldenOptions goldenOptions;
    CLI::App* golden = app.add_subcommand("golden", "The golden set: `check` renders every scene and compares bit for bit, `update` rewrites it, `merge` combines shard reports");
    golden->require_subcommand(1);
    CLI::App* goldenCheckCmd = golden->add_subcommand("check", "Render every golden scene and compare with the manifest");
    CLI::App* goldenUpdateCmd = golden->add_subcommand("update", "Re-render and rewrite the manifest and references");
    for (CLI::App* cmd : {goldenCheckCmd, goldenUpdateCmd}) {
        cmd->add_option("scene", goldenOptions.scenes, "Scene names (default: all)");
        cmd->add_option("--golden", goldenOptions.goldenDir, "Golden folder (default: golden)");
        cmd->add_option("--shared", goldenOptions.sharedDir, "The shared folder (default: <golden>/../../shared)");
    }
    goldenCheckCmd->add_option("--report", goldenOptions.reportDir,
                               "Folder for a mismatching scene's EXR and JSON (and report.json), or FILE.json: the JSON report, mismatch files beside it");
    std::string goldenShard;
    int goldenShardCount = 0;
    CLI::Option* goldenShardOpt = goldenCheckCmd->add_option(
        "--shard", goldenShard, "Check shard I/N (0-based) of the scenes, or `auto` (Slurm array, Kubernetes indexed Job)");
    goldenCheckCmd->add_option("--shard-count", goldenShardCount, "The shard count N for --shard auto in a Kubernetes indexed Job")
        ->check(CLI::PositiveNumber)
        ->needs(goldenShardOpt);
    std::vector<std::string> goldenMergeFiles;
    CLI::App* goldenMergeCmd = golden->add_subcommand("merge", "Combine the JSON reports of `golden check --shard` into one verdict");
    goldenMergeCmd->add_option("reports", goldenMergeFiles, "The shards' reports (shard-*.json)")->required();

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : kExitBadInput;
    }
    setAllowUrisOutsideAssetFolder(allowOutsideUris);
    if (*render) return commandRender(ro);
    if (*passesCmd) {
        std::fputs(describePasses(jobWithSize(ro), passesJson).c_str(), stdout);
        return 0;
    }
    if (*passCmd) return commandPass(passName, ro);
    if (*bench) return commandBench(ro, benchFrames);
    if (*pose) return commandPose(poseJob, poseOut);
    if (*exportCmd) return commandExportScene(exportScene, exportJob, exportDir);
    if (*info) return commandInfo(infoArg);
    if (*diff) {
        const bool testPosed = isPosedVertexFile(diffOptions.test), refPosed = isPosedVertexFile(diffOptions.reference);
        if (testPosed != refPosed)
            throw InputError((testPosed ? diffOptions.reference : diffOptions.test) +
                             ": is not a posed vertex file, but the other is; diff compares two of a kind");
        return testPosed ? runPosedDiff(diffOptions) : runDiff(diffOptions);
    }
    if (*goldenCheckCmd) {
        if (!goldenShard.empty()) goldenOptions.shard = parseShard(goldenShard, goldenShardCount);
        return goldenCheck(goldenOptions);
    }
    if (*goldenMergeCmd) return goldenMerge(goldenMergeFiles);
    if (*goldenUpdateCmd) return goldenUpdate(goldenOptions);
    if (*checkVis) return commandCheckVisibility(ro);
    if (*checkShadowsCmd) return commandCheckShadows(ro);
    return kExitBadInput;
}

}  // namespace
}  // namespace ohref::ref

int main(int argc, char** argv) {
    ohref::ref::installInterruptHandlers();  // SIGINT/SIGTERM: exit 130/143, no partial output
    try {
        return ohref::ref::run(argc, argv);
    } catch (const ohref::InputError& e) {
        std::fprintf(stderr, "ohref: %s\n", e.what());
        return ohref::kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ohref: internal error: %s\n", e.what());
        return ohref::kExitInternal;
    }
}
