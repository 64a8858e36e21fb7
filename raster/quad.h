// raster/quad.h: 2×2 pixel quads and fine derivatives, as a GPU computes them (docs/algorithms.md §7.4).
//
// Fragments are shaded in 2×2 quads aligned to even (x, y) in GL window coordinates, and helper
// invocations evaluate the same triangle's interpolation at quad pixels it does not cover.
// Fine derivatives: dFdx = f(x₁, y) − f(x₀, y) within the pixel's row pair, dFdy = f(x, y₁) −
// f(x, y₀) within its column pair, with x₀, y₀ even and y growing upward (GL). ohref's images keep
// row 0 at the top, so the GL row of image row r is height − 1 − r. Since every attribute is
// linear in the source barycentrics, derivatives of the barycentrics give all the others.
#pragma once

#include "raster/setup.h"

#include <glm/glm.hpp>

namespace ohref::raster {

struct QuadSample {
    glm::vec3 bary;  // source barycentrics at the pixel centre (perspective-correct)
    glm::vec3 ddx;   // fine dFdx of the barycentrics
    glm::vec3 ddy;   // fine dFdy of the barycentrics (GL orientation: towards the top row)
};

// Pixel (x, y) of an image `height` rows tall (image orientation), for triangle `t`.
QuadSample quadSample(const TriangleSetup& t, int x, int y, int height);

// quadSample for pixels visited along a row: the two pixels of a quad's row share their
// barycentrics (the centre of one is the other's left or right), so the second pixel of a pair
// of the same triangle reuses them. The same values as quadSample (sourceBarycentrics is a
// function of the triangle and the pixel).
class QuadRowSampler {
  public:
    QuadSample sample(const TriangleSetup& t, int x, int y, int height);

  private:
    glm::vec3 column(int c);  // sourceBarycentrics at (x₀ + c, y), computed once per pair
    const TriangleSetup* t_ = nullptr;
    int y_ = 0, x0_ = 0;
    glm::vec3 columns_[2];
    bool have_[2] = {false, false};
};

}  // namespace ohref::raster
