#include "raster/image.h"

#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace ohref::raster {

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kHugeThreshold = std::size_t{4} << 20;

}  // namespace

void* allocatePixels(std::size_t bytes) {
    if (bytes < kHugeThreshold) {
        void* p = std::malloc(bytes ? bytes : 1);
        if (!p) throw std::bad_alloc();
        return p;
    }
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (!p) throw std::bad_alloc();
    ::madvise(p, rounded, MADV_HUGEPAGE);  // a hint: ignored where huge pages are off
    return p;
}

void freePixels(void* p, std::size_t /*bytes*/) noexcept { std::free(p); }

}  // namespace ohref::raster
