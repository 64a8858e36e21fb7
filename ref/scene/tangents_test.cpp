#include "ref/scene/tangents.h"

#include <gtest/gtest.h>

namespace ohref::ref {
namespace {

// A quad in the XY plane facing +Z with u along +X and v growing downward (glTF UVs).
struct Quad {
    std::vector<glm::vec3> positions{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    std::vector<glm::vec3> normals{4, glm::vec3(0, 0, 1)};
    std::vector<glm::vec2> uv{{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    std::vector<std::uint32_t> indices{0, 1, 2, 0, 2, 3};
};

// docs/scene.md "Tangents": the tangent follows +u, and w = +1 when up in the image is +Y.
TEST(Tangents, FollowUAndRightHanded) {
    const Quad q;
    for (const glm::vec4& t : generateTangents(q.positions, q.normals, q.uv, q.indices)) {
        EXPECT_FLOAT_EQ(t.x, 1.0f);
        EXPECT_FLOAT_EQ(t.y, 0.0f);
        EXPECT_FLOAT_EQ(t.z, 0.0f);
        EXPECT_EQ(t.w, 1.0f);
    }
}

// Mirroring v flips the handedness w, not the tangent.
TEST(Tangents, MirroredVFlipsHandedness) {
    Quad q;
    for (glm::vec2& uv : q.uv) uv.y = 1.0f - uv.y;
    for (const glm::vec4& t : generateTangents(q.positions, q.normals, q.uv, q.indices)) {
        EXPECT_FLOAT_EQ(t.x, 1.0f);
        EXPECT_EQ(t.w, -1.0f);
    }
}

// No UVs (all zero): an arbitrary unit perpendicular to the normal, w = +1.
TEST(Tangents, DegenerateUvGivesPerpendicular) {
    Quad q;
    q.uv.assign(4, glm::vec2(0.0f));
    for (const glm::vec4& t : generateTangents(q.positions, q.normals, q.uv, q.indices)) {
        EXPECT_NEAR(glm::length(glm::vec3(t)), 1.0f, 1e-6f);
        EXPECT_EQ(glm::dot(glm::vec3(t), glm::vec3(0, 0, 1)), 0.0f);
        EXPECT_EQ(t.w, 1.0f);
    }
}

}  // namespace
}  // namespace ohref::ref
