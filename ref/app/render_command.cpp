// ref/app/render_command.cpp: `ohref render` (docs/cli.md): a job's frame into an EXR (every
// buffer a layer) and a PNG, optionally from a pass on (--from, --inputs) or with some buffers
// given (--input); with --frames, a sequence of the job's animation, one EXR and PNG a frame.
#include "ref/frame/pass_table.h"
#include "ref/app/commands.h"
#include "ref/app/options.h"
#include "ref/app/pass_command.h"
#include "ref/app/progress.h"
#include "ref/frame/frame_output.h"
#include "ref/frame/ibl_cache.h"
#include "ref/frame/memory_plan.h"
#include "ref/frame/pass_inputs.h"
#include "ref/io/error.h"
#include "ref/io/input_file.h"
#include "ref/io/json_reader.h"
#include "ref/io/output.h"
#include "ref/io/stopwatch.h"
#include "ref/pose/pose_stream.h"
#include "ref/scene/environment.h"
#include "ref/verify/shard.h"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

namespace ohref::ref {
namespace {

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

// The frame numbers of --frames A:B[:STEP] (inclusive) that belong to `shard`: positions p of the
// whole list (frame A + p × STEP) with p mod N == I, computed from the position, so a shard of a
// huge range costs only its own frames.
std::vector<int> shardFrames(const std::string& text, const Shard& shard, int* stepOut = nullptr) {
    int a = 0, b = 0, step = 1;
    char extra = 0;
    const int n = std::sscanf(text.c_str(), "%d:%d:%d%c", &a, &b, &step, &extra);
    const bool twoParts = n == 2 && text.find(':', text.find(':') + 1) == std::string::npos;
    if (!((n == 3) || twoParts) || a < 0 || b < a || step < 1)
        throw InputError("--frames " + text + ": expected A:B or A:B:STEP with 0 <= A <= B and STEP >= 1");
    if (stepOut) *stepOut = step;
    const long long count = (static_cast<long long>(b) - a) / step + 1;
    std::vector<int> frames;
    for (long long p = shard.index; p < count; p += shard.count) frames.push_back(static_cast<int>(a + p * step));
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

// Before a sequence renders: no two files of any of its frames are one (a pattern's frames can
// meet another's: "a%d.exr" frame 10 is "a1%d.exr" frame 0), and the first frame's files can be
// written.
void checkSequenceOutputs(const RenderOptions& o, const std::vector<int>& frames) {
    std::vector<FileOption> all;
    all.reserve(frames.size() * 2);
    for (int f : frames) {
        const std::string frame = " (frame " + std::to_string(f) + ")";
        all.push_back({"-o" + frame, framePath(o.exrOut, f)});
        all.push_back({"--png" + frame, framePath(o.pngOut, f)});
    }
    checkDistinctOutputs(all);
    if (!frames.empty()) checkOutputs({all[0], all[1]});
}

// --resume: a frame is done when its EXR and PNG exist and are complete. Writes are atomic, so a
// file ohref wrote is; one truncated by another program (or an older ohref on a full disk) is
// rendered again, saying so.
bool frameIsDone(const RenderOptions& o, int frame) {
    std::error_code ec;
    for (const std::string& path : {framePath(o.exrOut, frame), framePath(o.pngOut, frame)}) {
        if (!std::filesystem::is_regular_file(path, ec)) return false;
        if (const std::string defect = outputDefect(path); !defect.empty()) {
            std::fprintf(stderr, "ohref: warning: frame %d: %s is incomplete (%s): rendering it again\n", frame, path.c_str(),
                         defect.c_str());
            return false;
        }
    }
    return true;
}

// One frame's poses from --poses: the stream's entry (every character's pose) and its line.
struct StreamPose {
    std::size_t entry = 0;
    int line = 0;
};

struct StreamedPoses {
    std::shared_ptr<const PoseStream> stream;
    std::vector<StreamPose> frames;  // one per frame of the run
};

// --poses: each frame's entry under the selection rule (ref/pose/pose_stream.h), for every
// character of the job; out-of-order lines and missing poses are InputErrors unless
// --poses-hold-last (then warnings).
StreamedPoses streamPoses(const RenderOptions& o, const Job& job, const JobScenes& loaded, const std::vector<int>& frames, int step) {
    StreamedPoses out;
    out.stream = std::make_shared<const PoseStream>(loadPoseStream(o.poses, streamCharacters(job, loaded.characters)));
    std::vector<std::string> warnings = out.stream->checkOrder(o.posesHoldLast);
    for (int f : frames) {
        const PoseSelection s = out.stream->selectFrame(f, step, o.fps, o.posesHoldLast);
        if (s.held) warnings.push_back(s.warning);
        out.frames.push_back({s.entry, out.stream->entries[s.entry].line});
    }
    if (!o.quiet)
        for (const std::string& w : warnings) std::fprintf(stderr, "ohref: warning: %s\n", w.c_str());
    return out;
}

// `ohref render --frames A:B[:STEP] --fps F`: the job's animation at t = frame/F, one EXR and PNG a
// frame, the IBL computed once; --resume skips frames whose files exist and are complete;
// --shard renders a deterministic share; --poses takes each frame's pose from a pose stream.
int commandSequence(RenderOptions o) {
    const Job base = jobWithSize(o);
    const std::vector<CharacterDesc> characters = jobCharacters(base);
    for (std::size_t c = 0; c < characters.size() && o.poses.empty(); ++c)
        if (!characters[c].pose.file.empty())
            throw InputError("--frames: " + base.path + (base.characters.empty() ? "" : ": " + characterPointer(base, c, "pose/file")) +
                             " takes its pose from " + characters[c].pose.file + ", which has no time to animate");
    if (!o.from.empty() || !o.inputSpecs.empty()) throw InputError("--frames: cannot be combined with --from or --input");
    if (!(o.fps > 0.0) || !std::isfinite(o.fps)) throw InputError("--fps: must be a positive number of frames per second");
    if (!o.poses.empty()) checkInputFile(o.poses, kMaxInputFileBytes, "a pose stream");  // before the scene loads
    const Shard shard = o.shard.empty() ? Shard{} : parseShard(o.shard, o.shardCount);
    int step = 1;
    const std::vector<int> frames = shardFrames(o.frames, shard, &step);
    // Every frame's time, and every clip's time at it, must be finite (a tiny --fps overflows).
    for (int f : frames) {
        char fps[32];
        std::snprintf(fps, sizeof fps, "%g", o.fps);
        const float t = static_cast<float>(static_cast<double>(f) / o.fps);
        if (!std::isfinite(t))
            throw InputError("--fps " + std::string(fps) + ": frame " + std::to_string(f) + " is at t = frame / fps = " +
                             formatFloat(t) + " s; the time must be finite (raise --fps)");
        for (std::size_t k = 0; k < characters.size() && o.poses.empty(); ++k)
            if (const int c = clipWithNonFiniteTime(characters[k].pose, t); c >= 0)
                throw InputError("--fps " + std::string(fps) + ": frame " + std::to_string(f) + " (t = " + formatFloat(t) + " s): " +
                                 base.path + ": " + characterPointer(base, k, "pose/clips/" + std::to_string(c) + "/speed") +
                                 ": the clip's time is not finite");
    }
    if (o.exrOut.empty()) o.exrOut = "ohref.%04d.exr";
    checkFramePattern("-o", o.exrOut);
    if (o.pngOut.empty()) o.pngOut = std::filesystem::path(o.exrOut).replace_extension(".png").string();
    checkFramePattern("--png", o.pngOut);
    checkSequenceOutputs(o, frames);

    const PassRun run = planPassRun(base, {});
    const Stopwatch watch;
    const JobScenes loaded = loadJobScene(base, o.quiet);
    const EnvironmentImage environment = loadJobEnvironment(base);
    checkMemory(base, planMemory(loaded.characters, base, run.passes, run.toRun, processResidentBytes()), o.maxMemory);
    // Every frame's pose is chosen before any is rendered: a missing one fails with no file written.
    const StreamedPoses streamed = o.poses.empty() ? StreamedPoses{} : streamPoses(o, base, loaded, frames, step);
    std::vector<int> todo;
    int skipped = 0;
    for (int f : frames) {
        if (o.resume && frameIsDone(o, f)) {
            ++skipped;
            continue;
        }
        todo.push_back(f);
    }
    const std::vector<ProgressStage> stages = frameStages(base, run.passes, run.toRun);
    std::optional<ProgressLine> progress;
    progress.emplace(!o.quiet && ::isatty(STDERR_FILENO), stages, static_cast<int>(todo.size()));
    std::shared_ptr<const shading::IblMaps> ibl;
    std::vector<int> empty;  // frames that drew no triangle
    withThreads(o.threads, [&] {
        ibl = iblForEnvironment(base.environment, environment).maps;  // once for the whole run
        for (std::size_t i = 0; i < todo.size(); ++i) {
            Job job = base;
            setPoseTime(job, static_cast<float>(static_cast<double>(todo[i]) / o.fps));
            StringMetadata extra{{"ohref:frame", std::to_string(todo[i])}};
            if (streamed.stream) {
                const StreamPose& p = streamed.frames[static_cast<std::size_t>(std::find(frames.begin(), frames.end(), todo[i]) - frames.begin())];
                giveStreamPoses(job, streamed.stream, p.entry);
                extra.push_back({"ohref:poses", o.poses + ":" + std::to_string(p.line)});
            }
            FrameRequest request{0, -1, nullptr, [&](int ordinal) { progress->begin(static_cast<int>(i), ordinal); }};
            const Frame frame = runFrame(loaded.characters, job, ibl.get(), request);
            if (drewNoTriangle(frame)) empty.push_back(todo[i]);
            progress->begin(static_cast<int>(i), static_cast<int>(stages.size()) - 1);
            writeFrameExr(frame, job, framePath(o.exrOut, todo[i]), o.aovs, extra);
            writePng(framePath(o.pngOut, todo[i]), frame.buffers.finalImage);
        }
    });
    progress.reset();
    if (!o.quiet && !empty.empty()) {
        std::string list;
        for (std::size_t i = 0; i < empty.size() && i < 10; ++i) list += (i ? ", " : "") + std::to_string(empty[i]);
        if (empty.size() > 10) list += " and " + std::to_string(empty.size() - 10) + " more";
        std::fprintf(stderr, "ohref: warning: %s: %zu frame%s drew no triangle (nothing of the scene is in view): %s\n", base.path.c_str(),
                     empty.size(), empty.size() == 1 ? "" : "s", list.c_str());
    }
    if (!o.quiet)
        std::printf("ohref: rendered %zu frames of %s%s at %g fps (%d skipped: their files exist and are complete) in %.1f s: %s\n", todo.size(),
                    o.frames.c_str(), shard.count > 1 ? (" shard " + shardLabel(shard)).c_str() : "", o.fps, skipped,
                    watch.seconds(), o.exrOut.c_str());
    return 0;
}

int commandRender(RenderOptions o) {
    if (!o.maxMemory.empty()) parseByteSize(o.maxMemory);  // a bad size is a usage error before anything runs
    if (o.posesHoldLast && o.poses.empty()) throw InputError("--poses-hold-last: needs --poses");
    if (!o.frames.empty()) return commandSequence(o);
    if (o.resume || !o.shard.empty()) throw InputError(o.resume ? "--resume: needs --frames" : "--shard: needs --frames");
    if (!o.poses.empty()) throw InputError("--poses " + o.poses + ": needs --frames (each frame takes the pose of its time)");
    const Job job = jobWithSize(o);
    if (o.exrOut.empty()) o.exrOut = "ohref.exr";
    if (o.pngOut.empty()) o.pngOut = std::filesystem::path(o.exrOut).replace_extension(".png").string();
    std::vector<FileOption> inputs{{"--inputs", o.inputsFile}};
    for (const std::string& spec : o.inputSpecs) inputs.push_back({"--input", parseInputSpec(spec).file});
    checkOutputs({{"-o", o.exrOut}, {"--png", o.pngOut}, {"--passes-sheet", o.passesSheet}}, inputs);
    if (!o.inputsFile.empty() && o.from.empty()) throw InputError("--inputs " + o.inputsFile + ": needs --from PASS");
    if (!o.from.empty() && o.inputsFile.empty() && o.inputSpecs.empty())
        throw InputError("--from " + o.from + ": needs the buffers to start from (--inputs FILE.exr or --input BUFFER=FILE)");
    // Everything about the inputs is checked before the scene is loaded.
    const PassRun run = planPassRun(job, {o.from, !o.from.empty(), o.inputSpecs, o.inputsFile});
    Stopwatch watch;
    const JobScenes loaded = loadJobScene(job, o.quiet);
    // The environment is an input like the scene: loaded before the memory is planned.
    std::optional<EnvironmentImage> environment;
    if (run.runs(passName(PassId::Forward))) environment = loadJobEnvironment(job);
    const double loadMs = watch.ms();
    const MemoryPlan memory = planMemory(loaded.characters, job, run.passes, run.toRun, processResidentBytes());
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
        frame = runFrame(loaded.characters, job, ibl.get(), request);
    });
    progress->begin(0, static_cast<int>(stages.size()) - 1);
    watch.restart();
    StringMetadata extra;
    if (!o.from.empty()) extra.push_back({"ohref:from", o.from});
    writeFrameExr(frame, job, o.exrOut, o.aovs, extra);
    writePng(o.pngOut, frame.buffers.finalImage);
    if (!o.passesSheet.empty()) writePassesSheet(frame, o.passesSheet);
    const double writeMs = watch.ms();
    progress.reset();
    if (!o.quiet && drewNoTriangle(frame))
        std::fprintf(stderr, "ohref: warning: %s: the frame drew no triangle (nothing of the scene is in view: check the camera, near and far)\n",
                     job.path.c_str());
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

class RenderCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        CLI::App* render = app.add_subcommand("render", "Render a job's frame into an EXR (every buffer as a layer) and a PNG");
        RenderOptions& ro = options_;
        addRenderOptions(*render, ro);
        render->add_option("-o,--output", ro.exrOut, "Output EXR (default: ohref.exr)");
        render->add_option("--png", ro.pngOut, "Output PNG of the final image (default: the EXR's name with .png)");
        render->add_flag("--stats", ro.stats, "Print each pass's wall time");
        render->add_flag("--quiet", ro.quiet, "Print nothing but errors");
        render->add_option("--aov", ro.aovs, "Buffers (EXR layers) to write, comma-separated (default: all)")->delimiter(',');
        render->add_option("--passes-sheet", ro.passesSheet, "Also write a labelled PNG of every pass's buffer side by side");
        render->add_option("--max-memory", ro.maxMemory, "Refuse a job whose estimated peak memory is above this (16G, 512M; default: 3/4 of RAM)");
        render->add_option("--frames", ro.frames, "A:B[:STEP]: render frames A..B of the job's animation, one file each (-o with %04d)");
        render->add_option("--fps", ro.fps, "Frames per second of --frames (default 24): frame f is at t = f/fps");
        render->add_option("--poses", ro.poses, "With --frames: a pose stream (JSON Lines of timestamped PoseFrames); frame f uses the latest not after f/fps");
        render->add_flag("--poses-hold-last", ro.posesHoldLast, "With --poses: hold the last pose over gaps and skip lines out of order (warnings), not exit 2");
        render->add_flag("--resume", ro.resume, "With --frames: skip frames whose EXR and PNG exist");
        CLI::Option* renderShard = render->add_option("--shard", ro.shard, "With --frames: render share I/N (0-based) of the frames, or `auto`");
        render->add_option("--shard-count", ro.shardCount, "N for --shard auto in a Kubernetes indexed Job")->check(CLI::PositiveNumber)->needs(renderShard);
        render->add_option("--from", ro.from, "Run the frame from this pass on (ohref passes lists them), from --inputs");
        render->add_option("--inputs", ro.inputsFile, "EXR holding the buffers --from's passes read (layers named as ohref names them)");
        render->add_option("--input", ro.inputSpecs, "BUFFER=FILE[:LAYER]: use this buffer instead of the reference's (repeatable)");
        return render;
    }
    int run() override { return commandRender(options_); }

  private:
    RenderOptions options_;
};

}  // namespace

std::unique_ptr<Command> renderCommand() { return std::make_unique<RenderCommand>(); }

}  // namespace ohref::ref
