// ref/app/diff_command.cpp: `ohref diff TEST REFERENCE` (docs/diff.md, docs/cli.md): two images
// (EXR layers, PNG, ...) or two posed vertex files compared within tolerances; exit 0 within
// them, 1 not (or a layer of the reference missing from the test), 2 trouble.
#include "ref/app/commands.h"
#include "ref/app/options.h"
#include "ref/io/error.h"
#include "ref/pose/posed_vertices.h"
#include "ref/verify/diff.h"
#include "ref/verify/html_report.h"
#include "ref/verify/posed_diff.h"

#include <CLI/CLI.hpp>

namespace ohref::ref {
namespace {

class DiffCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        DiffOptions& diffOptions = options_;
        CLI::App* diff = app.add_subcommand("diff", "Compare a test image (EXR layers, PNG, ...) with a reference: exit 0 within tolerance, 1 not, 2 trouble");
        diff->add_option("test", diffOptions.test, "Test image")->required();
        diff->add_option("reference", diffOptions.reference, "Reference image")->required();
        diff->add_option("--layer", diffOptions.layers,
                         "Layer to compare (repeatable; `all`: every layer of the reference, the default); a chosen layer the test lacks fails");
        diff->add_flag("--allow-missing", diffOptions.allowMissing,
                       "Skip (and report) the reference's layers that the test lacks instead of failing");
        diff->add_flag("--raw", diffOptions.raw, "Compare HDR layers as stored, not after ACES + gamma");
        diff->add_option("--ulp", diffOptions.ulp, "Half-float layers: accept up to N half steps")->check(CLI::Range(0, 1 << 15));
        diff->add_option("--shift", diffOptions.shift, "Accept a pixel matched within N pixels in the other image")->check(CLI::Range(0, 64));
        diff->add_option("--fail", diffOptions.fail, "Per-channel absolute error above which a pixel fails (default: exact)");
        diff->add_option("--warn", diffOptions.warn, "Per-channel absolute error to report the share of");
        diff->add_option("--allowed-fail-share", diffOptions.allowedFailShare, "Share of failing pixels a layer may have")->check(CLI::Range(0.0, 1.0));
        diff->add_option("--tolerances", diffOptions.tolerancesFile, "Tolerance file (JSON, per layer; docs/diff.md)");
        diff->add_option("--heatmap", diffOptions.heatmapPng, "Write a heatmap PNG of the error");
        diff->add_option("--json", diffOptions.jsonOut, "Write every metric as JSON");
        diff->add_option("--html", diffOptions.htmlDir,
                         "Write the web page report into DIR (index.html, images, pixel data; opens from file://)");
        diff->add_option("--flip-ppd", diffOptions.flipPpd, "FLIP pixels per degree (default 67.0206, NVIDIA's)");
        return diff;
    }
    int run() override {
        const DiffOptions& diffOptions = options_;
        // The outputs before the images are read and compared (docs/cli.md "Outputs"); with
        // several layers the heatmaps are "<stem>.<layer><ext>" beside --heatmap's path.
        checkOutputs({{"--heatmap", diffOptions.heatmapPng}, {"--json", diffOptions.jsonOut}},
                     {{"test", diffOptions.test}, {"reference", diffOptions.reference}});
        if (!diffOptions.htmlDir.empty()) checkHtmlReportDir("--html", diffOptions.htmlDir);
        const bool testPosed = isPosedVertexFile(diffOptions.test), refPosed = isPosedVertexFile(diffOptions.reference);
        if (testPosed != refPosed)
            throw InputError((testPosed ? diffOptions.reference : diffOptions.test) +
                             ": is not a posed vertex file, but the other is; diff compares two of a kind");
        return testPosed ? runPosedDiff(diffOptions) : runDiff(diffOptions);
    }

  private:
    DiffOptions options_;
};

}  // namespace

std::unique_ptr<Command> diffCommand() { return std::make_unique<DiffCommand>(); }

}  // namespace ohref::ref
