// ref/app/bench_command.cpp: `ohref bench` (docs/cli.md): the median wall time of each pass and
// of the whole frame over repeated renders of a job's frame; `--json FILE` also writes them with
// the machine and the build, and `--compare OTHER` times another ohref binary against this one
// (ref/app/bench_compare.h).
#include "ref/app/bench_compare.h"
#include "ref/app/commands.h"
#include "ref/app/options.h"
#include "ref/io/atomic_file.h"
#include "ref/io/stopwatch.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

namespace ohref::ref {
namespace {

const char* qualityText(Quality q) { return q == Quality::High ? "high" : q == Quality::Medium ? "medium" : "low"; }

// The CPU's model name as /proc/cpuinfo gives it ("" when there is none).
std::string cpuModel() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("model name", 0) == 0)
            if (const std::size_t colon = line.find(':'); colon != std::string::npos)
                return line.substr(line.find_first_not_of(" \t", colon + 1));
    return {};
}

std::uint64_t memoryBytes() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(size) : 0;
}

// The bench's figures as JSON (docs/cli.md "ohref bench --json").
nlohmann::ordered_json benchJson(const Job& job, int frames, int threads, const std::vector<std::string>& order,
                                 std::map<std::string, std::vector<double>>& perPass, const std::vector<double>& totals) {
    nlohmann::ordered_json j;
    j["ohref"] = {{"version", OHREF_VERSION},
                  {"build_type", OHREF_BUILD_TYPE},
                  {"compiler", OHREF_BUILD_COMPILER},
                  {"sanitize", OHREF_BUILD_SANITIZE}};
    j["machine"] = {{"cpu", cpuModel()},
                    {"hardware_threads", std::thread::hardware_concurrency()},
                    {"memory_bytes", memoryBytes()}};
    j["threads"] = threads;
    j["frames"] = frames;
    j["job"] = {{"scene", job.scene},
                {"environment", job.environment},
                {"width", job.width},
                {"height", job.height},
                {"quality", qualityText(job.quality)},
                {"supersample", job.supersample}};
    nlohmann::ordered_json passes = nlohmann::ordered_json::array();
    for (const std::string& pass : order)
        passes.push_back({{"name", pass}, {"median_ms", benchMedian(perPass[pass])}, {"ms", perPass[pass]}});
    j["passes"] = std::move(passes);
    j["frame"] = {{"median_ms", benchMedian(totals)}, {"ms", totals}};
    return j;
}

// `ohref bench`: renders the job's frame `frames` times after one warm-up and reports the
// median wall time of each pass and of the whole frame.
int commandBench(const RenderOptions& o, int frames, const std::string& jsonOut) {
    const Job job = jobWithSize(o);
    if (!jsonOut.empty()) checkOutputs({{"--json", jsonOut}});
    const JobScenes loaded = loadJobScene(job, true);
    const std::shared_ptr<const shading::IblMaps> ibl = loadIbl(job);
    std::map<std::string, std::vector<double>> perPass;
    std::vector<std::string> order;
    std::vector<double> totals;
    withThreads(o.threads, [&] {
        FrameScratch scratch;  // kept across the frames, as a render loop keeps its scratch
        for (int i = -1; i < frames; ++i) {
            const Stopwatch watch;
            Frame frame = renderFrame(loaded.characters, job, ibl.get(), scratch);
            const double ms = watch.ms();
            if (i >= 0) {  // after the warm-up
                totals.push_back(ms);
                for (const PassTiming& t : frame.timings) {
                    if (perPass[t.pass].empty() && i == 0) order.push_back(t.pass);
                    perPass[t.pass].push_back(t.ms);
                }
            }
            scratch.recycle(std::move(frame));
        }
    });
    const int threads = o.threads > 0 ? o.threads : tbb::this_task_arena::max_concurrency();
    std::printf("ohref bench: %s, %dx%d, %d frames, %s threads (median ms)\n", job.scene.c_str(), job.width, job.height,
                frames, o.threads > 0 ? std::to_string(o.threads).c_str() : "all");
    for (const std::string& pass : order) std::printf("  %-10s %8.2f\n", pass.c_str(), benchMedian(perPass[pass]));
    std::printf("  %-10s %8.2f\n", "frame", benchMedian(totals));
    if (!jsonOut.empty()) writeFileAtomic(jsonOut, benchJson(job, frames, threads, order, perPass, totals).dump(2) + "\n");
    return 0;
}

class BenchCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        CLI::App* bench = app.add_subcommand("bench", "Render a job's frame repeatedly and report median ms per pass");
        addRenderOptions(*bench, options_);
        bench->add_option("--frames", frames_,
                          "Timed frames after one warm-up (default 5); with --compare, the runs of each binary")
            ->check(CLI::Range(1, 1000));
        bench->add_option("--json", json_, "Also write the medians, each frame's times, the machine and the build as JSON");
        bench->add_option("--compare", compare_,
                          "Time another ohref binary against this one, alternating runs (each `bench --frames 1 --json`)");
        return bench;
    }
    int run() override {
        if (!compare_.empty()) return commandBenchCompare(options_, frames_, compare_, json_);
        return commandBench(options_, frames_, json_);
    }

  private:
    RenderOptions options_;
    int frames_ = 5;
    std::string json_;
    std::string compare_;
};

}  // namespace

double benchMedian(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::unique_ptr<Command> benchCommand() { return std::make_unique<BenchCommand>(); }

}  // namespace ohref::ref
