// KTX2 textures in the frame: a glTF whose base colour is a one-level BC7 KTX2 renders the same
// frame, bit for bit, as the same scene with a PNG of the KTX2's decoded texels (BC7 texels are
// 8-bit RGBA, so the PNG holds them exactly; sRGB stays sRGB). The quad is magnified (λ < 0
// everywhere), so the PNG's generated mips are never sampled and the two paths must agree.
// Also: KHR_texture_basisu's source (required, with and without a PNG fallback), a BC5 normal
// map, and the same bits for any thread count.
#include "ref/frame/frame.h"
#include "ref/io/bc_decode.h"
#include "ref/io/output.h"
#include "ref/scene/gltf_loader.h"
#include "ref/scene/job.h"
#include "tests/support/gltf_test_util.h"
#include "tests/support/ktx2_writer.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <fstream>

namespace ohref::ref {
namespace {

using testutil::GltfBuilder;
using testutil::kFloat;
using testutil::kUShort;

void writeFile(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// A 1×1 quad facing +Z at the origin, UV (0,0) top-left, with tangents from the loader, and one
// material whose base colour is texture 0; `textures` and `images` are the test's.
GltfBuilder texturedQuad(const nlohmann::json& textures, const nlohmann::json& images, bool normalMap = false) {
    GltfBuilder b;
    nlohmann::json attrs = {
        {"POSITION", b.accessor(std::vector<float>{-0.5f, 0.5f, 0, 0.5f, 0.5f, 0, 0.5f, -0.5f, 0, -0.5f, -0.5f, 0},
                                kFloat, "VEC3", 4)},
        {"NORMAL", b.accessor(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 4)},
        {"TEXCOORD_0", b.accessor(std::vector<float>{0, 0, 1, 0, 1, 1, 0, 1}, kFloat, "VEC2", 4)}};
    const int indices = b.accessor(std::vector<std::uint16_t>{0, 3, 2, 0, 2, 1}, kUShort, "SCALAR", 6);
    nlohmann::json material = {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0},
                                                         {"roughnessFactor", 0.6}}}};
    if (normalMap) material["normalTexture"] = {{"index", 1}};
    b.json["materials"] = {material};
    b.json["meshes"] = {{{"primitives", {{{"attributes", attrs}, {"indices", indices}, {"material", 0}}}}}};
    b.json["nodes"] = {{{"mesh", 0}}};
    b.json["scenes"] = {{{"nodes", {0}}}};
    b.json["scene"] = 0;
    b.json["textures"] = textures;
    b.json["images"] = images;
    return b;
}

Job quadJob() {
    Job job = defaultJob();
    job.width = 64;
    job.height = 64;
    job.pose.clipsGiven = true;
    job.camera.position = {0.1f, -0.05f, 2.0f};
    job.camera.target = {0.0f, 0.0f, 0.0f};
    job.camera.near = 0.5f;
    job.camera.far = 5.0f;
    return job;
}

Frame render(const std::string& gltf, int threads = 0) {
    const LoadResult loaded = loadGltf(gltf);
    Job job = quadJob();
    job.scene = gltf;
    Frame frame;
    if (threads > 0)
        tbb::task_arena(threads).execute([&] { frame = renderFrame(loaded.scene, job, nullptr); });
    else
        frame = renderFrame(loaded.scene, job, nullptr);
    return frame;
}

struct Files {
    std::vector<std::uint8_t> bc7Blocks;
    std::string ktx2, png, otherPng;
};

// An 8×8 BC7_SRGB one-level KTX2, the PNG of its decoded texels, and a PNG of other texels.
Files writeTextures(const testing::TempDir& dir) {
    Files f;
    testutil::Ktx2Spec s;
    s.width = s.height = 8;
    f.bc7Blocks = testutil::someBc7Blocks(4, 7);
    s.levels = {f.bc7Blocks};
    f.ktx2 = dir.file("albedo.ktx2");
    writeFile(f.ktx2, testutil::writeKtx2(s));
    raster::Image<raster::Rgba8> texels = decodeBc7(f.bc7Blocks, 8, 8, "albedo");
    f.png = dir.file("albedo.png");
    writePng(f.png, texels);
    for (raster::Rgba8& p : texels.pixels) p.r = static_cast<std::uint8_t>(255 - p.r);
    f.otherPng = dir.file("other.png");
    writePng(f.otherPng, texels);
    return f;
}

