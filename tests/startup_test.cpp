// tests/startup_test.cpp: what `ohref` loads, and `ohref bench`'s figures for CI.
//
// OpenImageIO lives in the plugin libohref_oiio.so (ref/io/image_library.h), loaded only by the
// operations that need it; `ohref` itself must not link it, and a render or an EXR diff must
// not load it. A missing plugin is exit 3 naming the file, only where it is needed.
#include "tests/support/run_ohref.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ohref {
namespace {

using ref::testing::TempDir;
using testing::RunResult;
using testing::readText;
using testing::runOhref;

// Sets an environment variable for the scope (the child processes inherit it).
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const std::string& value) : name_(name) { ::setenv(name, value.c_str(), 1); }
    ~ScopedEnv() { ::unsetenv(name_); }

  private:
    const char* name_;
};

// The dynamic loader's list of every library `ohref` needs, transitively (what ldd prints): run
// with LD_TRACE_LOADED_OBJECTS, ld.so lists them and exits before main.
TEST(Startup, OhrefNeedsNoOpenImageIO) {
    // Not through a shell, whose own loader would answer instead.
    const ScopedEnv trace("LD_TRACE_LOADED_OBJECTS", "1");
    const RunResult r = testing::runOhrefLimited({"--version"});
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("libOpenEXR"), std::string::npos) << "the list should name OpenEXR:\n" << r.output;
    EXPECT_EQ(r.output.find("libOpenImageIO"), std::string::npos)
        << "ohref links OpenImageIO again (only the plugin libohref_oiio.so may):\n" << r.output;
    EXPECT_EQ(r.output.find("libohref_oiio"), std::string::npos) << r.output;
}

// LD_DEBUG=files names every object the loader maps, dlopen'ed ones too: a render (EXR and PNG)
// and a diff of two EXRs never load the plugin; a diff of two PNGs does (the check can see it).
TEST(Startup, RenderAndExrDiffDoNotLoadThePlugin) {
    const TempDir dir;
    const std::string exr = dir.file("f.exr"), png = dir.file("f.png");
    RunResult render, exrDiff, pngDiff;
    {
        const ScopedEnv debug("LD_DEBUG", "files");  // not through a shell, whose own loading would be listed too
        render = testing::runOhrefLimited({"render", "--width", "48", "--height", "27", "--quiet", "-o", exr});
        exrDiff = testing::runOhrefLimited({"diff", exr, exr});
        pngDiff = testing::runOhrefLimited({"diff", png, png});
    }
    ASSERT_EQ(render.exitCode, 0) << render.output;
    EXPECT_NE(render.output.find("libOpenEXR"), std::string::npos) << "LD_DEBUG=files lists the libraries";
    EXPECT_EQ(render.output.find("libohref_oiio"), std::string::npos) << "render loaded the image plugin";
    EXPECT_EQ(render.output.find("libOpenImageIO"), std::string::npos);
    EXPECT_EQ(exrDiff.exitCode, 0);
    EXPECT_EQ(exrDiff.output.find("libohref_oiio"), std::string::npos) << "an EXR diff loaded the image plugin";
    EXPECT_EQ(pngDiff.exitCode, 0);
    EXPECT_NE(pngDiff.output.find("libohref_oiio.so"), std::string::npos) << "a PNG diff reads through the plugin";
}

// Without the plugin, what needs it fails with exit 3 naming the file; a render does not notice.
TEST(Startup, AMissingPluginIsExit3OnlyWhereItIsNeeded) {
    const TempDir dir;
    const std::string exr = dir.file("f.exr"), png = dir.file("f.png");
    const std::string missing = dir.file("gone/libohref_oiio.so");
    const ScopedEnv plugin("OHREF_IMAGE_LIBRARY", missing);
    const RunResult render = runOhref("render --width 32 --height 18 --quiet -o " + exr);
    ASSERT_EQ(render.exitCode, 0) << render.output;
    EXPECT_TRUE(std::filesystem::is_regular_file(png));
    const RunResult diff = runOhref("diff " + png + " " + png);
    EXPECT_EQ(diff.exitCode, 3) << diff.output;
    EXPECT_NE(diff.output.find(missing), std::string::npos) << diff.output;
    EXPECT_NE(diff.output.find("cannot load libohref_oiio.so"), std::string::npos) << diff.output;
}

// `bench --json` writes the medians it prints, every frame's times, the frames and threads asked
// for, the job and the build.
TEST(Startup, BenchJsonHoldsTheFigures) {
    const TempDir dir;
    const std::string json = dir.file("bench.json");
    const RunResult r = runOhref("bench --width 40 --height 24 --frames 3 --threads 2 --json " + json);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(readText(json));
    EXPECT_EQ(j.at("frames"), 3);
    EXPECT_EQ(j.at("threads"), 2);
    EXPECT_EQ(j.at("job").at("width"), 40);
    EXPECT_EQ(j.at("job").at("height"), 24);
    EXPECT_FALSE(j.at("ohref").at("version").get<std::string>().empty());
    EXPECT_FALSE(j.at("ohref").at("compiler").get<std::string>().empty());
    EXPECT_GE(j.at("machine").at("hardware_threads").get<int>(), 1);
    ASSERT_GE(j.at("passes").size(), 5u);
    bool raster = false;
    for (const auto& p : j.at("passes")) {
        EXPECT_EQ(p.at("ms").size(), 3u) << p.dump();
        const std::string name = p.at("name");
        raster = raster || name == "raster";
        // each pass's median is printed in the table, to two decimals
        char line[64];
        std::snprintf(line, sizeof line, "  %-10s %8.2f", name.c_str(), p.at("median_ms").get<double>());
        EXPECT_NE(r.output.find(line), std::string::npos) << line << "\n" << r.output;
    }
    EXPECT_TRUE(raster);
    EXPECT_EQ(j.at("frame").at("ms").size(), 3u);
}

// `bench --compare` against the same binary: both sides ran every pass, the process line is
// there, each ratio is a positive number, and the JSON holds one time per run and side.
TEST(Startup, BenchCompareAlternatesTwoBinaries) {
    const TempDir dir;
    const std::string json = dir.file("compare.json");
    const RunResult r =
        runOhref("bench --width 32 --height 18 --frames 2 --compare " + std::string(OHREF_BINARY) + " --json " + json);
    ASSERT_EQ(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find("ratio"), std::string::npos) << r.output;
    const nlohmann::json j = nlohmann::json::parse(readText(json));
    EXPECT_EQ(j.at("runs"), 2);
    bool process = false, frame = false;
    for (const auto& p : j.at("passes")) {
        process = process || p.at("name") == "process";
        frame = frame || p.at("name") == "frame";
        EXPECT_EQ(p.at("this_ms").size(), 2u) << p.dump();
        EXPECT_EQ(p.at("other_ms").size(), 2u) << p.dump();
        if (p.at("this_median_ms").get<double>() > 0) {
            EXPECT_GT(p.at("ratio").get<double>(), 0.0) << p.dump();
        }
    }
    EXPECT_TRUE(process);
    EXPECT_TRUE(frame);
    const RunResult bad = runOhref("bench --frames 1 --compare " + dir.file("nothing"));
    EXPECT_EQ(bad.exitCode, 2) << bad.output;
    EXPECT_NE(bad.output.find("not an executable file"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace ohref
