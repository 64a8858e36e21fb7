// ref/verify/shard.h: a deterministic, disjoint share of a batch (docs/batches.md).
//
// A batch (the scenes of `ohref golden check`, the frames of `ohref render --frames`) is a list
// of items in a fixed order. `--shard I/N` takes item positions p with p mod N == I: round robin,
// so the N shards differ by at most one item and stay balanced whatever the cost order of the
// list (the golden set's slow scenes are not all in one shard). The index I is 0-based, as CI
// matrices, Slurm array ranges starting at 0 and Kubernetes completion indices are.
//
// `--shard auto` reads the index and count from the batch system: a Slurm job array
// (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN of SLURM_ARRAY_TASK_COUNT; the array must be a
// contiguous range with step 1, e.g. --array=0-3) or a Kubernetes indexed Job
// (JOB_COMPLETION_INDEX, whose count the Job does not export: it comes from `--shard-count`).
// Decided here: finding none of them, or both, is an error, never a silent 0/1; every problem is an
// InputError naming `--shard`. Not here: what an item is, or where a shard's results go.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace ohref::ref {

struct Shard {
    int index = 0;  // 0-based: 0 <= index < count
    int count = 1;  // 1: the whole batch
};

// Looks up an environment variable; nullptr when unset. Tests pass their own.
using GetEnv = std::function<const char*(const char*)>;
// The process environment (std::getenv).
const char* processEnv(const char* name);

// Parses `--shard TEXT`: "I/N" (whole numbers, 0 <= I < N) or "auto". `shardCount` is
// `--shard-count` (0: not given); it is the count of a Kubernetes indexed Job, and when given
// with "I/N" or a Slurm array it must agree with their count. Throws InputError.
Shard parseShard(const std::string& text, int shardCount = 0, const GetEnv& getenv = processEnv);

// "I/N", as parseShard reads it.
std::string shardLabel(const Shard& shard);

// Whether the item at position `item` of the batch belongs to `shard` (item mod count == index).
bool inShard(std::size_t item, const Shard& shard);

// The items of `items` at the positions that belong to `shard`, in their order.
template <class T>
std::vector<T> takeShard(const std::vector<T>& items, const Shard& shard) {
    std::vector<T> taken;
    for (std::size_t i = 0; i < items.size(); ++i)
        if (inShard(i, shard)) taken.push_back(items[i]);
    return taken;
}

}  // namespace ohref::ref
