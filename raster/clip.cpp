#include "raster/clip.h"

namespace ohref::raster {

namespace {

// Signed distance to plane p (>= 0 inside): near, far, -x, +x, -y, +y guard band.
constexpr int kPlanes = 6;

float planeDistance(const glm::vec4& v, int plane) {
    switch (plane) {
        case 0: return v.z + v.w;               // near: z >= -w
        case 1: return v.w - v.z;               // far: z <= w
        case 2: return kGuardBand * v.w + v.x;  // x >= -G·w
        case 3: return kGuardBand * v.w - v.x;  // x <= G·w
        case 4: return kGuardBand * v.w + v.y;
        default: return kGuardBand * v.w - v.y;
    }
}

// The point where the edge from `in` (inside) to `out` (outside) leaves the plane.
ClipVertex intersect(const ClipVertex& in, float dIn, const ClipVertex& out, float dOut) {
    const float t = dIn / (dIn - dOut);
    return {in.posClip + t * (out.posClip - in.posClip), in.bary + t * (out.bary - in.bary)};
}

}  // namespace

bool insideAllPlanes(const glm::vec4& a, const glm::vec4& b, const glm::vec4& c) {
    for (int p = 0; p < kPlanes; ++p)
        if (planeDistance(a, p) < 0.0f || planeDistance(b, p) < 0.0f || planeDistance(c, p) < 0.0f) return false;
    return true;
}

void clipTriangle(const glm::vec4& a, const glm::vec4& b, const glm::vec4& c, ClippedPolygon& out) {
    ClippedPolygon buffers[2];
    buffers[0].vertices[0] = {a, {1, 0, 0}};
    buffers[0].vertices[1] = {b, {0, 1, 0}};
    buffers[0].vertices[2] = {c, {0, 0, 1}};
    buffers[0].count = 3;
    int cur = 0;
    for (int p = 0; p < kPlanes; ++p) {
        const ClippedPolygon& src = buffers[cur];
        ClippedPolygon& dst = buffers[1 - cur];
        dst.count = 0;
        for (int i = 0; i < src.count; ++i) {
            const ClipVertex& v0 = src.vertices[i];
            const ClipVertex& v1 = src.vertices[(i + 1) % src.count];
            const float d0 = planeDistance(v0.posClip, p), d1 = planeDistance(v1.posClip, p);
            if (d0 >= 0.0f) dst.vertices[dst.count++] = v0;
            // Inside-to-outside or outside-to-inside: the same point either way round.
            if (d0 >= 0.0f && d1 < 0.0f) dst.vertices[dst.count++] = intersect(v0, d0, v1, d1);
            if (d0 < 0.0f && d1 >= 0.0f) dst.vertices[dst.count++] = intersect(v1, d1, v0, d0);
        }
        cur = 1 - cur;
        if (buffers[cur].count < 3) {
            out.count = 0;
            return;
        }
    }
    out = buffers[cur];
}

}  // namespace ohref::raster
