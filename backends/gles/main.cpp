// backends/gles/main.cpp: the `ohref-gles` command line (docs/gles.md).
//
//   ohref-gles [JOB] [-o OUT.exr] [--png OUT.png] [--width W --height H] [--mode frame|ids]
//              [--check] [--bench N] [--quiet] [--snap-vertices] [--explicit-lod]
//              [--engine-textures] [--export-webgl DIR] [--check-ids CAPTURE.exr]
// Renders the job (the built-in default job without one) through GLES 3.0 on a headless EGL
// context and writes the EXR with ohref's layer and part names (ref::writeFrameExr), and the
// final image as PNG. --mode ids writes depth and triangle_id; with --check it also rasterizes the
// job with ohref and prints the agreement (ids_check.h), exit 1 when it fails. --bench N renders
// the frame N times after one warm-up and prints the median ms of each pass (glFinish between
// passes), writing nothing. --snap-vertices, --explicit-lod and --engine-textures are
// diagnostics (gles_frame.h GlesOptions). --export-webgl DIR writes what backends/webgl draws
// (webgl_export.h; with --mode ids the de-indexed streams) and creates no GL context;
// --check-ids CAPTURE.exr compares another renderer's triangle_id layer with ohref as --check does.
// --profile NAME|FILE makes ohref's side (the IBL maps it uploads, the rasterizer --check and
// --check-ids compare with) decide as that implementation does (docs/profiles.md); --probe OUT.json
// measures this GL's implementation profile and writes it (probe.h), or with --probe-from
// READBACK.json classifies another backend's probe read-backs (backends/webgl run.mjs --page probe.html),
// creating no GL context. Exit codes as ohref's: 2 bad input (ref::InputError), 3 a GL or EGL
// failure (GlError, the message names the call and the GL error) or any other internal error.
#include "backends/gles/egl_context.h"
#include "backends/gles/gles_frame.h"
#include "backends/gles/gpu_ibl.h"
#include "backends/gles/ids_check.h"
#include "backends/gles/probe.h"
#include "backends/gles/webgl_export.h"
#include "ref/pose/cpu_phase.h"
#include "ref/scene/environment.h"
#include "ref/io/error.h"
#include "ref/frame/frame_output.h"
#include "ref/frame/ibl_cache.h"
#include "ref/frame/profile.h"
#include "ref/io/atomic_file.h"
#include "ref/io/input_file.h"
#include "ref/scene/job.h"
#include "ref/io/output.h"
#include "ref/verify/id_agreement.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <span>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

