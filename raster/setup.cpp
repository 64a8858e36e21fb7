#include "raster/setup.h"

#include "raster/check.h"
#include "raster/rounding.h"

#include <algorithm>
#include <cmath>

namespace ohref::raster {

namespace {

int activeSubPixelBits = kSubPixelBits;

// Round to 1/2^bits pixel (in double: exact for any float window coordinate), held in 1/256 pixel.
std::int64_t snap(float windowCoord) {
    const int bits = activeSubPixelBits;
    return roundHalfAway(static_cast<double>(windowCoord) * (1 << bits))
           * (std::int64_t{1} << (kSubPixelBits - bits));
}

// Floor of a / b for b > 0 (C++ division truncates toward zero).
std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

int subPixelBits() { return activeSubPixelBits; }

void setSubPixelBits(int bits) {
    OHREF_CHECK(bits >= 4 && bits <= kSubPixelBits, "sub-pixel bits are 4 to 8");
    activeSubPixelBits = bits;
}

bool setupTriangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, int width, int height,
                   CullMode cull, TriangleSetup& t) {
    const ClipVertex* v[3] = {&v0, &v1, &v2};
    for (int i = 0; i < 3; ++i) {
        const glm::vec4 p = v[i]->posClip;
        const float invW = 1.0f / p.w;
        const float xNdc = p.x * invW, yNdc = p.y * invW, zNdc = p.z * invW;
        // docs/algorithms.md §7.1, then flipped to image rows: y_image = H − y_window.
        const float xWin = (xNdc + 1.0f) * 0.5f * static_cast<float>(width);
        const float yWin = (yNdc + 1.0f) * 0.5f * static_cast<float>(height);
        t.x[i] = snap(xWin);
        t.y[i] = static_cast<std::int64_t>(height) * kSubPixelScale - snap(yWin);
        t.z[i] = 0.5f * zNdc + 0.5f;
        t.invW[i] = invW;
        t.bary[i] = v[i]->bary;
    }
    // Edge i runs from vertex j = i+1 to k = i+2: E_i(P) = (x_k − x_j)(Y − y_j) − (y_k − y_j)(X − x_j).
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        t.a[i] = -(t.y[k] - t.y[j]);
        t.b[i] = t.x[k] - t.x[j];
        t.c[i] = -(t.a[i] * t.x[j] + t.b[i] * t.y[j]);
    }
    const std::int64_t area2 = t.a[0] * t.x[0] + t.b[0] * t.y[0] + t.c[0];  // E_0 at vertex 0
    if (area2 == 0) return false;
    // In image orientation (y down) a GL counter-clockwise (front) triangle has negative area.
    const bool front = area2 < 0;
    if (cull == CullMode::Back && !front) return false;
    t.frontFacing = front;
    const std::int64_t sign = area2 > 0 ? 1 : -1;
    t.area2 = area2 * sign;
    for (int i = 0; i < 3; ++i) {
        t.a[i] *= sign;
        t.b[i] *= sign;
        t.c[i] *= sign;
        // Top-left rule in image orientation: a top edge is horizontal with the inside below
        // (a = 0, b > 0), a left edge has the inside to its right (a > 0).
        const bool topLeft = t.a[i] > 0 || (t.a[i] == 0 && t.b[i] > 0);
        t.bias[i] = topLeft ? 0 : -1;
    }
    // Pixel box: centres (256·p + 128) within the snapped bounds, clipped to the viewport.
    const std::int64_t xmin = std::min({t.x[0], t.x[1], t.x[2]}), xmax = std::max({t.x[0], t.x[1], t.x[2]});
    const std::int64_t ymin = std::min({t.y[0], t.y[1], t.y[2]}), ymax = std::max({t.y[0], t.y[1], t.y[2]});
    const std::int64_t half = kSubPixelScale / 2;
    t.minX = static_cast<int>(std::max<std::int64_t>(0, -floorDiv(-(xmin - half), kSubPixelScale)));
    t.maxX = static_cast<int>(std::min<std::int64_t>(width - 1, floorDiv(xmax - half, kSubPixelScale)));
    t.minY = static_cast<int>(std::max<std::int64_t>(0, -floorDiv(-(ymin - half), kSubPixelScale)));
    t.maxY = static_cast<int>(std::min<std::int64_t>(height - 1, floorDiv(ymax - half, kSubPixelScale)));
    return t.minX <= t.maxX && t.minY <= t.maxY;
}

void assembleTriangle(const glm::vec4& a, const glm::vec4& b, const glm::vec4& c, std::uint32_t source, int width,
                      int height, CullMode cull, std::vector<TriangleSetup>& out) {
    TriangleSetup t;
    t.source = source;
    if (insideAllPlanes(a, b, c)) {
        if (setupTriangle({a, {1, 0, 0}}, {b, {0, 1, 0}}, {c, {0, 0, 1}}, width, height, cull, t)) out.push_back(t);
        return;
    }
    ClippedPolygon poly;
    clipTriangle(a, b, c, poly);
    for (int i = 1; i + 1 < poly.count; ++i)
        if (setupTriangle(poly.vertices[0], poly.vertices[i], poly.vertices[i + 1], width, height, cull, t))
            out.push_back(t);
}

glm::dvec3 screenBarycentrics(const TriangleSetup& t, int px, int py) {
    // Exact integer edge values; one double division each (deterministic, ~1e-16 relative).
    const double inv = 1.0 / static_cast<double>(t.area2);
    return {static_cast<double>(edgeAt(t, 0, px, py)) * inv, static_cast<double>(edgeAt(t, 1, px, py)) * inv,
            static_cast<double>(edgeAt(t, 2, px, py)) * inv};
}

glm::vec3 sourceBarycentrics(const TriangleSetup& t, int px, int py) {
    const glm::dvec3 l = screenBarycentrics(t, px, py);
    // docs/algorithms.md §7.3: weights λᵢ/wᵢ, normalised.
    const float w0 = static_cast<float>(l.x) * t.invW[0];
    const float w1 = static_cast<float>(l.y) * t.invW[1];
    const float w2 = static_cast<float>(l.z) * t.invW[2];
    const float inv = 1.0f / ((w0 + w1) + w2);
    const float b0 = w0 * inv, b1 = w1 * inv, b2 = w2 * inv;
    return (t.bary[0] * b0 + t.bary[1] * b1) + t.bary[2] * b2;
}

float depthAt(const TriangleSetup& t, int px, int py) {
    const glm::dvec3 l = screenBarycentrics(t, px, py);
    return static_cast<float>((l.x * t.z[0] + l.y * t.z[1]) + l.z * t.z[2]);
}

}  // namespace ohref::raster
