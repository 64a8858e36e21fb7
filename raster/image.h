// raster/image.h: owning images and non-owning views of plain pixel arrays.
//
// Pixels are stored row by row, row 0 first. Which way row 0 faces is the user's convention:
// textures and environments keep the image file's order (row 0 = top row, glTF UV (0,0));
// framebuffers keep GL's window order and are flipped when written. The pixel types
// here are plain float or byte tuples; the GPU storage formats that round on store (RGBA16F,
// RGBA8 unorm, DEPTH24) are separate types in raster/formats.h.
#pragma once

#include "raster/parallel.h"
#include <tbb/blocked_range.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

namespace ohref::raster {

// Pixel types are trivial (no default member initialisers) so that an image's storage can be
// allocated without a serial zero-fill; Image's constructor fills it, in parallel. Write
// `Rgba8{}` for zero.
struct Rgba8 {
    std::uint8_t r, g, b, a;
    friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

struct Rgb32f {
    float r, g, b;
    friend bool operator==(const Rgb32f&, const Rgb32f&) = default;
};

struct Rgba32f {
    float r, g, b, a;
    friend bool operator==(const Rgba32f&, const Rgba32f&) = default;
};

// A non-owning view of width × height pixels with a row stride in pixels.
template <class T>
struct ImageView {
    T* data = nullptr;
    int width = 0;
    int height = 0;
    std::ptrdiff_t stride = 0;

    std::span<T> row(int y) const { return {data + y * stride, static_cast<std::size_t>(width)}; }
    T& operator()(int x, int y) const { return data[y * stride + x]; }
};

// Large pixel buffers (a 1080p RGBA16F image is 16 MiB) come from 2 MiB-aligned memory marked
// for transparent huge pages: a fresh frame's buffers then cost a few hundred page faults
// instead of tens of thousands. Contents and results are unaffected.
void* allocatePixels(std::size_t bytes);
void freePixels(void* p, std::size_t bytes) noexcept;

// An allocator whose construct() default-initialises: a vector of a trivial type is allocated
// without being written, so its pages are first touched by whoever fills them.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    using value_type = T;
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) { return static_cast<T*>(allocatePixels(n * sizeof(T))); }
    void deallocate(T* p, std::size_t n) noexcept { freePixels(p, n * sizeof(T)); }
    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

template <class T>
using PixelVector = std::vector<T, DefaultInitAllocator<T>>;

// Fills `data[0, count)` with `value` in fixed chunks spread over threads. Large buffers are
// first touched here, so the page faults of a fresh 1080p buffer are shared by the workers
// instead of serialising a frame.
template <class T>
void parallelFill(T* data, std::size_t count, const T& value) {
    constexpr std::size_t kChunk = 1 << 16;
    ohref::parallelFor(
        tbb::blocked_range<std::size_t>(0, (count + kChunk - 1) / kChunk, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t c = r.begin(); c != r.end(); ++c)
                std::fill(data + c * kChunk, data + std::min(count, (c + 1) * kChunk), value);
        },
        tbb::simple_partitioner());
}

// An owning, tightly packed image.
template <class T>
struct Image {
    static_assert(std::is_trivially_default_constructible_v<T>, "pixel types are trivial (see Rgba8)");
    int width = 0;
    int height = 0;
    PixelVector<T> pixels;

    Image() = default;
    Image(int w, int h, T fill = T{}) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h) {
        parallelFill(pixels.data(), pixels.size(), fill);
    }

    T& operator()(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
    const T& operator()(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
    std::span<T> row(int y) { return {pixels.data() + static_cast<std::size_t>(y) * width, static_cast<std::size_t>(width)}; }
    std::span<const T> row(int y) const {
        return {pixels.data() + static_cast<std::size_t>(y) * width, static_cast<std::size_t>(width)};
    }
    ImageView<T> view() { return {pixels.data(), width, height, width}; }
    ImageView<const T> view() const { return {pixels.data(), width, height, width}; }
    bool empty() const { return pixels.empty(); }
};

}  // namespace ohref::raster
