#include "ref/verify/shard.h"
#include "tests/support/input_error.h"

#include "ref/io/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

using Env = std::map<std::string, std::string>;

// A GetEnv over a fixed map: the tests never touch the process environment.
GetEnv fakeEnv(const Env& env) {
    return [&env](const char* name) -> const char* {
        const auto it = env.find(name);
        return it == env.end() ? nullptr : it->second.c_str();
    };
}

using testutil::contains;
const auto errorOf = [](const auto& f) { return testutil::inputErrorOrEmpty(f); };

// for every count N and batch size k, each item is in exactly one shard (disjoint and
// covering), and round robin keeps the shards within one item of each other.
TEST(Shard, ShardsAreDisjointCoverAndBalanced) {
    for (int count : {1, 2, 3, 5, 14, 20}) {
        for (std::size_t items = 0; items <= 45; ++items) {
            std::vector<std::size_t> all(items);
            for (std::size_t i = 0; i < items; ++i) all[i] = i;
            std::vector<int> owners(items, 0);
            std::size_t smallest = items, largest = 0;
            for (int index = 0; index < count; ++index) {
                const std::vector<std::size_t> share = takeShard(all, Shard{index, count});
                for (std::size_t item : share) ++owners[item];
                smallest = std::min(smallest, share.size());
                largest = std::max(largest, share.size());
                EXPECT_TRUE(std::is_sorted(share.begin(), share.end())) << index << "/" << count;
            }
            for (std::size_t i = 0; i < items; ++i)
                EXPECT_EQ(owners[i], 1) << "item " << i << " of " << items << ", " << count << " shards";
            EXPECT_LE(largest - smallest, 1u) << items << " items, " << count << " shards";
        }
    }
}

// Round robin by position: shard I/N takes positions I, I+N, I+2N, ... whatever the items are.
TEST(Shard, TakesPositionsRoundRobin) {
    EXPECT_TRUE(inShard(0, Shard{0, 1}));
    EXPECT_TRUE(inShard(7, Shard{2, 5}));
    EXPECT_FALSE(inShard(7, Shard{1, 5}));
    const std::vector<int> frames = {100, 101, 102, 103, 104, 105, 106};
    EXPECT_EQ(takeShard(frames, Shard{1, 3}), (std::vector<int>{101, 104}));
    EXPECT_EQ(takeShard(frames, Shard{0, 3}), (std::vector<int>{100, 103, 106}));
    EXPECT_EQ(takeShard(frames, Shard{0, 1}), frames);
    EXPECT_TRUE(takeShard(std::vector<int>{1, 2}, Shard{4, 5}).empty());
}

// "I/N" with whole numbers, 0-based index.
TEST(Shard, ParsesIndexOverCount) {
    const Shard a = parseShard("0/1");
    EXPECT_EQ(a.index, 0);
    EXPECT_EQ(a.count, 1);
    const Shard b = parseShard("3/4");
    EXPECT_EQ(b.index, 3);
    EXPECT_EQ(b.count, 4);
    EXPECT_EQ(shardLabel(b), "3/4");
    // --shard-count agreeing with N is allowed.
    EXPECT_EQ(parseShard("2/5", 5).count, 5);
}

// Every malformed --shard is an InputError naming the option and the text.
TEST(Shard, RejectsMalformedText) {
    for (const std::string text : {"3/2", "2/2", "-1/2", "a/b", "1/0", "2", "", "1/2/3", " 1/2", "+1/2", "1/ 2", "1/2x",
                                   "0x1/2", "99999999999/2", "Auto"}) {
        const std::string error = errorOf([&] { parseShard(text); });
        EXPECT_TRUE(contains(error, "--shard " + text + ":")) << "\"" << text << "\": " << error;
    }
    EXPECT_TRUE(contains(errorOf([] { parseShard("1/0"); }), "at least 1"));
    EXPECT_TRUE(contains(errorOf([] { parseShard("3/2"); }), "0-based"));
    EXPECT_TRUE(contains(errorOf([] { parseShard("1/4", 3); }), "disagree"));
    EXPECT_TRUE(contains(errorOf([] { parseShard("1/4", -2); }), "--shard-count -2"));
}

