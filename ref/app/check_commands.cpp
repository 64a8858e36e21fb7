// ref/app/check_commands.cpp: the commands that check a rendered frame against Embree
// (docs/cli.md): `ohref check-visibility` (the triangle-ID buffer against camera rays) and
// `ohref check-shadows` (the shadow map's hard term against shadow rays).
#include "ref/frame/pass_table.h"
#include "ref/app/commands.h"
#include "ref/app/options.h"
#include "ref/io/stopwatch.h"
#include "ref/verify/embree/shadow_check.h"
#include "ref/verify/embree/visibility_check.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <string>

namespace ohref::ref {
namespace {

// The checks' common part: renders the job's frame (no IBL: visibility and shadows do not read it)
// and times `check(frame)`, both with the requested threads.
template <class Check>
auto renderAndCheck(const RenderOptions& o, const Job& job, std::span<const Scene> scene, Frame& frame, double& checkMs, Check&& check) {
    decltype(check(frame)) report;
    withThreads(o.threads, [&] {
        frame = renderFrame(scene, job);
        checkMs = timeMs([&] { report = check(frame); });
    });
    return report;
}

// What the check's summary names: the job's scene, or its characters' ("2 characters: builtin:human, head.glb").
std::string scenesLabel(const Job& job) {
    if (job.characters.empty()) return job.scene;
    std::string out = std::to_string(job.characters.size()) + " characters:";
    for (std::size_t c = 0; c < job.characters.size(); ++c) out += (c ? ", " : " ") + job.characters[c].scene;
    return out;
}

// `ohref check-visibility`: renders the job's frame and compares its triangle-ID buffer with
// Embree's camera rays (ref/verify/embree/visibility_check.h). Exit 0 when it passes, 1 when it does not.
int commandCheckVisibility(const RenderOptions& o) {
    const Job job = jobWithSize(o);
    const JobScenes loaded = loadJobScene(job, false);
    const std::span<const Scene> scene = loaded.characters;
    Frame frame;
    double checkMs = 0.0;
    const VisibilityReport r = renderAndCheck(o, job, scene, frame, checkMs,
                                              [&](const Frame& f) { return checkVisibility(scene, job, f); });
    const auto source = [](std::uint32_t s) { return s == raster::kNoTriangle ? std::string("none") : std::to_string(s); };
    std::printf("ohref check-visibility: %s, %dx%d (Embree check %.1f ms)\n", scenesLabel(job).c_str(), job.width, job.height, checkMs);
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
    const JobScenes loaded = loadJobScene(job, false);
    const std::span<const Scene> scene = loaded.characters;
    Frame frame;
    double checkMs = 0.0;
    const ShadowCheckReport r = renderAndCheck(o, job, scene, frame, checkMs, [&](const Frame& f) {
        return checkShadows(scene, f, f.buffers.shadowFit, f.buffers.shadowMap);
    });
    double shadowMs = 0.0;
    for (const PassTiming& t : frame.timings)
        if (t.pass == groupName(GroupId::Shadow)) shadowMs = t.ms;
    const auto count = [](std::uint64_t n) { return static_cast<unsigned long long>(n); };
    const int size = frame.buffers.shadowMap.size;
    std::printf("ohref check-shadows: %s, %dx%d, shadow map %dx%d, r = %.4f (shadow pass %.1f ms, Embree check %.1f ms)\n",
                scenesLabel(job).c_str(), job.width, job.height, size, size, frame.buffers.shadowFit.radius, shadowMs, checkMs);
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

class CheckVisibilityCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        CLI::App* checkVis = app.add_subcommand(
            "check-visibility", "Compare the frame's triangle-ID buffer with Embree camera rays; print the agreement");
        addRenderOptions(*checkVis, options_);
        return checkVis;
    }
    int run() override { return commandCheckVisibility(options_); }

  private:
    RenderOptions options_;
};

class CheckShadowsCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        CLI::App* checkShadowsCmd = app.add_subcommand(
            "check-shadows", "Compare the shadow map's hard term with Embree shadow rays; print the agreement");
        addRenderOptions(*checkShadowsCmd, options_);
        return checkShadowsCmd;
    }
    int run() override { return commandCheckShadows(options_); }

  private:
    RenderOptions options_;
};

}  // namespace

std::unique_ptr<Command> checkVisibilityCommand() { return std::make_unique<CheckVisibilityCommand>(); }
std::unique_ptr<Command> checkShadowsCommand() { return std::make_unique<CheckShadowsCommand>(); }

}  // namespace ohref::ref
