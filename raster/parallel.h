// raster/parallel.h: ohref's one way to run a loop on the oneTBB arena, and its one row loop.
//
// ohref::parallelFor(range, body, partitioner...) is tbb::parallel_for with the same arguments:
// every caller keeps its fixed chunks and its simple_partitioner, so the output does not depend
// on the thread count (docs/raster.md). Under ThreadSanitizer (OHREF_SANITIZE=thread) it also
// tells TSan about the two happens-before edges a parallel_for gives and TSan cannot see, because
// Debian's libtbb is not instrumented: what the caller wrote before the loop is visible to every
// chunk, and what every chunk wrote is visible to the caller after it returns. Races between
// chunks are still reported. Without TSan it is the plain call.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <utility>

#if defined(__SANITIZE_THREAD__)
#define OHREF_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define OHREF_TSAN 1
#endif
#endif

#ifdef OHREF_TSAN
extern "C" void __tsan_acquire(void* address);
extern "C" void __tsan_release(void* address);
#endif

namespace ohref {

template <class Range, class Body, class... Partitioner>
void parallelFor(const Range& range, const Body& body, Partitioner&&... partitioner) {
#ifdef OHREF_TSAN
    static char before, after;  // TSan's synchronisation objects: any address will do
    __tsan_release(&before);
    tbb::parallel_for(
        range,
        [&](const Range& chunk) {
            __tsan_acquire(&before);
            body(chunk);
            __tsan_release(&after);
        },
        std::forward<Partitioner>(partitioner)...);
    __tsan_acquire(&after);
#else
    tbb::parallel_for(range, body, std::forward<Partitioner>(partitioner)...);
#endif
}

// The one row partition of the image passes: fixed chunks of kRowsPerTask rows, whatever the
// thread count (docs/architecture.md "Determinism").
inline constexpr int kRowsPerTask = 16;

// Runs rowFn(y) for y in [0, height), in fixed chunks of `rowsPerTask` rows on the oneTBB arena;
// each row has one writer, so the result does not depend on the thread count.
template <class RowFn>
void parallelRows(int height, const RowFn& rowFn, int rowsPerTask = kRowsPerTask) {
    parallelFor(
        tbb::blocked_range<int>(0, height, rowsPerTask),
        [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y != rows.end(); ++y) rowFn(y);
        },
        tbb::simple_partitioner());
}

}  // namespace ohref
