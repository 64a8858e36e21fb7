// tests/memory_plan_test.cpp: `ohref render`'s memory plan (ref/frame/memory_plan.h) against the
// operating system's peak resident size of the same process (wait4's ru_maxrss, what
// /usr/bin/time -v reports): within 25 % for several sizes, presets and supersampling; a job
// above --max-memory is refused before rendering; sizes parse.
#include "ref/io/error.h"
#include "ref/frame/memory_plan.h"
#include "tests/support/test_temp_dir.h"
#include "tests/support/run_ohref.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>


#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

using testing::TempDir;

struct Child {
    int exitCode = -1;
    std::uint64_t peakBytes = 0;
    std::string output;
};

// Runs ohref with `args` (no shell, so the peak is ohref's own) and returns its ru_maxrss.
Child runMeasured(const std::vector<std::string>& args, const std::string& log) {
    const pid_t pid = ohref::testing::startOhref(args, log);
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    Child c;
    c.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    c.peakBytes = static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;
    c.output = ohref::testing::readText(log);
    return c;
}

// The "estimated peak" line of --stats, in bytes.
double estimateOf(const std::string& output) {
    const std::size_t at = output.find("estimated peak");
    if (at == std::string::npos) return -1.0;
    std::istringstream line(output.substr(at + std::string("estimated peak").size()));
    double value = 0.0;
    std::string unit;
    line >> value >> unit;
    return value * (unit == "GiB" ? 1024.0 * 1024.0 * 1024.0 : 1024.0 * 1024.0);
}

TEST(MemoryPlan, EstimateIsWithinAQuarterOfTheMeasuredPeak) {
    TempDir dir("ohref_memory");
    const std::vector<std::vector<std::string>> cases = {
        {"--width", "1280", "--height", "720"},
        {"--width", "1280", "--height", "720", "--quality", "low"},
        {"--width", "1280", "--height", "720", "--quality", "medium"},
        {"--width", "480", "--height", "270", "--supersample", "3"},
    };
    for (const auto& extra : cases) {
        std::vector<std::string> args{"render", "-o", dir.file("out.exr"), "--stats"};
        args.insert(args.end(), extra.begin(), extra.end());
        const Child c = runMeasured(args, dir.file("log.txt"));
        ASSERT_EQ(c.exitCode, 0) << c.output;
        const double estimate = estimateOf(c.output);
        ASSERT_GT(estimate, 0.0) << c.output;
        const double peak = static_cast<double>(c.peakBytes);
        EXPECT_NEAR(estimate, peak, 0.25 * peak) << extra[1] << "x" << extra[3] << (extra.size() > 4 ? " " + extra[5] : "") << "\n"
                                                 << c.output;
    }
}

TEST(MemoryPlan, AJobAboveTheLimitIsRefusedBeforeRendering) {
    TempDir dir("ohref_memory");
    const Child c = runMeasured({"render", "--width", "3840", "--height", "2160", "--max-memory", "200M", "-o", dir.file("out.exr")},
                                dir.file("log.txt"));
    EXPECT_EQ(c.exitCode, 2) << c.output;
    EXPECT_NE(c.output.find("at its peak, above --max-memory 200.0 MiB"), std::string::npos) << c.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.exr")));
    EXPECT_LT(c.peakBytes, 400ull << 20) << "it refused before allocating the 4K frame";
}

TEST(MemoryPlan, SizesParse) {
    EXPECT_EQ(parseByteSize("16G"), 16ull << 30);
    EXPECT_EQ(parseByteSize("1.5GiB"), 3ull << 29);
    EXPECT_EQ(parseByteSize("512M"), 512ull << 20);
    EXPECT_EQ(parseByteSize("512mb"), 512ull << 20);
    EXPECT_EQ(parseByteSize("800000000"), 800000000ull);
    for (const char* bad : {"", "G", "-1G", "12Q", "1e400", "nan"}) EXPECT_THROW(parseByteSize(bad), InputError) << bad;
    EXPECT_EQ(formatBytes(3ull << 29), "1.50 GiB");
    EXPECT_GT(defaultMemoryLimit(), 0u);
    EXPECT_EQ(defaultMemoryLimit(), physicalMemoryBytes() / 4 * 3);
}

}  // namespace
}  // namespace ohref::ref
