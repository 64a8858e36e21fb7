// ref/pose/posed_vertices_test.cpp: the posed vertex file (its layout byte by byte, the round trip,
// installing one into a posed scene) and the diff of two.
#include "ref/verify/posed_diff.h"
#include "ref/pose/posed_vertices.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>

#include <cstring>

namespace ohref::ref {
namespace {

using testing::TempDir;

// Two meshes: node 0 with one triangle primitive (tangents), node 2 with a two-vertex primitive (no tangents).
PosedScene twoMeshes() {
    PosedScene posed;
    PosedMesh a;
    a.node = 0, a.mesh = 0;
    PosedPrimitive p;
    p.node = 0, p.mesh = 0, p.primitive = 0;
    p.positions = {{0, 0, -2}, {0.1f, 0, -2}, {0, 0.1f, -2}};
    p.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    p.tangents = {{1, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, -1}};
    a.primitives.push_back(p);
    for (const auto& v : p.positions) a.worldBounds.extend(v);
    PosedMesh b;
    b.node = 2, b.mesh = 1, b.background = true;
    PosedPrimitive q;
    q.node = 2, q.mesh = 1, q.primitive = 0;
    q.positions = {{1, 1, -3}, {2, 2, -3}};
    q.normals = {{0, 1, 0}, {0, 1, 0}};
    b.primitives.push_back(q);
    for (const auto& v : q.positions) b.worldBounds.extend(v);
    posed.meshes = {a, b};
    return posed;
}

TEST(PosedVertices, LayoutIsTheDocumentedBytes) {
    TempDir dir;
    writePosedVertices(dir.file("p.ohpv"), posedVertices(twoMeshes()));
    const std::string bytes = readFile(dir.file("p.ohpv"));
    ASSERT_EQ(bytes.size(), 16u + 2 * 32u + 5 * 40u);
    EXPECT_EQ(std::memcmp(bytes.data(), "OHPOSED\0", 8), 0);
    const auto u32 = [&](std::size_t at) {
        std::uint32_t v;
        std::memcpy(&v, bytes.data() + at, 4);  // this machine is little-endian, as the file
        return v;
    };
    EXPECT_EQ(u32(8), 1u);   // version
    EXPECT_EQ(u32(12), 2u);  // primitives
    // Record 1: node 2, mesh 1, primitive 0, 2 vertices, flags background (2).
    EXPECT_EQ(u32(16 + 32 + 0), 2u);
    EXPECT_EQ(u32(16 + 32 + 4), 1u);
    EXPECT_EQ(u32(16 + 32 + 12), 2u);
    EXPECT_EQ(u32(16 + 32 + 16), 2u);
    // Vertex 2 of primitive 0: position (0, 0.1, −2), normal (0, 0, 1), tangent (1, 0, 0, −1).
    float v[10];
    std::memcpy(v, bytes.data() + 16 + 64 + 2 * 40, 40);
    EXPECT_EQ(v[1], 0.1f);
    EXPECT_EQ(v[2], -2.0f);
    EXPECT_EQ(v[5], 1.0f);
    EXPECT_EQ(v[9], -1.0f);
    // The primitive without tangents stores zeros.
    std::memcpy(v, bytes.data() + 16 + 64 + 3 * 40, 40);
    EXPECT_EQ(v[6], 0.0f);
    EXPECT_EQ(v[9], 0.0f);

    const PosedVertexFile back = readPosedVertices(dir.file("p.ohpv"));
    const PosedVertexFile original = posedVertices(twoMeshes());
    ASSERT_EQ(back.primitives.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(back.primitives[i].vertices, original.primitives[i].vertices);
        EXPECT_EQ(back.primitives[i].flags, original.primitives[i].flags);
    }
}

TEST(PosedVertices, ReadingRejectsTruncatedAndForeignFiles) {
    TempDir dir;
    writePosedVertices(dir.file("p.ohpv"), posedVertices(twoMeshes()));
    const std::string bytes = readFile(dir.file("p.ohpv"));
    writeFileAtomic(dir.file("short.ohpv"), bytes.substr(0, bytes.size() - 4));
    writeFileAtomic(dir.file("v2.ohpv"), bytes.substr(0, 8) + std::string("\2\0\0\0", 4) + bytes.substr(12));
    writeFileAtomic(dir.file("png.ohpv"), "\x89PNG\r\n\x1a\n................");
    for (const auto& [file, says] : std::vector<std::pair<std::string, std::string>>{
             {"short.ohpv", "the records announce 280 bytes in all, the file has 276"},
             {"v2.ohpv", "version 2, this ohref reads version 1"},
             {"png.ohpv", "not a posed vertex file"}}) {
        try {
            readPosedVertices(dir.file(file));
            ADD_FAILURE() << file;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
    }
    EXPECT_TRUE(isPosedVertexFile(dir.file("p.ohpv")));
    EXPECT_FALSE(isPosedVertexFile(dir.file("png.ohpv")));
}

TEST(PosedVertices, InstallReplacesVerticesAndRecullsOrNamesTheMismatch) {
    CameraDesc desc;
    desc.position = {0, 0, 0};
    desc.target = {0, 0, -1};  // mesh 0 (at z = −2) in view, mesh 1 off to the side
    const Camera camera = makeCamera(desc, 64, 64);
    PosedScene posed = twoMeshes();
    PosedVertexFile file = posedVertices(posed);
    // Move mesh 0 far behind the camera: its bounds follow and it is culled.
    for (std::size_t k = 0; k < 3; ++k) file.primitives[0].vertices[k * kPosedFloatsPerVertex + 2] = 100.0f;
    const int culledBefore = cullMeshes(posed, camera);
    ASSERT_FALSE(posed.meshes[0].culled);
    const int culled = installPosedVertices(file, "gpu.ohpv", posed, camera);
    EXPECT_EQ(posed.meshes[0].primitives[0].positions[1].z, 100.0f);
    EXPECT_EQ(posed.meshes[0].worldBounds.min.z, 100.0f);
    EXPECT_TRUE(posed.meshes[0].culled);
    EXPECT_EQ(culled, culledBefore + 1);

    PosedVertexFile wrong = posedVertices(twoMeshes());
    wrong.primitives[1].vertices.resize(kPosedFloatsPerVertex);  // 1 vertex instead of 2
    PosedScene untouched = twoMeshes();
    try {
        installPosedVertices(wrong, "gpu.ohpv", untouched, camera);
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("gpu.ohpv: posed_vertices primitive 1 is node 2, mesh 1, primitive 0 (1 vertices), the "
                                             "frame's is node 2, mesh 1, primitive 0 (2 vertices)"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_EQ(untouched.meshes[0].primitives[0].positions[0], twoMeshes().meshes[0].primitives[0].positions[0]);
}

TEST(PosedVertices, DiffReportsMillimetresAndTheWorstVertex) {
    const PosedVertexFile ref = posedVertices(twoMeshes());
    PosedVertexFile test = ref;
    test.primitives[1].vertices[1 * kPosedFloatsPerVertex + 0] += 0.002f;  // vertex 1 of primitive 1 moves 2 mm in x
    test.primitives[0].vertices[0 * kPosedFloatsPerVertex + 2] += 0.0005f;  // 0.5 mm
    const PosedDiffReport r = diffPosedVertices(test, ref, "test.ohpv", 1.0);
    EXPECT_NEAR(r.maxMm, 2.0, 1e-3);
    EXPECT_NEAR(r.meanMm, (2.0 + 0.5) / 5.0, 1e-3);
    EXPECT_EQ(r.worstPrimitive, 1u);
    EXPECT_EQ(r.worstVertex, 1u);
    EXPECT_EQ(r.worstNode, 2u);
    EXPECT_EQ(r.vertices, 5u);
    EXPECT_FALSE(r.pass);
    EXPECT_TRUE(diffPosedVertices(test, ref, "test.ohpv", 2.5).pass);
    EXPECT_TRUE(diffPosedVertices(ref, ref, "test.ohpv", 0.0).pass);
    // A normal turned by 90 degrees is reported as such.
    test.primitives[0].vertices[3] = 1.0f, test.primitives[0].vertices[5] = 0.0f;
    EXPECT_NEAR(diffPosedVertices(test, ref, "test.ohpv", 10.0).maxNormalDegrees, 90.0, 1e-6);
    // Different primitives are trouble, not a difference.
    PosedVertexFile other = ref;
    other.primitives.pop_back();
    EXPECT_THROW(diffPosedVertices(other, ref, "test.ohpv", 1.0), InputError);
}

}  // namespace
}  // namespace ohref::ref
