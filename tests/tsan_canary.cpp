// tests/tsan_canary.cpp: the proof that the ThreadSanitizer step can fail (docs/robustness.md).
//
// scripts/sanitize.sh tsan passes only if TSan reports nothing, and three things stand between
// ohref's code and a report: ohref::parallelFor's happens-before annotations, the uninstrumented
// TBB headers (scripts/tsan-ignore.txt) and the suppressions (scripts/tsan.supp). This program
// writes one plain int from every chunk of an ohref::parallelFor, the kind of bug those three
// must never hide (two chunks sharing an accumulator), and its ctest
// (TsanCanary.ThreadRaceBetweenChunksIsReported, built only under OHREF_SANITIZE=thread) passes
// only when TSan's output names a data race in ohrefTsanCanaryWrite. If the annotations ever
// ordered chunks against each other, or a suppression matched ohref's frames, this test fails.
#include "raster/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

namespace {

int shared_value = 0;  // written by every chunk with no synchronisation: the race

[[gnu::noinline]] void ohrefTsanCanaryWrite(int value) { shared_value = value; }

}  // namespace

int main() {
    constexpr int kChunks = 64;
    constexpr int kSlots = 4;
    // Relaxed atomics: TSan gives them no happens-before edge, so recording which threads ran
    // chunks does not order the chunks and hide the race it is there to confirm.
    std::atomic<int> ran_on[kSlots + 1] = {};
    tbb::task_arena arena(kSlots);
    arena.execute([&] {
        ohref::parallelFor(
            tbb::blocked_range<int>(0, kChunks, 1),
            [&](const tbb::blocked_range<int>& chunk) {
                // Long enough that the workers take chunks too (an arena of one thread has no race).
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
                const int slot = tbb::this_task_arena::current_thread_index();
                ran_on[slot >= 0 && slot < kSlots ? slot : kSlots].store(1, std::memory_order_relaxed);
                ohrefTsanCanaryWrite(chunk.begin());
            },
            tbb::simple_partitioner());
    });
    int threads = 0;
    for (const auto& r : ran_on) threads += r.load(std::memory_order_relaxed);
    // Reached only when TSan reported nothing (halt_on_error=1 stops at the first report) or runs
    // without halting; the ctest's pass expression is TSan's report, not this line.
    std::printf("tsan_canary: %d chunks on %d threads, last value %d\n", kChunks, threads, shared_value);
    if (threads < 2) std::printf("tsan_canary: inconclusive, only one thread ran chunks\n");
    return 0;
}
