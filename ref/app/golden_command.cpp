// ref/app/golden_command.cpp: `ohref golden check|update|merge` (docs/golden.md, docs/cli.md):
// `check` renders every golden scene and compares bit for bit (optionally one shard of them),
// `update` re-renders and rewrites the set, `merge` combines the shards' reports, `list` prints
// the scenes for scripts.
#include "ref/app/commands.h"
#include "ref/app/options.h"
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/verify/golden.h"
#include "ref/verify/html_report.h"
#include "ref/verify/shard.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

// --report DIR|FILE.json, before any scene renders (docs/cli.md "Outputs"): the folder (created
// on a mismatch) can be made or written, and FILE.json can be written.
void checkReportOutputs(const std::string& report) {
    if (report.empty()) return;
    const std::filesystem::path path(report);
    if (path.extension() != ".json") return probeOutputFolder(report);
    const std::string folder = path.parent_path().empty() ? std::string(".") : path.parent_path().string();
    std::error_code ec;
    if (std::filesystem::is_directory(folder, ec)) return checkOutputs({{"--report", report}});
    try {
        probeOutputFolder(folder);
    } catch (const InputError& e) {
        throw InputError("--report " + report + ": " + e.what());
    }
}

class GoldenCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        CLI::App* golden = app.add_subcommand("golden", "The golden set: `check` renders every scene and compares bit for bit, `update` rewrites it, `merge` combines shard reports, `list` prints the scenes");
        golden->require_subcommand(1);
        check_ = golden->add_subcommand("check", "Render every golden scene and compare with the manifest");
        update_ = golden->add_subcommand("update", "Re-render and rewrite the manifest and references");
        for (CLI::App* cmd : {check_, update_}) {
            cmd->add_option("scene", options_.scenes, "Scene names (default: all)");
            cmd->add_option("--golden", options_.goldenDir, "Golden folder (default: golden)");
            cmd->add_option("--shared", options_.sharedDir, "The shared folder (default: <golden>/../../shared)");
        }
        check_->add_option("--report", options_.reportDir,
                           "Folder for a mismatching scene's EXR and JSON (and report.json), or FILE.json: the JSON report, mismatch files beside it");
        CLI::Option* shard = check_->add_option(
            "--shard", shard_, "Check shard I/N (0-based) of the scenes, or `auto` (Slurm array, Kubernetes indexed Job)");
        check_->add_option("--shard-count", shardCount_, "The shard count N for --shard auto in a Kubernetes indexed Job")
            ->check(CLI::PositiveNumber)
            ->needs(shard);
        list_ = golden->add_subcommand("list", "Print every scene of the manifest, one a line: name, job and (a pose stream scene's) poses, frame, fps, hold-last");
        list_->add_option("--golden", options_.goldenDir, "Golden folder (default: golden)");
        merge_ = golden->add_subcommand("merge", "Combine the JSON reports of `golden check --shard` into one verdict");
        merge_->add_option("reports", mergeFiles_, "The shards' reports (shard-*.json)")->required();
        for (CLI::App* cmd : {check_, merge_})
            cmd->add_option("--html", options_.htmlDir,
                            "Write the web page report into DIR (index.html, images, pixel data; opens from file://)");
        merge_->add_option("--golden", options_.goldenDir, "Golden folder of the references for --html (default: golden)");
        return golden;
    }
    int run() override {
        if (*check_) {
            if (!shard_.empty()) options_.shard = parseShard(shard_, shardCount_);
            checkReportOutputs(options_.reportDir);
            checkHtmlOutput();
            return goldenCheck(options_);
        }
        if (*list_) {
            // Tab-separated, for scripts (backends/gles/diff_golden.sh): paths relative to the golden folder.
            const std::string path = (std::filesystem::path(options_.goldenDir) / "manifest.json").string();
            for (const GoldenScene& s : parseGoldenManifest(readFile(path), path).scenes) {
                std::printf("%s\t%s", s.name.c_str(), s.job.c_str());
                if (!s.poses.empty())
                    std::printf("\t%s\t%d\t%.17g\t%s", s.poses.c_str(), s.frame, s.fps, s.posesHoldLast ? "hold-last" : "-");
                std::printf("\n");
            }
            return 0;
        }
        if (*merge_) {
            checkHtmlOutput();
            return goldenMerge(mergeFiles_, options_);
        }
        if (*update_) {
            // The manifest and the references are rewritten after every scene has rendered:
            // check first that they can be (a missing golden folder is left to the manifest's read).
            const std::filesystem::path golden(options_.goldenDir);
            std::error_code ec;
            if (std::filesystem::is_directory(golden, ec)) {
                checkOutputs({{"--golden", (golden / "manifest.json").string()}});
                probeOutputFolder((golden / "refs").string());
            }
            return goldenUpdate(options_);
        }
        return kExitBadInput;
    }

  private:
    // --html DIR before any scene renders; it is replaced whole, so it must not be --report's folder.
    void checkHtmlOutput() const {
        if (options_.htmlDir.empty()) return;
        checkHtmlReportDir("--html", options_.htmlDir);
        const auto normal = [](const std::string& p) {
            const std::filesystem::path n = std::filesystem::absolute(p).lexically_normal();
            return (n.has_filename() ? n : n.parent_path()).string();
        };
        if (!options_.reportDir.empty() && normal(options_.htmlDir) == normal(options_.reportDir))
            throw InputError("--html " + options_.htmlDir + ": is also --report's folder; give the web page report a folder of its own");
    }

    GoldenOptions options_;
    CLI::App* check_ = nullptr;
    CLI::App* update_ = nullptr;
    CLI::App* merge_ = nullptr;
    CLI::App* list_ = nullptr;
    std::string shard_;
    int shardCount_ = 0;
    std::vector<std::string> mergeFiles_;
};

}  // namespace

std::unique_ptr<Command> goldenCommand() { return std::make_unique<GoldenCommand>(); }

}  // namespace ohref::ref
