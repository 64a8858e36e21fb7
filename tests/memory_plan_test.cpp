// tests/memory_plan_test.cpp: `ohref render`'s memory plan (ref/frame/memory_plan.h) against the
// operating system's peak resident size of the same process (wait4's ru_maxrss, what
// /usr/bin/time -v reports): within 25 % for several sizes, presets and supersampling; a job
// above --max-memory is refused before rendering; sizes parse; the sizes the plan asks the
// allocating code for are what it allocates, and the plan of the builtin character is fixed.
#include "raster/draw.h"
#include "raster/setup.h"
#include "ref/io/error.h"
#include "ref/frame/memory_plan.h"
#include "ref/scene/builtin/builtin_human.h"
#include "shading/cubemap.h"
#include "shading/ibl.h"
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

std::uint64_t heldBytes(const shading::CubeMap& cube) {
    std::uint64_t bytes = 0;
    for (const auto& face : cube.faces)
        for (const raster::Image<raster::Rgb32f>& level : face) bytes += level.pixels.size() * sizeof(raster::Rgb32f);
    return bytes;
}

// The plan's sizes come from beside the allocations (shading/cubemap.h, shading/ibl.h,
// raster/setup.h) and are the bytes those allocate.
TEST(MemoryPlan, SizesAreWhatTheAllocationsHold) {
    EXPECT_EQ(shading::cubeMapBytes(16, shading::fullMipLevels(16)), heldBytes(shading::makeCubeMap(16, shading::fullMipLevels(16))));
    EXPECT_EQ(shading::cubeMapBytes(8, 3), heldBytes(shading::makeCubeMap(8, 3)));

    shading::IblSizes small;
    small.environment = 16, small.irradiance = 4, small.prefiltered = 8, small.prefilteredLevels = 3, small.brdfLut = 8;
    small.sampleCount = 8;
    const shading::IblMaps maps = shading::buildIbl(raster::Image<raster::Rgb32f>(32, 16, raster::Rgb32f{0.5f, 0.5f, 0.5f}), small);
    EXPECT_EQ(shading::iblMapsBytes(small), heldBytes(maps.environment) + heldBytes(maps.irradiance) + heldBytes(maps.prefiltered) +
                                                maps.brdfLut.pixels.size() * sizeof(shading::Rg32f));
    EXPECT_EQ(shading::iblMapsBytes(), 28908008u);  // the default maps: 27.6 MiB

    // One triangle inside the viewport: one setup.
    const std::vector<glm::vec3> positions = {{-0.5f, -0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}, {0.0f, 0.5f, 0.0f}};
    const std::vector<std::uint32_t> indices = {0, 1, 2};
    const std::vector<raster::DrawCall> draws = {{positions, indices, raster::CullMode::None, false}};
    const raster::AssembledDraws assembled = raster::assembleDraws(draws, glm::mat4(1.0f), 64, 64);
    ASSERT_EQ(assembled.triangles.size(), 1u);
    EXPECT_EQ(raster::assembledTriangleBytes(1), assembled.triangles.size() * sizeof(raster::TriangleSetup));
}

// The plan of the builtin character at 1280×720, high, every pass, item by item (a baseline of 0).
TEST(MemoryPlan, TheBuiltinCharactersPlanIsFixed) {
    const Scene scene = builtinHuman();
    Job job;
    job.width = 1280;
    job.height = 720;
    const std::vector<PassDesc> passes = framePasses(job);
    std::vector<int> all(passes.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    const MemoryPlan plan = planMemory(std::span<const Scene>(&scene, 1), job, passes, all, 0);
    std::vector<std::pair<std::string, std::uint64_t>> items;
    for (const MemoryItem& i : plan.items) items.emplace_back(i.what, i.bytes);
    const std::vector<std::pair<std::string, std::uint64_t>> expected = {
        {"process, scene and environment (resident now)", 0},
        {"IBL maps", 28908008},
        {"material mip chains", 18175316},
        {"posed vertices", 809240},
        {"rasterized triangles", 9443040},
        {"frame buffers", 98166016},
        {"writing the EXR (conversions)", 49954816},
    };
    EXPECT_EQ(items, expected);
}

TEST(MemoryPlan, SizesParse) {
    EXPECT_EQ(parseByteSize("16G"), 16ull << 30);
    EXPECT_EQ(parseByteSize("1.5GiB"), 3ull << 29);
    EXPECT_EQ(parseByteSize("512M"), 512ull << 20);
    EXPECT_EQ(parseByteSize("512mb"), 512ull << 20);
    EXPECT_EQ(parseByteSize("800000000"), 800000000ull);
    for (const char* bad : {"", "G", "-1G", "12Q", "1e400", "nan"}) EXPECT_THROW(parseByteSize(bad), InputError) << bad;
    // Out of range is an error naming the option and the value, never a wrapped or zero limit.
    for (const char* big : {"18446744073709551615", "17179869184G", "99999999999999999999G", "16777216T"}) {
        try {
            parseByteSize(big);
            ADD_FAILURE() << big << " was accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(std::string("--max-memory ") + big + ": out of range"), std::string::npos) << e.what();
        }
    }
    EXPECT_EQ(parseByteSize("16777215T"), 16777215ull << 40);
    EXPECT_EQ(formatBytes(3ull << 29), "1.50 GiB");
    EXPECT_GT(defaultMemoryLimit(), 0u);
    EXPECT_EQ(defaultMemoryLimit(), physicalMemoryBytes() / 4 * 3);
}

}  // namespace
}  // namespace ohref::ref
