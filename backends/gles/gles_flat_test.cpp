// backends/gles/gles_flat_test.cpp: flat normals in the GLES backend's skinning, against ohref.
//
// glTF draws a primitive without NORMAL with flat normals; the loader un-indexes it and ohref's
// skinning gives every posed triangle normalize((p1 − p0) × (p2 − p0)) of its posed corners
// (ref/pose/skinning.cpp). The transform-feedback output must carry the same normals: on a small
// bent, morphed strip written here (where the bind face normals skinned per vertex are far off),
// and on the Fox of ../shared/assets when it is there. Every test skips, saying why, where no EGL
// display or ES 3.0 context can be created.
#include "backends/gles/egl_context.h"
#include "backends/gles/gpu_scene.h"
#include "ref/pose/cpu_phase.h"
#include "ref/pose/skinning.h"
#include "ref/scene/facs.h"
#include "ref/scene/gltf_loader.h"
#include "tests/support/gltf_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace ohref::gles {
namespace {

using ref::testutil::kFloat;
using ref::testutil::kUByte;
using ref::testutil::kUShort;

// A 2 × 0.5 strip in the XY plane, 5 × 2 vertices, 8 triangles, no NORMAL; joint 1 (at x = 1)
// turned 75° about Y, the weights going from joint 0 to joint 1 along x, so the triangles between
// are sheared; one morph target ("jawOpen") lifting two vertices out of the plane.
std::string writeBentStrip(const ref::testutil::TempDir& dir) {
    ref::testutil::GltfBuilder b;
    std::vector<float> pos, weights, lift;
    std::vector<std::uint8_t> joints;
    for (int row = 0; row < 2; ++row)
        for (int col = 0; col < 5; ++col) {
            const float x = 0.5f * static_cast<float>(col), w1 = x / 2.0f;
            pos.insert(pos.end(), {x, 0.5f * static_cast<float>(row), 0.0f});
            joints.insert(joints.end(), {0, 1, 0, 0});
            weights.insert(weights.end(), {1.0f - w1, w1, 0.0f, 0.0f});
            const bool lifted = row == 1 && (col == 1 || col == 3);
            lift.insert(lift.end(), {0.0f, 0.0f, lifted ? 0.3f : 0.0f});
        }
    std::vector<std::uint16_t> indices;
    for (std::uint16_t c = 0; c < 4; ++c) indices.insert(indices.end(), {c, std::uint16_t(c + 1), std::uint16_t(c + 6),
                                                                         c, std::uint16_t(c + 6), std::uint16_t(c + 5)});
    const nlohmann::json attrs = {{"POSITION", b.accessor(pos, kFloat, "VEC3", 10)},
                                  {"JOINTS_0", b.accessor(joints, kUByte, "VEC4", 10)},
                                  {"WEIGHTS_0", b.accessor(weights, kFloat, "VEC4", 10)}};
    const int liftAccessor = b.accessor(lift, kFloat, "VEC3", 10);
    const int indexAccessor = b.accessor(indices, kUShort, "SCALAR", 24);
    const std::vector<float> inverseBind = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
                                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1};
    const int ibm = b.accessor(inverseBind, kFloat, "MAT4", 2);
    const nlohmann::json prim = {{"attributes", attrs},
                                 {"indices", indexAccessor},
                                 {"targets", {{{"POSITION", liftAccessor}}}}};
    b.json["meshes"] = {{{"name", "Strip"}, {"primitives", {prim}}, {"extras", {{"targetNames", {"jawOpen"}}}}}};
    const float half = 75.0f * 3.14159265f / 360.0f;
    b.json["nodes"] = {{{"name", "strip"}, {"mesh", 0}, {"skin", 0}},
                       {{"name", "root"}, {"children", {2}}},
                       {{"name", "bend"}, {"translation", {1, 0, 0}}, {"rotation", {0, std::sin(half), 0, std::cos(half)}}}};
    b.json["skins"] = {{{"joints", {1, 2}}, {"inverseBindMatrices", ibm}, {"skeleton", 1}}};
    b.json["scenes"] = {{{"nodes", {0, 1}}}};
    b.json["scene"] = 0;
    return b.writeGltf(dir, "bent_strip.gltf");
}

struct NormalDifferences {
    float gpu = 0.0f;       // the largest |GPU − CPU| over the flat primitives' posed normal components
    float perVertex = 0.0f; // the largest |per-vertex skinned bind normal − CPU|, the same components
    float others = 0.0f;    // the largest |GPU − CPU| over every other posed component
    int flatDraws = 0;
    std::size_t flatVertices = 0;
};