TEST(Ktx2Frame, OneLevelBc7RendersAsThePngOfItsTexels) {
    const testing::TempDir dir("ktx2frame");
    const Files f = writeTextures(dir);
    // The KTX2 through KHR_texture_basisu (required, no fallback), the PNG through source.
    GltfBuilder k = texturedQuad({{{"extensions", {{"KHR_texture_basisu", {{"source", 0}}}}}}},
                                 {{{"uri", "albedo.ktx2"}, {"mimeType", "image/ktx2"}}});
    k.json["extensionsUsed"] = k.json["extensionsRequired"] = {"KHR_texture_basisu"};
    const Frame a = render(k.writeGltf(dir, "ktx2.gltf"));
    const Frame b = render(texturedQuad({{{"source", 0}}}, {{{"uri", "albedo.png"}}}).writeGltf(dir, "png.gltf"));
    const Frame c = render(texturedQuad({{{"source", 0}}}, {{{"uri", "other.png"}}}).writeGltf(dir, "other.gltf"));
    ASSERT_EQ(a.buffers.hdrColor.pixels.size(), 64u * 64u);
    EXPECT_TRUE(a.buffers.hdrColor.pixels == b.buffers.hdrColor.pixels);
    EXPECT_EQ(a.buffers.finalImage.pixels, b.buffers.finalImage.pixels);
    // The comparison can fail: other texels give another frame.
    EXPECT_FALSE(a.buffers.finalImage.pixels == c.buffers.finalImage.pixels);
    // The quad covers much of the frame (the texture is seen, magnified).
    int covered = 0;
    for (std::uint32_t id : a.buffers.visibility.triangle) covered += id != raster::kNoTriangle;
    EXPECT_GT(covered, 64 * 64 / 4);
}

TEST(Ktx2Frame, ADecodableKtx2IsPreferredToTheFallbackSource) {
    const testing::TempDir dir("ktx2frame");
    const Files f = writeTextures(dir);
    // source: the other PNG (the fallback); the extension's source: the KTX2, which ohref decodes.
    GltfBuilder both = texturedQuad({{{"source", 1}, {"extensions", {{"KHR_texture_basisu", {{"source", 0}}}}}}},
                                    {{{"uri", "albedo.ktx2"}}, {{"uri", "other.png"}}});
    both.json["extensionsUsed"] = {"KHR_texture_basisu"};
    const std::string path = both.writeGltf(dir, "both.gltf");
    const LoadResult loaded = loadGltf(path);
    EXPECT_EQ(loaded.scene.materials[0].baseColorTexture.texture, 0);
    EXPECT_EQ(loaded.scene.textures[0].format, "KTX2 BC7_SRGB");
    const Frame a = render(path);
    const Frame b = render(texturedQuad({{{"source", 0}}}, {{{"uri", "albedo.png"}}}).writeGltf(dir, "png.gltf"));
    EXPECT_EQ(a.buffers.finalImage.pixels, b.buffers.finalImage.pixels);
}

TEST(Ktx2Frame, Bc5NormalMapShadesAndAnyThreadCountGivesTheSameBits) {
    const testing::TempDir dir("ktx2frame");
    const Files f = writeTextures(dir);
    // A BC5 normal map, 8×8 with 4 levels (its own mips), tilted in x: red 200..255, green 128.
    testutil::Ktx2Spec s;
    s.vkFormat = 141, s.model = 132, s.transfer = 1;
    s.width = s.height = 8, s.levelCount = 4;
    for (int l = 0; l < 4; ++l) {
        const int blocks = l == 0 ? 4 : 1;
        std::vector<std::uint8_t> level(16 * blocks, 0);
        for (int b = 0; b < blocks; ++b) {
            level[16 * b] = 255, level[16 * b + 1] = 200;          // red: indices 0 → 255
            level[16 * b + 8] = 128, level[16 * b + 9] = 128;      // green: 128
        }
        s.levels.push_back(level);
    }
    writeFile(dir.file("normal.ktx2"), testutil::writeKtx2(s));
    const nlohmann::json images = {{{"uri", "albedo.ktx2"}}, {{"uri", "normal.ktx2"}}};
    const std::string with = texturedQuad({{{"source", 0}}, {{"source", 1}}}, images, true).writeGltf(dir, "n.gltf");
    const std::string without = texturedQuad({{{"source", 0}}}, {{{"uri", "albedo.ktx2"}}}).writeGltf(dir, "plain.gltf");
    const LoadResult loaded = loadGltf(with);
    ASSERT_EQ(loaded.scene.textures[1].levels->levels.size(), 4u);
    EXPECT_EQ(loaded.scene.textures[1].levels->levels[3].pixels[0].r, 1.0f);
    const Frame one = render(with, 1), many = render(with, 4);
    EXPECT_TRUE(one.buffers.hdrColor.pixels == many.buffers.hdrColor.pixels);
    EXPECT_EQ(one.buffers.finalImage.pixels, many.buffers.finalImage.pixels);
    EXPECT_FALSE(one.buffers.finalImage.pixels == render(without).buffers.finalImage.pixels);
}

}  // namespace
}  // namespace ohref::ref
