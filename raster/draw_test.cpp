#include "raster/draw.h"

#include <gtest/gtest.h>

#include <vector>

namespace ohref::raster {
namespace {

// Source triangles are numbered across draws in order; back faces of a culled draw are dropped,
// those of an unculled draw kept (glTF doubleSided).
TEST(Draw, SourcesAreNumberedAcrossDrawsInOrder) {
    const std::vector<glm::vec3> front = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0, 0.5f, 0}};  // CCW seen from +z
    const std::vector<std::uint32_t> one = {0, 1, 2}, two = {0, 1, 2, 0, 2, 1};
    const DrawCall draws[] = {{front, one, CullMode::Back}, {front, two, CullMode::Back}, {front, two, CullMode::None}};
    const AssembledDraws out = assembleDraws(draws, glm::mat4(1.0f), 16, 16);
    EXPECT_EQ(out.drawBase, (std::vector<std::uint32_t>{0, 1, 3, 5}));
    ASSERT_EQ(out.triangles.size(), 4u);  // the back face of draw 1 is culled
    EXPECT_EQ(out.triangles[0].source, 0u);
    EXPECT_EQ(out.triangles[1].source, 1u);
    EXPECT_EQ(out.triangles[2].source, 3u);
    EXPECT_EQ(out.triangles[3].source, 4u);
    EXPECT_TRUE(out.triangles[2].frontFacing);
    EXPECT_FALSE(out.triangles[3].frontFacing);
    EXPECT_EQ(out.triangles[1].draw, 1u);
    EXPECT_EQ(out.triangles[3].draw, 2u);
    EXPECT_EQ(out.drawOf(0), 0u);
    EXPECT_EQ(out.drawOf(2), 1u);
    EXPECT_EQ(out.drawOf(4), 2u);
}

TEST(Draw, TransformToClipMatchesTheMatrixProduct) {
    const glm::mat4 m(glm::vec4(1, 2, 3, 4), glm::vec4(5, 6, 7, 8), glm::vec4(9, 10, 11, 12), glm::vec4(13, 14, 15, 16));
    const glm::vec4 r = transformToClip(m, {1, 0.5f, -2});
    EXPECT_EQ(r, m * glm::vec4(1, 0.5f, -2, 1));
}

}  // namespace
}  // namespace ohref::raster
