#include "ref/verify/shard.h"

#include "ref/io/error.h"

#include <charconv>
#include <cstdlib>
#include <optional>
#include <string_view>

namespace ohref::ref {

namespace {

constexpr const char* kSlurmId = "SLURM_ARRAY_TASK_ID";
constexpr const char* kSlurmMin = "SLURM_ARRAY_TASK_MIN";
constexpr const char* kSlurmMax = "SLURM_ARRAY_TASK_MAX";
constexpr const char* kSlurmCount = "SLURM_ARRAY_TASK_COUNT";
constexpr const char* kSlurmStep = "SLURM_ARRAY_TASK_STEP";
constexpr const char* kJobIndex = "JOB_COMPLETION_INDEX";

// A whole number written as decimal digits only (no sign, no space), within int; nullopt otherwise.
std::optional<int> wholeNumber(std::string_view text) {
    if (text.empty()) return std::nullopt;
    for (char c : text)
        if (c < '0' || c > '9') return std::nullopt;
    int value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
    return value;
}

// A variable's value, nullptr when unset or empty (an exported empty variable says nothing).
const char* lookupVar(const GetEnv& getenv, const char* name) {
    const char* value = getenv(name);
    return value && *value ? value : nullptr;
}

// A variable that must be set and hold a whole number.
int numberVar(const GetEnv& getenv, const char* name, const std::string& why) {
    const char* value = lookupVar(getenv, name);
    if (!value) throw InputError("--shard auto: " + why + " but " + name + " is not set");
    const std::optional<int> n = wholeNumber(value);
    if (!n) throw InputError(std::string("--shard auto: ") + name + "=\"" + value + "\": expected a whole number");
    return *n;
}

void checkCountAgrees(const Shard& shard, int shardCount, const std::string& source) {
    if (shardCount != 0 && shardCount != shard.count)
        throw InputError("--shard " + source + " has " + std::to_string(shard.count) + " shards but --shard-count is " +
                         std::to_string(shardCount) + ": the counts disagree");
}

// A Slurm job array: index = ID − MIN, count = COUNT, for a contiguous array of step 1.
Shard slurmShard(const GetEnv& getenv, int shardCount) {
    const std::string why = std::string(kSlurmId) + " is set";
    const int id = numberVar(getenv, kSlurmId, why);
    const int min = numberVar(getenv, kSlurmMin, why);
    const int count = numberVar(getenv, kSlurmCount, why);
    const std::string where = "--shard auto: Slurm array task " + std::to_string(id) + " (" + kSlurmMin + "=" +
                              std::to_string(min) + ", " + kSlurmCount + "=" + std::to_string(count) + ")";
    // A stepped or listed array (--array=0-6:2, --array=1,4,9) has gaps: ID − MIN would leave
    // shard indices without a task and scenes or frames nobody renders.
    if (const char* step = lookupVar(getenv, kSlurmStep); step && std::string_view(step) != "1")
        throw InputError(where + ": " + kSlurmStep + "=" + step +
                         "; --shard auto needs a contiguous array of step 1 (e.g. --array=0-3)");
    if (lookupVar(getenv, kSlurmMax)) {
        const int max = numberVar(getenv, kSlurmMax, why);
        if (max < min || static_cast<long long>(max) - min + 1 != count)
            throw InputError(where + ": " + kSlurmMax + "=" + std::to_string(max) +
                             " does not make a contiguous range of " + kSlurmCount +
                             " tasks; --shard auto needs an array like --array=0-3");
    }
    if (count < 1) throw InputError(where + ": the count must be at least 1");
    if (id < min || id - min >= count)
        throw InputError(where + ": the task id is outside [" + kSlurmMin + ", " + kSlurmMin + " + " + kSlurmCount + ")");
    const Shard shard{id - min, count};
    checkCountAgrees(shard, shardCount, "auto (Slurm array)");
    return shard;
}

// A Kubernetes indexed Job: index = JOB_COMPLETION_INDEX, count = --shard-count (the Job's completions).
Shard indexedJobShard(const GetEnv& getenv, int shardCount) {
    const int index = numberVar(getenv, kJobIndex, std::string(kJobIndex) + " is set");
    if (shardCount == 0)
        throw InputError(std::string("--shard auto: ") + kJobIndex + "=" + std::to_string(index) +
                         " gives the index but not the count: add --shard-count N (the Job's completions)");
    if (index >= shardCount)
        throw InputError(std::string("--shard auto: ") + kJobIndex + "=" + std::to_string(index) +
                         " is not below --shard-count " + std::to_string(shardCount) +
                         " (indices are 0-based: 0 ... " + std::to_string(shardCount - 1) + ")");
    return Shard{index, shardCount};
}

Shard autoShard(const GetEnv& getenv, int shardCount) {
    const char* slurm = lookupVar(getenv, kSlurmId);
    const char* indexed = lookupVar(getenv, kJobIndex);
    if (slurm && indexed)
        throw InputError(std::string("--shard auto: both ") + kSlurmId + " (" + slurm + ") and " + kJobIndex + " (" +
                         indexed + ") are set, so the shard is ambiguous; give --shard I/N");
    if (slurm) return slurmShard(getenv, shardCount);
    if (indexed) return indexedJobShard(getenv, shardCount);
    throw InputError(std::string("--shard auto: no shard in the environment: looked for ") + kSlurmId + " (with " +
                     kSlurmMin + " and " + kSlurmCount + ", a Slurm job array) and " + kJobIndex +
                     " (a Kubernetes indexed Job, with --shard-count); none is set. Give --shard I/N instead");
}

}  // namespace

const char* processEnv(const char* name) { return std::getenv(name); }

std::string shardLabel(const Shard& shard) { return std::to_string(shard.index) + "/" + std::to_string(shard.count); }

Shard parseShard(const std::string& text, int shardCount, const GetEnv& getenv) {
    if (shardCount < 0)
        throw InputError("--shard-count " + std::to_string(shardCount) + ": expected a whole number of at least 1");
    if (text == "auto") return autoShard(getenv, shardCount);
    const std::string expected = "--shard " + text + ": expected I/N, two whole numbers with 0 <= I < N (e.g. 0/4), or auto";
    const std::size_t slash = text.find('/');
    if (slash == std::string::npos) throw InputError(expected);
    const std::optional<int> index = wholeNumber(std::string_view(text).substr(0, slash));
    const std::optional<int> count = wholeNumber(std::string_view(text).substr(slash + 1));
    if (!index || !count) throw InputError(expected);
    if (*count < 1) throw InputError("--shard " + text + ": the count N must be at least 1");
    if (*index >= *count)
        throw InputError("--shard " + text + ": the index I must be below the count N (indices are 0-based: 0/" +
                         std::to_string(*count) + " ... " + std::to_string(*count - 1) + "/" + std::to_string(*count) + ")");
    const Shard shard{*index, *count};
    checkCountAgrees(shard, shardCount, text);
    return shard;
}

bool inShard(std::size_t item, const Shard& shard) {
    OHREF_CHECK(shard.count >= 1 && shard.index >= 0 && shard.index < shard.count, "shard: index outside [0, count)");
    return item % static_cast<std::size_t>(shard.count) == static_cast<std::size_t>(shard.index);
}

}  // namespace ohref::ref