// A Slurm array's task: index = ID − MIN, count = COUNT (here --array=5-8, task 7).
TEST(Shard, AutoFromSlurmArray) {
    const Env env = {{"SLURM_ARRAY_TASK_ID", "7"}, {"SLURM_ARRAY_TASK_MIN", "5"}, {"SLURM_ARRAY_TASK_MAX", "8"},
                     {"SLURM_ARRAY_TASK_COUNT", "4"}, {"SLURM_ARRAY_TASK_STEP", "1"}};
    const Shard s = parseShard("auto", 0, fakeEnv(env));
    EXPECT_EQ(s.index, 2);
    EXPECT_EQ(s.count, 4);
    EXPECT_EQ(parseShard("auto", 4, fakeEnv(env)).index, 2);
    EXPECT_TRUE(contains(errorOf([&] { parseShard("auto", 3, fakeEnv(env)); }), "disagree"));

    // MAX and STEP are optional; ID, MIN and COUNT are not.
    const Env plain = {{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_COUNT", "1"}};
    EXPECT_EQ(parseShard("auto", 0, fakeEnv(plain)).count, 1);
    const Env noCount = {{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_MIN", "0"}};
    EXPECT_TRUE(contains(errorOf([&] { parseShard("auto", 0, fakeEnv(noCount)); }), "SLURM_ARRAY_TASK_COUNT is not set"));
}

// Inconsistent Slurm variables are errors, never a guessed shard.
TEST(Shard, AutoRejectsInconsistentSlurmArrays) {
    const auto error = [](Env env) { return errorOf([&] { parseShard("auto", 0, fakeEnv(env)); }); };
    const Env base = {{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_COUNT", "4"}};
    Env outside = base;
    outside["SLURM_ARRAY_TASK_ID"] = "4";
    EXPECT_TRUE(contains(error(outside), "outside")) << error(outside);
    Env below = base;
    below["SLURM_ARRAY_TASK_MIN"] = "3";
    EXPECT_TRUE(contains(error(below), "outside")) << error(below);
    Env stepped = base;
    stepped["SLURM_ARRAY_TASK_STEP"] = "2";
    EXPECT_TRUE(contains(error(stepped), "step 1")) << error(stepped);
    Env listed = base;  // --array=0,2,5,9: MAX − MIN + 1 != COUNT
    listed["SLURM_ARRAY_TASK_MAX"] = "9";
    EXPECT_TRUE(contains(error(listed), "contiguous")) << error(listed);
    Env notNumber = base;
    notNumber["SLURM_ARRAY_TASK_ID"] = "2a";
    EXPECT_TRUE(contains(error(notNumber), "SLURM_ARRAY_TASK_ID=\"2a\"")) << error(notNumber);
}

// A Kubernetes indexed Job: the index from JOB_COMPLETION_INDEX, the count from --shard-count.
TEST(Shard, AutoFromIndexedJob) {
    const Env env = {{"JOB_COMPLETION_INDEX", "3"}};
    const Shard s = parseShard("auto", 4, fakeEnv(env));
    EXPECT_EQ(s.index, 3);
    EXPECT_EQ(s.count, 4);
    const std::string noCount = errorOf([&] { parseShard("auto", 0, fakeEnv(env)); });
    EXPECT_TRUE(contains(noCount, "--shard auto: JOB_COMPLETION_INDEX=3")) << noCount;
    EXPECT_TRUE(contains(noCount, "--shard-count")) << noCount;
    EXPECT_TRUE(contains(errorOf([&] { parseShard("auto", 3, fakeEnv(env)); }), "not below --shard-count 3"));
}

// With no batch variable (or only empty ones), auto fails and names every variable it looked for;
// with both kinds set it refuses to choose.
TEST(Shard, AutoWithoutOrWithBothEnginesFails) {
    const Env none;
    const std::string error = errorOf([&] { parseShard("auto", 4, fakeEnv(none)); });
    for (const char* var : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_COUNT", "JOB_COMPLETION_INDEX"})
        EXPECT_TRUE(contains(error, var)) << error;
    EXPECT_TRUE(contains(error, "--shard auto")) << error;
    const Env empty = {{"SLURM_ARRAY_TASK_ID", ""}, {"JOB_COMPLETION_INDEX", ""}};
    EXPECT_EQ(errorOf([&] { parseShard("auto", 4, fakeEnv(empty)); }), error);
    const Env both = {{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_COUNT", "2"},
                      {"JOB_COMPLETION_INDEX", "1"}};
    EXPECT_TRUE(contains(errorOf([&] { parseShard("auto", 2, fakeEnv(both)); }), "ambiguous"));
}

}  // namespace
}  // namespace ohref::ref
