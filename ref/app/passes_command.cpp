// ref/app/passes_command.cpp: `ohref passes` (the job's passes with the buffers each reads and
// writes) and `ohref pass NAME` (one pass or group on given buffers); their core is
// ref/app/pass_command.h (docs/passes.md, docs/cli.md).
#include "ref/frame/pass_table.h"
#include "ref/app/commands.h"
#include "ref/app/options.h"
#include "ref/app/pass_command.h"
#include "ref/frame/frame_output.h"
#include "ref/frame/pass_inputs.h"
#include "ref/io/text.h"
#include "ref/pose/posed_vertices.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

namespace ohref::ref {
namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

// `ohref pass NAME`: one pass (or a kPasses group) on given buffers; its outputs under render's
// names (the skinning pass writes the posed vertex file).
int commandPass(const std::string& name, RenderOptions o) {
    const Job job = jobWithSize(o);
    const PassRun run = planPassRun(job, {name, false, o.inputSpecs, ""});
    const std::vector<std::string> outputs = run.outputs();
    const bool vertices = contains(outputs, std::string(bufferName(BufferId::PosedVertices)));
    if (o.exrOut.empty()) o.exrOut = vertices ? "posed_vertices.ohpv" : name + ".exr";
    std::vector<FileOption> inputs;
    for (const std::string& spec : o.inputSpecs) inputs.push_back({"--input", parseInputSpec(spec).file});
    checkOutputs({{"-o", o.exrOut}}, inputs);
    const JobScenes loaded = loadJobScene(job, o.quiet);
    if (!o.quiet) std::fprintf(stderr, "ohref: pass %s: %s\n", name.c_str(), run.describe().c_str());
    Frame frame;
    std::shared_ptr<const shading::IblMaps> ibl;
    withThreads(o.threads, [&] {
        if (run.runs(passName(PassId::Forward))) ibl = loadIbl(job);
        frame = runFrame(loaded.characters, job, ibl.get(), {run.first, run.last, &run.given, {}});
    });
    if (vertices) {
        writePosedVertices(o.exrOut, posedVertices(frame.cpu.posed));
    } else {
        writeFrameExr(frame, job, o.exrOut, outputs, {{"ohref:pass", name}});
    }
    if (o.stats) printStats(frame);
    if (!o.quiet) std::printf("ohref: wrote %s (%s)\n", o.exrOut.c_str(), joinNames(outputs).c_str());
    return 0;
}

class PassesCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        CLI::App* passesCmd = app.add_subcommand("passes", "List the job's passes with the buffers each reads and writes");
        addRenderOptions(*passesCmd, options_);
        passesCmd->add_flag("--json", json_, "As JSON");
        return passesCmd;
    }
    int run() override {
        std::fputs(describePasses(jobWithSize(options_), json_).c_str(), stdout);
        return 0;
    }

  private:
    RenderOptions options_;
    bool json_ = false;
};

class PassCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        RenderOptions& ro = options_;
        CLI::App* passCmd = app.add_subcommand("pass", "Run one pass (or a group: sss, bloom) on given input buffers");
        passCmd->add_option("name", name_, "Pass name (ohref passes lists them)")->required();
        addRenderOptions(*passCmd, ro);
        passCmd->add_option("--input", ro.inputSpecs, "BUFFER=FILE[:LAYER]: an input buffer (repeatable; the others are the reference's)");
        passCmd->add_option("-o,--output", ro.exrOut, "Output EXR of the pass's buffers (the skinning pass: a posed vertex file)");
        passCmd->add_flag("--stats", ro.stats, "Print the wall time of what ran");
        passCmd->add_flag("--quiet", ro.quiet, "Print nothing but errors");
        return passCmd;
    }
    int run() override { return commandPass(name_, options_); }

  private:
    RenderOptions options_;
    std::string name_;
};

}  // namespace

std::unique_ptr<Command> passesCommand() { return std::make_unique<PassesCommand>(); }
std::unique_ptr<Command> passCommand() { return std::make_unique<PassCommand>(); }

}  // namespace ohref::ref