namespace {

using namespace ohref;

struct Options {
    std::string job, exrOut = "ohref-gles.exr", pngOut, mode = "frame", exportWebgl, checkIds;
    std::string profile, probe, probeFrom, probeName = "probed";
    std::vector<std::string> poses;  // --pose [K=]FILE: a PoseFrame JSON in place of character K's pose
    int width = 0, height = 0, bench = 0;
    double minAgreement = ref::kVisibilityMinAgreement;
    bool check = false, quiet = false;
    gles::GlesOptions diagnostics;
};

ref::Job loadJobOption(const Options& o) {
    ref::Job job = o.job.empty() ? ref::defaultJob() : ref::loadJob(o.job);
    if (o.width > 0) job.width = o.width;
    if (o.height > 0) job.height = o.height;
    // As the character's pose.file: its morphWeights still apply. K (an index or a name) may be
    // left out for a job of one character.
    for (const std::string& spec : o.poses) {
        const std::size_t eq = spec.find('=');
        std::size_t k = 0;
        std::string file = spec;
        if (eq != std::string::npos && eq > 0 && (!job.characters.empty() || spec.substr(0, eq) == "0")) {
            k = ref::characterIndex(job, spec.substr(0, eq), "--pose");
            file = spec.substr(eq + 1);
        } else if (job.characters.size() > 1) {
            throw InputError("--pose " + spec + ": " + job.path + " has " + std::to_string(job.characters.size()) +
                                  " characters: give K=FILE, K its index or name (" + ref::characterKeys(job) + ")");
        }
        if (file.empty()) throw InputError("--pose " + spec + ": expected K=FILE");
        (job.characters.empty() ? job.pose : job.characters[k].pose).file = file;
    }
    ref::applyProfile(ref::commandProfile(job, o.profile));
    return job;
}

// --probe: measure (or, with --probe-from, classify another backend's read-backs) and write the profile.
int probe(const Options& o) {
    ref::probeOutput(o.probe);
    gles::ProbeReadback readback;
    std::string how;
    if (!o.probeFrom.empty()) {
        readback = gles::parseProbe(ref::readInputFile(o.probeFrom, ref::kMaxJsonFileBytes, "a JSON file"), o.probeFrom);
        how = "the WebGL runner's probe (backends/webgl/run.mjs --page probe.html)";
    } else {
        gles::EglContext context;
        readback = gles::runProbe();
        how = "ohref-gles --probe";
    }
    const ref::Profile profile = gles::classifyProbe(readback, o.probeName, how);
    ref::writeFileAtomic(o.probe, ref::profileToJson(profile));
    if (!o.quiet) std::printf("%sohref-gles: wrote %s\n", gles::describeProbe(readback, profile).c_str(), o.probe.c_str());
    return 0;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

int bench(const Options& o, const ref::Job& job, std::span<const ref::Scene> scene, gles::GlesRenderer& renderer,
          const gles::GpuIbl& ibl, const std::string& device) {
    std::map<std::string, std::vector<double>> perPass;
    std::vector<std::string> order;
    std::vector<double> totals;
    for (int i = -1; i < o.bench; ++i) {
        const ref::Frame frame = renderer.renderFrame(scene, job, &ibl);
        double passes = 0.0;
        if (i < 0) continue;  // warm-up
        for (const ref::PassTiming& t : frame.timings) {
            if (i == 0) order.push_back(t.pass);
            perPass[t.pass].push_back(t.ms);
            passes += t.ms;
        }
        totals.push_back(passes);
    }
    std::printf("ohref-gles bench: %s, %dx%d, %d frames, %s (median ms, glFinish after each pass, read-backs excluded)\n",
                job.scene.c_str(), job.width, job.height, o.bench, device.c_str());
    for (const std::string& pass : order) std::printf("  %-10s %8.2f\n", pass.c_str(), median(perPass[pass]));
    std::printf("  %-10s %8.2f\n", "frame", median(totals));
    return 0;
}

int run(const Options& o) {
    if (o.mode != "frame" && o.mode != "ids") throw InputError("--mode: " + o.mode + ": expected frame or ids");
    if (o.check && o.mode != "ids") throw InputError("--check: compares triangle IDs, so it needs --mode ids");
    if (!o.probeFrom.empty() && o.probe.empty()) throw InputError("--probe-from: needs --probe OUT.json to write the profile to");
    if (!o.probe.empty()) return probe(o);
    const ref::Job job = loadJobOption(o);
    ref::checkJobFiles(job);
    const ref::JobScenes loaded = ref::loadJobScenes(job);
    if (!o.quiet)
        for (const std::string& w : loaded.warnings) std::fprintf(stderr, "ohref-gles: warning: %s\n", w.c_str());
    if (!o.checkIds.empty()) {  // no GL: another renderer's IDs (backends/webgl) against ohref's
        int w = 0, h = 0;
        ref::internalSize(job.quality, job.width, job.height, w, h);
        const std::vector<std::uint32_t> ids = ref::readExrUintChannel(o.checkIds, "triangle_id");
        if (ids.size() != static_cast<std::size_t>(w) * h)
            throw InputError(o.checkIds + ": triangle_id has " + std::to_string(ids.size()) + " pixels, the job's internal size " +
                             std::to_string(w) + "x" + std::to_string(h) + " has " + std::to_string(w * h));
        const ref::Frame reference = ref::renderFrame(loaded.characters, job);
        const gles::IdsReport report = gles::compareIds(ref::rasterSources(reference), ids, w, h);
        const bool passes = report.agreement() >= o.minAgreement && report.disagreeOffEdge == 0;
        std::printf("ids check of %s %dx%d: %s: %s (at least %.4g %% and none off an edge)\n", o.checkIds.c_str(), w, h,
                    report.summary().c_str(), passes ? "pass" : "FAIL", 100.0 * o.minAgreement);
        for (const gles::IdsMismatch& m : report.firstOffEdge)
            std::printf("  off an edge: (%d, %d) ohref %u, capture %u\n", m.x, m.y, m.ohref, m.gles);
        return passes ? 0 : 1;
    }
    if (!o.exportWebgl.empty()) {  // no GL: the data the WebGL port draws (webgl_export.h)
        gles::exportWebgl(loaded.characters, job, o.exportWebgl, o.mode == "ids");
        if (!o.quiet) std::printf("ohref-gles: wrote %s/manifest.json and data.bin (%s)\n", o.exportWebgl.c_str(), o.mode.c_str());
        return 0;
    }
    gles::EglContext context;
    gles::GlesRenderer renderer(o.diagnostics);
    const bool ids = o.mode == "ids";
    if (ids) {
        const ref::Frame frame = renderer.renderIds(loaded.characters, job);
        ref::writeFrameExr(frame, job, o.exrOut, gles::glesAovs(frame, true));
        if (!o.quiet) std::printf("ohref-gles: wrote %s (%dx%d, %s)\n", o.exrOut.c_str(), frame.internalWidth, frame.internalHeight,
                                  context.renderer().c_str());
        if (!o.check) return 0;
        const ref::Frame reference = ref::renderFrame(loaded.characters, job);  // no IBL: IDs do not read it
        const gles::IdsReport report = gles::compareIds(ref::rasterSources(reference), {frame.buffers.visibility.triangle.begin(), frame.buffers.visibility.triangle.end()},
                                                        frame.internalWidth, frame.internalHeight);
        std::printf("ohref-gles ids check %dx%d: %s: %s\n", frame.internalWidth, frame.internalHeight, report.summary().c_str(),
                    report.passes() ? "pass" : "FAIL");
        for (const gles::IdsMismatch& m : report.firstOffEdge)
            std::printf("  off an edge: (%d, %d) ohref %u, gles %u\n", m.x, m.y, m.ohref, m.gles);
        return report.passes() ? 0 : 1;
    }
    const ref::EnvironmentImage env = ref::loadEnvironment(job.environment);
    const std::shared_ptr<const shading::IblMaps> maps = ref::iblForEnvironment(job.environment, env).maps;
    const gles::GpuIbl ibl = gles::uploadIbl(*maps);
    if (o.bench > 0) return bench(o, job, loaded.characters, renderer, ibl, context.renderer());
    const ref::Frame frame = renderer.renderFrame(loaded.characters, job, &ibl);
    const std::string png = o.pngOut.empty() ? std::filesystem::path(o.exrOut).replace_extension(".png").string() : o.pngOut;
    ref::writeFrameExr(frame, job, o.exrOut, gles::glesAovs(frame, false));
    ref::writePng(png, frame.buffers.finalImage);
    if (!o.quiet) {
        for (const ref::PassTiming& t : frame.timings) std::fprintf(stderr, "  %-10s %8.2f ms\n", t.pass.c_str(), t.ms);
        std::printf("ohref-gles: wrote %s and %s (%dx%d, %s)\n", o.exrOut.c_str(), png.c_str(), job.width, job.height,
                    context.renderer().c_str());
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"ohref-gles: the OpenHuman frame through OpenGL ES 3.0 (headless EGL), diffable with ohref"};
    Options o;
    app.add_option("job", o.job, "render job JSON (default: the built-in default job)");
    app.add_option("-o,--output", o.exrOut, "output EXR (ohref's layer and part names)");
    app.add_option("--png", o.pngOut, "output PNG of the final image (default: the EXR's name with .png)");
    app.add_option("--width", o.width, "canvas width (overrides the job)");
    app.add_option("--height", o.height, "canvas height (overrides the job)");
    app.add_option("--pose", o.poses,
                   "[K=]FILE: PoseFrame JSON (ohref pose, e.g. --poses FILE --frame N) to render in place of character K's pose "
                   "(K its index or name; repeatable; K may be left out for a job of one character)");
    app.add_option("--mode", o.mode, "frame (every pass) or ids (flat triangle IDs)");
    app.add_flag("--check", o.check, "with --mode ids: compare with ohref's rasterizer, exit 1 below 99.9 %");
    app.add_option("--bench", o.bench, "render N frames after a warm-up, print the median ms per pass");
    app.add_flag("--quiet", o.quiet, "print nothing but errors");
    app.add_option("--export-webgl", o.exportWebgl,
                   "write the job's draw data, textures, IBL and uniforms for backends/webgl into DIR (no GL), then exit");
    app.add_option("--check-ids", o.checkIds,
                   "compare CAPTURE.exr's triangle_id (source numbers, e.g. backends/webgl --mode ids) with ohref's rasterizer (no GL)");
    app.add_option("--min-agreement", o.minAgreement,
                   "with --check-ids: the share of covered pixels that must agree (default 0.999; docs/backends.md 5c for SwiftShader's)");
    app.add_flag("--snap-vertices", o.diagnostics.snapVertices,
                 "diagnostic: round window x, y to 1/256 pixel in the vertex shader, as ohref's setup does");
    app.add_option("--snap-steps", o.diagnostics.snapSteps,
                   "with --snap-vertices: grid steps per pixel (default 256; 16 reproduces SwiftShader's 4 sub-pixel bits)");
    app.add_flag("--explicit-lod", o.diagnostics.explicitLod,
                 "diagnostic: sample material textures at docs/algorithms.md 7.4's LOD from dFdx/dFdy (textureLod)");
    app.add_flag("--engine-textures", o.diagnostics.engineTextures,
                 "diagnostic: material textures as SRGB8/RGBA8 with glGenerateMipmap instead of ohref's float mips");
    app.add_option("--profile", o.profile,
                   "ohref's side decides as this implementation does: a built-in profile (reference, llvmpipe, swiftshader) or a profile file");
    app.add_option("--probe", o.probe, "measure this GL's implementation profile and write it to FILE.json, then exit");
    app.add_option("--probe-from", o.probeFrom, "with --probe: classify these probe read-backs (backends/webgl run.mjs --page probe.html) instead; no GL");
    app.add_option("--probe-name", o.probeName, "with --probe: the profile's name (default: probed)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : kExitBadInput;
    }
    try {
        return run(o);
    } catch (const InputError& e) {
        std::fprintf(stderr, "ohref-gles: %s\n", e.what());
        return kExitBadInput;
    } catch (const gles::GlError& e) {
        std::fprintf(stderr, "ohref-gles: GL failure: %s\n", e.what());
        return kExitInternal;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ohref-gles: internal error: %s\n", e.what());
        return kExitInternal;
    }
}
