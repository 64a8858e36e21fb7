// raster/image.h: owning images and non-owning views of plain pixel arrays.
//
// Pixels are stored row by row, row 0 first. Which way row 0 faces is the user's convention:
// textures and environments keep the image file's order (row 0 = top row, glTF UV (0,0));
// framebuffers (issue 3) keep GL's window order and are flipped when written. The pixel types
// here are plain float or byte tuples; the GPU storage formats that round on store (RGBA16F,
// RGBA8 unorm, DEPTH24) are separate types in raster/formats.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace ohref::raster {

struct Rgba8 {
    std::uint8_t r = 0, g = 0, b = 0, a = 0;
    friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

struct Rgb32f {
    float r = 0, g = 0, b = 0;
    friend bool operator==(const Rgb32f&, const Rgb32f&) = default;
};

struct Rgba32f {
    float r = 0, g = 0, b = 0, a = 0;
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

// An owning, tightly packed image.
template <class T>
struct Image {
    int width = 0;
    int height = 0;
    std::vector<T> pixels;

    Image() = default;
    Image(int w, int h, T fill = T{}) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, fill) {}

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
