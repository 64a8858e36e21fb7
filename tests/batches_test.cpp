// tests/batches_test.cpp: docs/batches.md's Kubernetes indexed Job run as its pods run it: the
// manifest's own command under `sh -c`, with JOB_COMPLETION_INDEX set as the control plane sets
// it, once per completion index, on a small golden set made here; each run must take the shard
// of its index, and the merge of the reports must be the whole check. (The doc's Slurm lines run
// on a real one-node Slurm cluster in scripts/slurm-test.sh.)
#include "tests/support/run_ohref.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ohref {
namespace {

namespace fs = std::filesystem;
using testing::readText;

// The lines of `text`.
std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

std::string trimmed(const std::string& s) {
    const std::size_t first = s.find_first_not_of(' ');
    return first == std::string::npos ? std::string() : s.substr(first, s.find_last_not_of(' ') - first + 1);
}

std::size_t indentOf(const std::string& s) {
    const std::size_t first = s.find_first_not_of(' ');
    return first == std::string::npos ? s.size() : first;
}

// The first ```yaml block under the Markdown heading `heading` (empty when there is none).
std::vector<std::string> yamlBlock(const std::string& markdown, const std::string& heading) {
    std::vector<std::string> block;
    bool inSection = false, inBlock = false;
    for (const std::string& line : lines(markdown)) {
        if (line == heading) inSection = true;
        else if (inSection && !inBlock && line == "```yaml") inBlock = true;
        else if (inBlock && line == "```") break;
        else if (inBlock) block.push_back(line);
    }
    return block;
}

// A manifest's scalar `key: value` (the first one, at any depth), "" when absent.
std::string yamlValue(const std::vector<std::string>& yaml, const std::string& key) {
    for (const std::string& line : yaml)
        if (trimmed(line).rfind(key + ": ", 0) == 0) return trimmed(trimmed(line).substr(key.size() + 2));
    return {};
}

// The folded scalar (`- >-`) of a YAML list: its lines joined by one space, as YAML folds them.
std::string foldedItem(const std::vector<std::string>& yaml) {
    for (std::size_t i = 0; i < yaml.size(); ++i) {
        if (trimmed(yaml[i]) != "- >-") continue;
        std::string folded;
        for (std::size_t j = i + 1; j < yaml.size() && indentOf(yaml[j]) > indentOf(yaml[i]); ++j)
            folded += (folded.empty() ? "" : " ") + trimmed(yaml[j]);
        return folded;
    }
    return {};
}

// Replaces the one `from` in `text` with `to`; fails the test when `from` is not there exactly once.
void replaceOnce(std::string& text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << "the manifest's command no longer has '" << from << "': " << text;
    ASSERT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' twice in: " << text;
    text.replace(at, from.size(), to);
}

// docs/batches.md "Kubernetes indexed Job": `--shard auto --shard-count` with the Job's
// completions, and JOB_COMPLETION_INDEX = I, takes shard I of `completions`; the N reports merge
// into the verdict of all the scenes.
TEST(Batches, KubernetesIndexedJobTakesTheShardOfItsCompletionIndex) {
    const std::vector<std::string> yaml = yamlBlock(readText(std::string(OHREF_SOURCE_DIR) + "/docs/batches.md"), "### Kubernetes indexed Job");
    ASSERT_FALSE(yaml.empty()) << "docs/batches.md: no yaml block under '### Kubernetes indexed Job'";
    EXPECT_EQ(yamlValue(yaml, "completionMode"), "Indexed");
    const int completions = std::atoi(yamlValue(yaml, "completions").c_str());
    ASSERT_GE(completions, 2) << "completions: " << yamlValue(yaml, "completions");
    std::string command = foldedItem(yaml);
    ASSERT_EQ(command.rfind("ohref golden check ", 0), 0u) << command;
    // The doc's rule: --shard-count must equal completions.
    EXPECT_NE(command.find("--shard auto --shard-count " + std::to_string(completions) + " "), std::string::npos) << command;

    // A golden set of completions + 1 small scenes (so shard 0 holds two), made by `golden update`.
    ref::testing::TempDir dir("ohref_batches_k8s");
    const int scenes = completions + 1;
    fs::create_directories(dir.path() / "golden" / "jobs");
    fs::create_directories(dir.path() / "reports");  // the Job's volume
    nlohmann::json manifest = {{"scenes", nlohmann::json::array()}};
    for (int s = 0; s < scenes; ++s) {
        const std::string name = "scene" + std::to_string(s);
        std::ofstream(dir.path() / "golden" / "jobs" / (name + ".json"))
            << R"({"output": {"width": 16, "height": 9}, "quality": "low", "pose": {"time": )" << 0.25 * s << "}}";
        manifest["scenes"].push_back({{"name", name}, {"job", "jobs/" + name + ".json"}, {"needsShared", false}});
    }
    std::ofstream(dir.path() / "golden" / "manifest.json") << manifest.dump(2);
    const std::string golden = (dir.path() / "golden").string();
    const testing::RunResult update = testing::runOhref("golden update --golden " + golden);
    ASSERT_EQ(update.exitCode, 0) << update.output;

    // The pod's command, with this build's ohref, this golden set and this folder as the volume.
    replaceOnce(command, "ohref ", std::string(OHREF_BINARY) + " ");
    replaceOnce(command, "--golden /src/golden ", "--golden " + golden + " ");
    replaceOnce(command, "/reports/", (dir.path() / "reports").string() + "/");
    std::vector<std::string> reports;
    for (int index = 0; index < completions; ++index) {
        const std::string log = dir.file("pod-" + std::to_string(index) + ".log");
        const std::string pod = "JOB_COMPLETION_INDEX=" + std::to_string(index) + " sh -c '" + command + "' > " + log + " 2>&1";
        const int status = std::system(pod.c_str());
        ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << pod << "\n" << readText(log);

        const std::string report = dir.file("reports/shard-" + std::to_string(index) + ".json");
        const nlohmann::json j = nlohmann::json::parse(readText(report), nullptr, false);
        ASSERT_TRUE(j.is_object()) << report << ": " << readText(report);
        EXPECT_EQ(j["shard"]["index"], index) << report;
        EXPECT_EQ(j["shard"]["count"], completions) << report;
        std::vector<std::string> expected, taken;
        for (int s = index; s < scenes; s += completions) expected.push_back("scene" + std::to_string(s));
        for (const nlohmann::json& scene : j["scenes"]) taken.push_back(scene["name"]);
        EXPECT_EQ(taken, expected) << "pod " << index << "'s scenes (round robin over the manifest)";
        reports.push_back(report);
    }

    std::string mergeArgs = "golden merge";
    for (const std::string& r : reports) mergeArgs += " " + r;
    const testing::RunResult merged = testing::runOhref(mergeArgs);
    EXPECT_EQ(merged.exitCode, 0) << merged.output;
    EXPECT_NE(merged.output.find("golden: " + std::to_string(scenes) + " match, 0 differ, 0 skipped"), std::string::npos)
        << merged.output;
}

}  // namespace
}  // namespace ohref
