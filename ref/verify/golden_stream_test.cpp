// ref/verify/golden_stream_test.cpp: pose stream scenes of the golden set (docs/golden.md "Pose
// stream scenes"): the manifest keys, and a check that renders the frame's line of the stream
// bit for bit as the same PoseFrame given as a pose file renders.
#include "ref/verify/golden.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/pose/cpu_phase.h"
#include "ref/pose/pose_file.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>

namespace ohref::ref {
namespace {

namespace fs = std::filesystem;

constexpr const char* kJob = R"({ "output": { "width": 64, "height": 36 }, "quality": "medium", "pose": { "clips": [] } })";

TEST(GoldenStreamManifest, KeysRoundTripAndAreChecked) {
    GoldenManifest m;
    m.scenes.push_back({"plain", "jobs/a.json", false, {}});
    GoldenScene s{"stream", "jobs/a.json", false, {}};
    s.poses = "poses/a.jsonl";
    s.frame = 7;
    s.fps = 30.0;
    s.posesHoldLast = true;
    m.scenes.push_back(s);
    const std::string text = goldenManifestToJson(m);
    EXPECT_EQ(text.find("\"poses\""), text.rfind("\"poses\""));  // written for the stream scene only
    const GoldenManifest back = parseGoldenManifest(text, "manifest.json");
    ASSERT_EQ(back.scenes.size(), 2u);
    EXPECT_TRUE(back.scenes[0].poses.empty());
    EXPECT_EQ(back.scenes[1].poses, "poses/a.jsonl");
    EXPECT_EQ(back.scenes[1].frame, 7);
    EXPECT_EQ(back.scenes[1].fps, 30.0);
    EXPECT_TRUE(back.scenes[1].posesHoldLast);
    EXPECT_EQ(goldenManifestToJson(back), text);

    const auto error = [](const std::string& text) {
        try {
            parseGoldenManifest(text, "m.json");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(error(R"({"scenes": [{"name": "a", "job": "j", "poses": "p.jsonl"}]})"),
              "m.json: /scenes/0: missing required key \"frame\" (the frame whose pose the stream gives)");
    EXPECT_EQ(error(R"({"scenes": [{"name": "a", "job": "j", "frame": 3}]})"),
              "m.json: /scenes/0/frame: needs \"poses\" (a pose stream scene's keys)");
    EXPECT_NE(error(R"({"scenes": [{"name": "a", "job": "j", "poses": "p.jsonl", "frame": 1, "fps": 0}]})").find("/scenes/0/fps"),
              std::string::npos);
    EXPECT_NE(error(R"({"scenes": [{"name": "a", "job": "j", "poses": "p.jsonl", "frame": -1}]})").find("/scenes/0/frame"),
              std::string::npos);
}

struct StreamGolden {
    fs::path root, dir;
    std::vector<std::string> poses;  // two PoseFrames of builtin:human (jaw 0.2 and 0.9), one line each
    StreamGolden() {
        root = fs::temp_directory_path() /
               ("ohref-golden-stream-" + std::to_string(::getpid()) + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
        dir = root / "checkout" / "golden";
        fs::remove_all(root);
        fs::create_directories(dir / "jobs");
        fs::create_directories(dir / "poses");
        writeFileAtomic((dir / "jobs" / "small.json").string(), kJob);
        const LoadResult human = loadScene("builtin:human");
        for (float jaw : {0.2f, 0.9f}) {
            PoseFrame pose = evaluatePose(human.scene, PoseDesc{}, "job.json");
            pose.morphWeights[24] = jaw;  // jawOpen
            poses.push_back(nlohmann::json::parse(poseToJson(pose, human.scene)).dump());
        }
    }
    ~StreamGolden() { fs::remove_all(root); }
    // `poses[k]` with its timestamp.
    std::string line(int k, double t) const {
        nlohmann::json j = nlohmann::json::parse(poses[k]);
        j["timestamp"] = t;
        return j.dump() + "\n";
    }
    void writeStream(const std::string& text) const { writeFileAtomic((dir / "poses" / "s.jsonl").string(), text); }
    GoldenOptions options() const {
        GoldenOptions o;
        o.goldenDir = dir.string();
        o.print = [](const std::string&) {};
        return o;
    }
};

// The stream scene (frame 1 at 10 fps: line 2, exactly at 0.1) has the hashes of the same
// PoseFrame rendered from a pose file; a stream whose frame-1 line changes is a mismatch; a gap
// is an InputError unless the scene holds the last pose.
TEST(GoldenStreamCheck, RendersTheFramesLineBitForBit) {
    const StreamGolden g;
    g.writeStream(g.line(0, 0.0) + g.line(1, 0.1));
    nlohmann::json poseFile = nlohmann::json::parse(g.poses[1]);
    writeFileAtomic((g.dir / "jobs" / "pose1.json").string(), poseFile.dump());
    writeFileAtomic((g.dir / "jobs" / "file.json").string(),
                    R"({ "output": { "width": 64, "height": 36 }, "quality": "medium", "pose": { "file": "pose1.json" } })");
    GoldenManifest m;
    m.scenes.push_back({"file", "jobs/file.json", false, {}});
    GoldenScene s{"stream", "jobs/small.json", false, {}};
    s.poses = "poses/s.jsonl";
    s.frame = 1;
    s.fps = 10.0;
    m.scenes.push_back(s);
    writeFileAtomic((g.dir / "manifest.json").string(), goldenManifestToJson(m));
    ASSERT_EQ(goldenUpdate(g.options()), 0);
    m = parseGoldenManifest(readFile((g.dir / "manifest.json").string()), "manifest.json");
    ASSERT_EQ(m.scenes.size(), 2u);
    EXPECT_FALSE(m.scenes[1].layers.empty());
    EXPECT_EQ(m.scenes[1].layers, m.scenes[0].layers);
    EXPECT_EQ(goldenCheck(g.options()), 0);

    // Frame 1 now takes line 1's pose (line 2 is after it): the frame differs.
    g.writeStream(g.line(0, 0.0) + g.line(1, 0.15));
    GoldenOptions only = g.options();
    only.scenes = {"stream"};
    // Frame 1 (t = 0.1): nothing arrived since frame 0: a gap.
    EXPECT_THROW(goldenCheck(only), InputError);
    g.writeStream(g.line(0, 0.05) + g.line(1, 0.15));
    const std::vector<GoldenSceneResult> r = goldenCheckScenes(only);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].status, GoldenStatus::Mismatch);
    EXPECT_FALSE(r[0].divergence.firstPass.empty());

    // Held: frame 1 of "0, 0.15" holds line 1; a frame before the first line stays an error.
    m.scenes[1].posesHoldLast = true;
    writeFileAtomic((g.dir / "manifest.json").string(), goldenManifestToJson(m));
    g.writeStream(g.line(1, 0.0) + g.line(0, 0.15));
    EXPECT_EQ(goldenCheck(only), 0);  // line 1 is poses[1]: the updated hashes
    g.writeStream(g.line(1, 0.2));
    EXPECT_THROW(goldenCheck(only), InputError);
}

// The committed set has a pose stream scene, and its stream is committed beside it.
TEST(GoldenStreamSet, CommittedStreamScenesHaveTheirStreams) {
    const fs::path golden = fs::path(OHREF_SHARED_DIR).parent_path().parent_path() / "golden";  // "<src>/../shared" -> "<src>"
    if (!fs::exists(golden / "manifest.json")) GTEST_SKIP() << "no " << (golden / "manifest.json");
    const GoldenManifest m = parseGoldenManifest(readFile((golden / "manifest.json").string()), "manifest.json");
    int streams = 0;
    for (const GoldenScene& s : m.scenes) {
        if (s.poses.empty()) continue;
        ++streams;
        EXPECT_TRUE(fs::is_regular_file(golden / s.poses)) << s.name << ": " << s.poses;
    }
    EXPECT_GE(streams, 1);
}

}  // namespace
}  // namespace ohref::ref
