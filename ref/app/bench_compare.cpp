#include "ref/app/bench_compare.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/stopwatch.h"

#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

extern char** environ;

namespace ohref::ref {
namespace {

namespace fs = std::filesystem;

// One side of the comparison: its binary and every run's times.
struct Side {
    std::string binary;
    bool json = true;  // false: an ohref without `bench --json`, read from its printed table
    std::map<std::string, std::vector<double>> ms;  // pass (and "frame", "process") -> one value a run
    std::vector<std::string> order;
};

std::string slurp(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Runs `binary args` with stdout and stderr into files; returns the exit status (-1: a signal).
int spawn(const std::string& binary, const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> argv{const_cast<char*>(binary.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw InputError("--compare: cannot start " + binary + ": " + std::generic_category().message(rc));
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) throw InputError("--compare: waitpid: " + std::generic_category().message(errno));
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void add(Side& side, const std::string& pass, double ms) {
    std::vector<double>& v = side.ms[pass];
    if (v.empty()) side.order.push_back(pass);
    v.push_back(ms);
}

// The figures of one run: the JSON `bench --json` wrote, or the table an older ohref printed
// ("  <pass> <ms>" lines under the "ohref bench:" line).
void readRun(Side& side, const fs::path& json, const fs::path& out) {
    if (side.json) {
        const nlohmann::json j = nlohmann::json::parse(slurp(json));
        for (const auto& p : j.at("passes")) add(side, p.at("name").get<std::string>(), p.at("median_ms").get<double>());
        add(side, "frame", j.at("frame").at("median_ms").get<double>());
        return;
    }
    std::istringstream text(slurp(out));
    for (std::string line; std::getline(text, line);) {
        char name[64] = {};
        double ms = 0;
        if (line.rfind("  ", 0) == 0 && std::sscanf(line.c_str(), " %63s %lf", name, &ms) == 2) add(side, name, ms);
    }
}

void runOnce(Side& side, const std::vector<std::string>& benchArgs, const fs::path& dir, int run) {
    const fs::path json = dir / ("run" + std::to_string(run) + ".json"), out = dir / "stdout.txt", err = dir / "stderr.txt";
    std::vector<std::string> args = benchArgs;
    if (side.json) args.insert(args.end(), {"--json", json.string()});
    const Stopwatch watch;
    int status = spawn(side.binary, args, out, err);
    if (status == 2 && side.json && slurp(err).find("--json") != std::string::npos) {
        side.json = false;  // an ohref from before `bench --json`
        args.resize(benchArgs.size());
        status = spawn(side.binary, args, out, err);
    }
    const double ms = watch.ms();
    if (status != 0) {
        std::string tail = slurp(err);
        if (tail.size() > 800) tail = "..." + tail.substr(tail.size() - 800);
        throw InputError("--compare: " + side.binary + " bench exited with " +
                         (status < 0 ? std::string("a signal") : std::to_string(status)) + ": " + tail);
    }
    readRun(side, json, out);
    add(side, "process", ms);
}

std::vector<std::string> benchArguments(const RenderOptions& o) {
    std::vector<std::string> args{"bench"};
    if (!o.job.empty()) args.push_back(o.job);
    if (o.threads > 0) args.insert(args.end(), {"--threads", std::to_string(o.threads)});
    if (o.width > 0) args.insert(args.end(), {"--width", std::to_string(o.width)});
    if (o.height > 0) args.insert(args.end(), {"--height", std::to_string(o.height)});
    if (!o.quality.empty()) args.insert(args.end(), {"--quality", o.quality});
    if (o.supersample > 0) args.insert(args.end(), {"--supersample", std::to_string(o.supersample)});
    args.insert(args.end(), {"--frames", "1"});
    return args;
}

}  // namespace

int commandBenchCompare(const RenderOptions& o, int runs, const std::string& other, const std::string& jsonOut) {
    if (::access(other.c_str(), X_OK) != 0 || !fs::is_regular_file(other))
        throw InputError("--compare " + other + ": not an executable file");
    if (!jsonOut.empty()) checkOutputs({{"--json", jsonOut}});
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw InputError("--compare: cannot find this binary (/proc/self/exe): " + ec.message());
    std::string pattern = (fs::temp_directory_path() / "ohref-bench-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw InputError("--compare: cannot create a folder under " + fs::temp_directory_path().string());
    const fs::path dir = pattern;
    Side a, b;
    a.binary = self.string();
    b.binary = fs::absolute(other).string();
    const std::vector<std::string> args = benchArguments(o);
    try {
        for (int round = 0; round < runs; ++round) {
            // A B, B A, A B, ...: each binary first in every other round.
            Side& first = round % 2 == 0 ? a : b;
            Side& second = round % 2 == 0 ? b : a;
            runOnce(first, args, dir, 2 * round);
            runOnce(second, args, dir, 2 * round + 1);
        }
    } catch (...) {
        fs::remove_all(dir, ec);
        throw;
    }
    fs::remove_all(dir, ec);

    std::vector<std::string> order = a.order;
    for (const std::string& p : b.order)
        if (!a.ms.count(p)) order.push_back(p);  // a pass only the other binary has
    std::printf("ohref bench --compare: %d runs each, alternating (median ms; ratio = other / this)\n", runs);
    std::printf("  this:  %s\n  other: %s\n", a.binary.c_str(), b.binary.c_str());
    std::printf("  %-16s %10s %10s %8s\n", "pass", "this", "other", "ratio");
    nlohmann::ordered_json passes = nlohmann::ordered_json::array();
    for (const std::string& pass : order) {
        const bool inA = a.ms.count(pass), inB = b.ms.count(pass);
        const double ma = inA ? benchMedian(a.ms[pass]) : 0.0, mb = inB ? benchMedian(b.ms[pass]) : 0.0;
        const bool ratio = inA && inB && ma > 0.0;
        char textA[32] = "-", textB[32] = "-", ratioText[32] = "-";
        if (inA) std::snprintf(textA, sizeof textA, "%.2f", ma);
        if (inB) std::snprintf(textB, sizeof textB, "%.2f", mb);
        if (ratio) std::snprintf(ratioText, sizeof ratioText, "%.3f", mb / ma);
        std::printf("  %-16s %10s %10s %8s\n", pass.c_str(), textA, textB, ratioText);
        nlohmann::ordered_json p{{"name", pass}};
        p["this_ms"] = inA ? nlohmann::ordered_json(a.ms[pass]) : nlohmann::ordered_json(nullptr);
        p["other_ms"] = inB ? nlohmann::ordered_json(b.ms[pass]) : nlohmann::ordered_json(nullptr);
        p["this_median_ms"] = inA ? nlohmann::ordered_json(ma) : nlohmann::ordered_json(nullptr);
        p["other_median_ms"] = inB ? nlohmann::ordered_json(mb) : nlohmann::ordered_json(nullptr);
        p["ratio"] = ratio ? nlohmann::ordered_json(mb / ma) : nlohmann::ordered_json(nullptr);
        passes.push_back(std::move(p));
    }
    if (!jsonOut.empty()) {
        nlohmann::ordered_json j{{"this", a.binary}, {"other", b.binary}, {"runs", runs}, {"order", "ABBA"}};
        j["passes"] = std::move(passes);
        writeFileAtomic(jsonOut, j.dump(2) + "\n");
    }
    return 0;
}

}  // namespace ohref::ref
