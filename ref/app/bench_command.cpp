// ref/app/bench_command.cpp: `ohref bench` (docs/cli.md): the median wall time of each pass and
// of the whole frame over repeated renders of a job's frame.
#include "ref/app/commands.h"
#include "ref/app/options.h"
#include "ref/io/stopwatch.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

// `ohref bench`: renders the job's frame `frames` times after one warm-up and reports the
// median wall time of each pass and of the whole frame.
int commandBench(const RenderOptions& o, int frames) {
    const Job job = jobWithSize(o);
    const LoadResult loaded = loadScene(job);
    const std::shared_ptr<const shading::IblMaps> ibl = loadIbl(job);
    std::map<std::string, std::vector<double>> perPass;
    std::vector<std::string> order;
    std::vector<double> totals;
    withThreads(o.threads, [&] {
        for (int i = -1; i < frames; ++i) {
            const Stopwatch watch;
            const Frame frame = renderFrame(loaded.scene, job, ibl.get());
            const double ms = watch.ms();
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


class BenchCommand final : public Command {
  public:
    CLI::App* addTo(CLI::App& app) override {
        CLI::App* bench = app.add_subcommand("bench", "Render a job's frame repeatedly and report median ms per pass");
        addRenderOptions(*bench, options_);
        bench->add_option("--frames", frames_, "Timed frames after one warm-up (default 5)")->check(CLI::Range(1, 1000));
        return bench;
    }
    int run() override { return commandBench(options_, frames_); }

  private:
    RenderOptions options_;
    int frames_ = 5;
};

}  // namespace

std::unique_ptr<Command> benchCommand() { return std::make_unique<BenchCommand>(); }

}  // namespace ohref::ref
