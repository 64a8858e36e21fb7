// raster/rasterizer.h: the deterministic, multithreaded scanline rasterizer of visibility.
//
// Input: triangles already set up (raster/setup.h) in submission order. Output: a visibility
// buffer, the DEPTH_COMPONENT24 depth (cleared to 1, test LESS) and, per pixel, the index of the
// triangle that won it (the triangle-ID buffer). Shading happens afterwards, once per pixel,
// from that buffer (shading reads the winning triangle's planes, helper pixels of a 2×2 quad
// included): for opaque geometry with depth test LESS this is exactly what a forward renderer
// leaves in its colour buffer, because the winner is the nearest fragment and, among equal
// depth codes, the first one submitted.
//
// Determinism: the image is cut into bands of kBandHeight rows, a constant. Setup bins each
// triangle, in submission order, into every band its pixel box touches; one task owns one band
// and walks its triangles in bin order, row by row, as spans [xl, xr] found exactly from the
// integer edge functions. No pixel has two writers and no order depends on the thread count.
//
// Coverage: a pixel centre is covered when E_i + bias_i >= 0 for all three edges (top-left rule).
// Does not clip, shade, blend, or do MSAA.
#pragma once

#include "raster/image.h"
#include "raster/setup.h"

#include <cstdint>
#include <span>
#include <vector>

namespace ohref::raster {

inline constexpr int kBandHeight = 16;
inline constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;

// Rows of plain arrays, row 0 at the top.
struct VisibilityBuffer {
    int width = 0;
    int height = 0;
    PixelVector<std::uint32_t> depth;     // DEPTH_COMPONENT24 codes
    PixelVector<std::uint32_t> triangle;  // index into the rasterized triangle list, or kNoTriangle

    VisibilityBuffer() = default;
    VisibilityBuffer(int w, int h);
    void clear();  // depth 1.0 (code 2²⁴ − 1), no triangle
    std::uint32_t triangleAt(int x, int y) const { return triangle[static_cast<std::size_t>(y) * width + x]; }
    std::uint32_t depthAt(int x, int y) const { return depth[static_cast<std::size_t>(y) * width + x]; }
};

// The covered span of row py: pixels [xl, xr] (xl > xr when empty), within the triangle's box.
void rowSpan(const TriangleSetup& t, int py, int& xl, int& xr);

// The fragment discard of alpha-tested (glTF MASK) triangles: called before the depth test for
// each covered pixel of a triangle whose `alphaTested` is set, with the index of that triangle;
// false discards the fragment (no depth write), as a shader's `discard` does. A plain function
// pointer and context: it is called per fragment, but only for the few masked draws.
struct CoverageTest {
    bool (*covered)(const void* context, std::uint32_t triangle, int x, int y) = nullptr;
    const void* context = nullptr;
};

// Rasterizes `triangles` in order into `vis` (cleared by the caller). Runs on the oneTBB arena
// the caller is in; the result is the same for any number of threads.
void rasterizeVisibility(std::span<const TriangleSetup> triangles, VisibilityBuffer& vis,
                         const CoverageTest& coverage = {});

// Calls f(px) for every covered pixel of row py, in increasing x (a test and debugging aid).
template <class F>
void forEachCoveredPixelInRow(const TriangleSetup& t, int py, F&& f) {
    int xl, xr;
    rowSpan(t, py, xl, xr);
    for (int x = xl; x <= xr; ++x) f(x);
}

template <class F>
void forEachCoveredPixel(const TriangleSetup& t, F&& f) {
    for (int y = t.minY; y <= t.maxY; ++y) forEachCoveredPixelInRow(t, y, [&](int x) { f(x, y); });
}

}  // namespace ohref::raster
