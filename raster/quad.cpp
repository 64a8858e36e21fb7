#include "raster/quad.h"

namespace ohref::raster {

QuadSample quadSample(const TriangleSetup& t, int x, int y, int height) {
    const int glY = height - 1 - y;
    // The quad's pixels: columns x₀ = x & ~1, x₁ = x₀ + 1; GL rows y₀ = glY & ~1, y₁ = y₀ + 1.
    const int x0 = x & ~1, x1 = x0 + 1;
    const int glY0 = glY & ~1, glY1 = glY0 + 1;
    const int row0 = height - 1 - glY0, row1 = height - 1 - glY1;  // back to image rows
    QuadSample q;
    q.bary = sourceBarycentrics(t, x, y);
    const glm::vec3 left = x == x0 ? q.bary : sourceBarycentrics(t, x0, y);
    const glm::vec3 right = x == x1 ? q.bary : sourceBarycentrics(t, x1, y);
    const glm::vec3 low = y == row0 ? q.bary : sourceBarycentrics(t, x, row0);
    const glm::vec3 high = y == row1 ? q.bary : sourceBarycentrics(t, x, row1);
    q.ddx = right - left;
    q.ddy = high - low;
    return q;
}

glm::vec3 QuadRowSampler::column(int c) {
    if (!have_[c]) {
        columns_[c] = sourceBarycentrics(*t_, x0_ + c, y_);
        have_[c] = true;
    }
    return columns_[c];
}

QuadSample QuadRowSampler::sample(const TriangleSetup& t, int x, int y, int height) {
    const int x0 = x & ~1;
    if (&t != t_ || y != y_ || x0 != x0_) {
        t_ = &t;
        y_ = y;
        x0_ = x0;
        have_[0] = have_[1] = false;
    }
    // quadSample's rows (GL y₀ = glY & ~1, y₁ = y₀ + 1, back to image rows).
    const int glY = height - 1 - y;
    const int glY0 = glY & ~1, glY1 = glY0 + 1;
    const int row0 = height - 1 - glY0, row1 = height - 1 - glY1;
    QuadSample q;
    q.bary = column(x - x0);
    q.ddx = column(1) - column(0);
    const glm::vec3 low = y == row0 ? q.bary : sourceBarycentrics(t, x, row0);
    const glm::vec3 high = y == row1 ? q.bary : sourceBarycentrics(t, x, row1);
    q.ddy = high - low;
    return q;
}

}  // namespace ohref::raster