// Poses `scene` with ohref and by transform feedback, and compares the flat primitives' normals
// with ohref's, and with ohref's skinning of the same scene whose normals are skinned per vertex.
NormalDifferences compareFlatNormals(const ref::Scene& scene, const ref::Job& job) {
    const ref::CpuPhase cpu = ref::runCpuPhase(scene, job);
    ref::Scene perVertexScene = scene;
    for (ref::Mesh& m : perVertexScene.meshes)
        for (ref::Primitive& p : m.primitives) p.flatNormals = false;
    const ref::PosedScene perVertex = ref::skinScene(perVertexScene, cpu.pose, job.morphOrder);
    GpuScene gpu(std::span<const ref::Scene>(&scene, 1), cpu, job, /*deindexed=*/false);
    gpu.skin();
    NormalDifferences out;
    for (GpuDraw& d : gpu.draws()) {
        const ref::PosedMesh& mesh = cpu.posed.meshes[d.posedMesh];
        const ref::PosedPrimitive& want = mesh.primitives[d.primitive];
        const ref::PosedPrimitive* old = nullptr;
        for (const ref::PosedMesh& m : perVertex.meshes)
            if (m.node == mesh.node) old = &m.primitives[d.primitive];
        EXPECT_NE(old, nullptr);
        if (!old) return out;
        glBindBuffer(GL_ARRAY_BUFFER, d.posed.id());
        const auto* got = static_cast<const float*>(glMapBufferRange(GL_ARRAY_BUFFER, 0, d.vertices * 10 * sizeof(float), GL_MAP_READ_BIT));
        EXPECT_NE(got, nullptr);
        if (!got) return out;
        out.flatDraws += d.flat ? 1 : 0;
        if (d.flat) out.flatVertices += static_cast<std::size_t>(d.vertices);
        for (GLsizei v = 0; v < d.vertices; ++v)
            for (int c = 0; c < 3; ++c) {
                const float normal = std::fabs(got[v * 10 + 3 + c] - want.normals[v][c]);
                if (d.flat) {
                    out.gpu = std::max(out.gpu, normal);
                    out.perVertex = std::max(out.perVertex, std::fabs(old->normals[v][c] - want.normals[v][c]));
                } else {
                    out.others = std::max(out.others, normal);
                }
                out.others = std::max(out.others, std::fabs(got[v * 10 + c] - want.positions[v][c]));
                out.others = std::max(out.others, std::fabs(got[v * 10 + 6 + c] - want.tangents[v][c]));
            }
        glUnmapBuffer(GL_ARRAY_BUFFER);
    }
    return out;
}

TEST(GlesSkinning, FlatNormalsAreThePosedTrianglesOwn) {
    std::string why;
    if (!eglAvailable(&why)) GTEST_SKIP() << "no EGL display with OpenGL ES 3.0 here: " << why;
    ref::testutil::TempDir dir("ohref_gles_flat");
    const ref::LoadResult loaded = ref::loadGltf(writeBentStrip(dir));
    ASSERT_TRUE(loaded.scene.meshes.at(0).primitives.at(0).flatNormals);
    ref::Job job = ref::defaultJob();
    job.scene = dir.file("bent_strip.gltf");
    job.width = 64;
    job.height = 36;
    job.camera.position = {1.0f, 0.25f, 4.0f};
    job.camera.target = {1.0f, 0.25f, 0.0f};
    job.pose.morphWeights = {{ref::facsIndex("jawOpen"), 0.8f}};
    EglContext context;
    for (ref::MorphOrder order : {ref::MorphOrder::AfterSkinning, ref::MorphOrder::BeforeSkinning}) {
        job.morphOrder = order;
        const NormalDifferences d = compareFlatNormals(loaded.scene, job);
        std::printf("  bent strip, morphs %s skinning: flat normals |GPU - CPU| <= %.3g (per-vertex skinned: %.3g), "
                    "positions and tangents <= %.3g\n",
                    order == ref::MorphOrder::AfterSkinning ? "after" : "before", d.gpu, d.perVertex, d.others);
        ASSERT_EQ(d.flatDraws, 1);
        EXPECT_EQ(d.flatVertices, 24u);
        EXPECT_LE(d.gpu, 1e-6f);        // unit vectors: a few float ulps (the GPU may fuse a·b + c)
        EXPECT_GT(d.perVertex, 0.1f);   // the bind face normals skinned per vertex are far off
        EXPECT_LE(d.others, 1e-6f);     // positions and tangents as before
    }
}

TEST(GlesSkinning, FoxFlatNormalsMatchOhref) {
    const std::string fox = OHREF_SHARED_DIR "/assets/Fox/Fox.glb";
    if (!std::filesystem::exists(fox)) GTEST_SKIP() << "needs ../shared/assets: no " << fox;
    std::string why;
    if (!eglAvailable(&why)) GTEST_SKIP() << "no EGL display with OpenGL ES 3.0 here: " << why;
    const ref::LoadResult loaded = ref::loadGltf(fox);
    ref::Job job = ref::defaultJob();
    job.scene = fox;
    job.width = 320;
    job.height = 180;
    job.camera.position = {200.0f, 60.0f, -10.0f};  // golden/jobs/fox.json's view
    job.camera.target = {-10.0f, 35.0f, -10.0f};
    job.camera.near = 1.0f;
    job.camera.far = 1000.0f;
    EglContext context;
    for (float t : {0.4f, 1.0f, 2.3f}) {
        job.pose.time = t;
        const NormalDifferences d = compareFlatNormals(loaded.scene, job);
        std::printf("  Fox at %.1f s: %zu flat vertices, normals |GPU - CPU| <= %.3g (per-vertex skinned: %.3g), "
                    "positions and tangents <= %.3g\n",
                    t, d.flatVertices, d.gpu, d.perVertex, d.others);
        ASSERT_GE(d.flatDraws, 1);
        EXPECT_LE(d.gpu, 1e-5f);
        EXPECT_GT(d.perVertex, 0.1f);
        EXPECT_LE(d.others, 1e-4f);  // positions in centimetres, about 100 from the origin
    }
}

}  // namespace
}  // namespace ohref::gles
