// The glTF loader on small files built in the test (tests/support/gltf_test_util.h): what it reads,
// what it decodes, and the InputError or warning each bad input gives. The real assets:
// gltf_assets_test.cpp.
#include "ref/scene/gltf_loader.h"

#include "ref/io/error.h"
#include "tests/support/input_error.h"
#include "ref/scene/facs.h"
#include "tests/support/gltf_test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace ohref::ref {
namespace {

using testutil::GltfBuilder;
using testutil::kFloat;
using testutil::kUByte;
using testutil::kUShort;
using testutil::TempDir;
using testutil::triangle;

using testutil::contains;
template <class F>
std::string errorOf(F&& f) {
    return testutil::inputErrorOf(f);
}

// The builder's base file loads: the fixture itself is valid.
TEST(GltfLoader, TinyTriangleLoads) {
    TempDir dir;
    const LoadResult r = loadGltf(triangle().writeGltf(dir));
    ASSERT_EQ(r.scene.meshes.size(), 1u);
    const Primitive& p = r.scene.meshes[0].primitives[0];
    EXPECT_EQ(p.positions.size(), 3u);
    EXPECT_EQ(p.indices, (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(p.tangents.size(), 3u);
    EXPECT_EQ(r.scene.roots, std::vector<int>{0});
    EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
}

// docs/architecture.md §5: every bad input names its file.
TEST(GltfLoader, MissingFileIsAnInputError) {
    const std::string msg = errorOf([] { loadGltf("/nonexistent/ohref/missing.glb"); });
    EXPECT_TRUE(contains(msg, "/nonexistent/ohref/missing.glb: cannot read")) << msg;
}

// A .glb whose BIN chunk is shorter than buffer 0's byteLength.
TEST(GltfLoader, GlbBufferShorterThanByteLengthIsAnInputError) {
    TempDir dir;
    GltfBuilder b = triangle();
    b.json["buffers"] = {{{"byteLength", b.bin.size() + 16}}};
    const std::string path = dir.file("short.glb");
    testutil::writeBytes(path, b.glbBytes());
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": truncated")) << msg;
}

// A .glb cut short of the length its header states.
TEST(GltfLoader, TruncatedGlbIsAnInputError) {
    TempDir dir;
    const std::string bytes = triangle().glbBytes();
    const std::string path = dir.file("cut.glb");
    testutil::writeBytes(path, bytes.substr(0, bytes.size() - 10));
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": truncated")) << msg;
}

// An external .bin shorter than its buffer's byteLength.
TEST(GltfLoader, TruncatedBinIsAnInputError) {
    TempDir dir;
    GltfBuilder b = triangle();
    testutil::writeBytes(dir.file("test.bin"), b.bin.substr(0, b.bin.size() - 8));
    b.json["buffers"] = {{{"byteLength", b.bin.size()}, {"uri", "test.bin"}}};
    const std::string path = b.writeGltf(dir);
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": truncated")) << msg;
    EXPECT_TRUE(contains(msg, "test.bin")) << msg;
}

TEST(GltfLoader, MalformedJsonIsAnInputError) {
    TempDir dir;
    const std::string path = dir.file("bad.gltf");
    testutil::writeBytes(path, "{\"asset\": {\"version\": \"2.0\"},");
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": malformed JSON")) << msg;
}

// glTF §3.6.2: offset + stride × (count - 1) + element size must lie in the bufferView.
TEST(GltfLoader, AccessorBeyondItsBufferViewIsAnInputError) {
    TempDir dir;
    GltfBuilder b = triangle();
    b.json["accessors"][0]["byteOffset"] = 8;
    const std::string path = b.writeGltf(dir);
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": accessor 0 (POSITION)")) << msg;
    EXPECT_TRUE(contains(msg, "beyond bufferView 0 (36 bytes)")) << msg;
}

// A skinned triangle: JOINTS_0 (ubyte) and WEIGHTS_0 on two joint nodes 1 and 2.
GltfBuilder skinnedTriangle(std::vector<std::uint8_t> joints, std::vector<float> weights) {
    GltfBuilder b = triangle();
    auto& attrs = b.json["meshes"][0]["primitives"][0]["attributes"];
    attrs["JOINTS_0"] = b.accessor(joints, kUByte, "VEC4", 3);
    attrs["WEIGHTS_0"] = b.accessor(weights, kFloat, "VEC4", 3);
    b.json["nodes"] = {{{"mesh", 0}, {"skin", 0}}, {{"name", "j0"}, {"children", {2}}}, {{"name", "j1"}}};
    b.json["scenes"][0]["nodes"] = {0, 1};
    b.json["skins"] = {{{"joints", {1, 2}}}};
    return b;
}

TEST(GltfLoader, JointIndexBeyondTheSkinIsAnInputError) {
    TempDir dir;
    const std::string path =
        skinnedTriangle({0, 0, 0, 0, 1, 0, 0, 0, 5, 0, 0, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}).writeGltf(dir);
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": mesh 0 (\"Tri\"): accessor 4 (JOINTS_0): index 5 exceeds skin joints (2)"))
        << msg;
}

// glTF 2.0 §3.7.3.3: weights must sum to one. The loader divides the vertices off by more than
// 1e-3 by their sum (docs/scene.md) and says so once per primitive, with count and first offender.
TEST(GltfLoader, WeightsNotSummingToOneAreNormalisedWithOneWarning) {
    TempDir dir;
    const std::string path =
        skinnedTriangle({0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, {0.5f, 0.5f, 0, 0, 0.5f, 0.4f, 0, 0, 1.5f, 0, 0, 0})
            .writeGltf(dir);
    const LoadResult r = loadGltf(path);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_EQ(r.warnings[0], path +
                                 ": mesh 0 (\"Tri\") primitive 0: 2 of 3 vertices have WEIGHTS_0 not summing to 1 ± 1e-3 "
                                 "(first: vertex 1, sum 0.9000; furthest: sum 1.5000): normalised to w / sum");
    const std::vector<glm::vec4>& w = r.scene.meshes[0].primitives[0].weights;
    EXPECT_EQ(w[0], glm::vec4(0.5f, 0.5f, 0.0f, 0.0f));  // within the tolerance: untouched
    EXPECT_NEAR(w[1].x, 5.0f / 9.0f, 1e-6f);
    EXPECT_NEAR(w[1].y, 4.0f / 9.0f, 1e-6f);
    EXPECT_EQ(w[2], glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));  // 1.5 / 1.5
    EXPECT_EQ(r.scene.skins[0].joints, (std::vector<int>{1, 2}));
    EXPECT_EQ(r.scene.nodes[2].parent, 1);
    EXPECT_EQ(r.scene.skins[0].inverseBind[1], glm::mat4(1.0f));  // identity without inverseBindMatrices
}

// `skinning.normalizeWeights: false` (GltfLoadOptions) keeps the weights as stored, still warning;
// a vertex whose weights sum to zero is never divided.
TEST(GltfLoader, WeightsAreKeptAsGivenWhenNormalisingIsOff) {
    TempDir dir;
    const std::string path =
        skinnedTriangle({0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, {0.5f, 0.5f, 0, 0, 0.5f, 0.4f, 0, 0, 0, 0, 0, 0})
            .writeGltf(dir);
    const LoadResult kept = loadGltf(path, GltfLoadOptions{false});
    ASSERT_EQ(kept.warnings.size(), 1u);
    EXPECT_TRUE(contains(kept.warnings[0], "2 of 3 vertices have WEIGHTS_0 not summing to 1 ± 1e-3 (first: vertex 1, "
                                           "sum 0.9000; furthest: sum 0.0000): used as given "
                                           "(skinning.normalizeWeights is false)"))
        << kept.warnings[0];
    EXPECT_EQ(kept.scene.meshes[0].primitives[0].weights[1], glm::vec4(0.5f, 0.4f, 0.0f, 0.0f));
    const LoadResult normalised = loadGltf(path);
    ASSERT_EQ(normalised.warnings.size(), 1u);
    EXPECT_TRUE(contains(normalised.warnings[0], "normalised to w / sum; 1 with a sum that is not positive kept as given"))
        << normalised.warnings[0];
    EXPECT_EQ(normalised.scene.meshes[0].primitives[0].weights[2], glm::vec4(0.0f));
}

TEST(GltfLoader, NonFinitePositionIsAnInputError) {
    TempDir dir;
    GltfBuilder b = triangle();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(b.bin.data() + 7 * sizeof(float), &nan, sizeof nan);  // vertex 2, y
    const std::string path = b.writeGltf(dir);
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": mesh 0 (\"Tri\") primitive 0: accessor 0 (POSITION): vertex 2 is not finite"))
        << msg;
}

TEST(GltfLoader, UndecodableTextureIsAnInputErrorNamingTheImage) {
    TempDir dir;
    GltfBuilder b = triangle();
    b.json["images"] = {{{"name", "albedo"}, {"uri", "data:image/png;base64," + testutil::base64("not a png at all")}}};
    b.json["textures"] = {{{"source", 0}}};
    b.json["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    b.json["meshes"][0]["primitives"][0]["material"] = 0;
    const std::string path = b.writeGltf(dir);
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": image 0 (\"albedo\"): does not decode")) << msg;
}

// The message lists every unsupported required extension, and only those.
TEST(GltfLoader, UnsupportedRequiredExtensionsAreAllNamed) {
    TempDir dir;
    GltfBuilder b = triangle();
    b.json["extensionsRequired"] = {"EXT_foo", "KHR_materials_emissive_strength", "EXT_bar"};
    b.json["extensionsUsed"] = b.json["extensionsRequired"];
    const std::string path = b.writeGltf(dir);
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": extensionsRequired: unsupported extensions EXT_foo, EXT_bar (")) << msg;
}

TEST(GltfLoader, IndexBeyondVertexCountIsAnInputError) {
    TempDir dir;
    GltfBuilder b = triangle();
    const std::uint16_t bad = 7;
    const std::size_t at = b.json["bufferViews"][3]["byteOffset"].get<std::size_t>();
    std::memcpy(b.bin.data() + at + 2, &bad, 2);  // the second index
    const std::string path = b.writeGltf(dir);
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": accessor 3 (indices): index 7 exceeds vertex count (3)")) << msg;
}

TEST(GltfLoader, OutOfRangeReferencesAreInputErrors) {
    TempDir dir;
    GltfBuilder b = triangle();
    b.json["nodes"][0]["mesh"] = 4;
    const std::string path = b.writeGltf(dir, "mesh.gltf");
    EXPECT_TRUE(contains(errorOf([&] { loadGltf(path); }), "node 0 (\"root\"): mesh 4 does not exist"));
    GltfBuilder c = triangle();
    c.json["meshes"][0]["primitives"][0]["material"] = 2;
    const std::string path2 = c.writeGltf(dir, "material.gltf");
    EXPECT_TRUE(contains(errorOf([&] { loadGltf(path2); }), "material 2 does not exist"));
}

TEST(GltfLoader, NodeCycleIsAnInputError) {
    TempDir dir;
    GltfBuilder b = triangle();
    b.json["nodes"] = {{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}};
    const std::string path = b.writeGltf(dir);
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": node hierarchy")) << msg;
}

// glTF §3.7.2.1: no NORMAL means flat normals, so the triangle is un-indexed with its face normal.
TEST(GltfLoader, FlatNormalsForAPrimitiveWithoutNormals) {
    TempDir dir;
    GltfBuilder b = triangle(false);
    b.json["meshes"][0]["primitives"][0]["indices"] = nlohmann::json();  // drop: non-indexed
    b.json["meshes"][0]["primitives"][0].erase("indices");
    const LoadResult r = loadGltf(b.writeGltf(dir));
    const Primitive& p = r.scene.meshes[0].primitives[0];
    ASSERT_EQ(p.normals.size(), 3u);
    for (const glm::vec3& n : p.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
    EXPECT_EQ(p.indices, (std::vector<std::uint32_t>{0, 1, 2}));
    // Tangents from the UVs: u grows along +X.
    EXPECT_EQ(glm::vec3(p.tangents[0]), glm::vec3(1, 0, 0));
}

// glTF §3.6.2.3: sparse values replace the base accessor's elements at the sparse indices.
TEST(GltfLoader, SparseAccessorIsApplied) {
    TempDir dir;
    GltfBuilder b = triangle();
    const std::vector<std::uint16_t> idx = {1};
    const std::vector<float> val = {2.0f, 0.5f, 0.0f};
    const int iv = b.view(idx.data(), 2), vv = b.view(val.data(), 12);
    b.json["accessors"][0]["sparse"] = {
        {"count", 1}, {"indices", {{"bufferView", iv}, {"componentType", kUShort}}}, {"values", {{"bufferView", vv}}}};
    const LoadResult r = loadGltf(b.writeGltf(dir));
    EXPECT_EQ(r.scene.meshes[0].primitives[0].positions[1], glm::vec3(2.0f, 0.5f, 0.0f));
    EXPECT_EQ(r.scene.meshes[0].primitives[0].positions[2], glm::vec3(0.0f, 1.0f, 0.0f));
}

// glTF §3.11: normalized UNSIGNED_BYTE c decodes to c / 255.
TEST(GltfLoader, NormalizedUnsignedByteIsDecoded) {
    TempDir dir;
    GltfBuilder b = triangle();
    b.json["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] =
        b.accessor(std::vector<std::uint8_t>{0, 255, 255, 255, 51, 0, 0, 0}, kUByte, "VEC2", 3, true);
    // Byte attributes need 4-byte aligned elements: stride 4 (glTF §3.6.2.4).
    b.json["bufferViews"].back()["byteStride"] = 4;
    b.json["bufferViews"].back()["byteLength"] = 12;
    b.bin.append(4, '\0');
    const std::vector<std::uint8_t> data = {0, 255, 0, 0, 255, 255, 0, 0, 51, 0, 0, 0};
    std::memcpy(b.bin.data() + b.json["bufferViews"].back()["byteOffset"].get<std::size_t>(), data.data(), data.size());
    const LoadResult r = loadGltf(b.writeGltf(dir));
    const auto& uv = r.scene.meshes[0].primitives[0].uv0;
    EXPECT_EQ(uv[0], glm::vec2(0.0f, 1.0f));
    EXPECT_EQ(uv[2].x, 51.0f / 255.0f);
}

// KHR_mesh_quantization: integer POSITION as is, normalized BYTE normals as max(c/127, -1).
TEST(GltfLoader, QuantizedAttributesAreDecoded) {
    TempDir dir;
    GltfBuilder b = triangle();
    auto& attrs = b.json["meshes"][0]["primitives"][0]["attributes"];
    // SHORT VEC3 positions padded to 8-byte elements, BYTE VEC3 normals padded to 4 bytes.
    attrs["POSITION"] = b.accessor(std::vector<std::int16_t>{0, 0, 0, 0, 300, 0, 0, 0, 0, -300, 0, 0}, 5122, "VEC3", 3);
    b.json["bufferViews"].back()["byteStride"] = 8;
    attrs["NORMAL"] =
        b.accessor(std::vector<std::int8_t>{0, 0, 127, 0, 0, 0, -128, 0, 0, 0, -127, 0}, 5120, "VEC3", 3, true);
    b.json["bufferViews"].back()["byteStride"] = 4;
    b.json["extensionsUsed"] = {"KHR_mesh_quantization"};
    b.json["extensionsRequired"] = {"KHR_mesh_quantization"};
    const LoadResult r = loadGltf(b.writeGltf(dir));
    const Primitive& p = r.scene.meshes[0].primitives[0];
    EXPECT_EQ(p.positions[1], glm::vec3(300, 0, 0));
    EXPECT_EQ(p.positions[2], glm::vec3(0, -300, 0));
    EXPECT_EQ(p.normals[0], glm::vec3(0, 0, 1));
    EXPECT_EQ(p.normals[1].z, -1.0f);  // -128 clamps to -1
    EXPECT_EQ(p.normals[2].z, -1.0f);
    EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
}

// A corrupt count is refused before it becomes an allocation or a read.
TEST(GltfLoader, ImplausibleAccessorCountIsAnInputError) {
    TempDir dir;
    GltfBuilder b = triangle();
    b.json["accessors"][0]["count"] = 4000000000u;
    const std::string path = b.writeGltf(dir);
    const std::string msg = errorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": accessor 0 (POSITION)")) << msg;
}

// docs/pipeline.md §2 and docs/scene.md: FACS names with _L/_R map; a target with another name, or
// a second target for one FACS weight, carries none (-1: it has a weight of its own), the second
// with a warning naming both.
TEST(GltfLoader, FacsVariantNamesAreMapped) {
    TempDir dir;
    GltfBuilder b = triangle();
    const std::vector<float> delta(9, 0.25f);
    const int t0 = b.accessor(delta, kFloat, "VEC3", 3), t1 = b.accessor(delta, kFloat, "VEC3", 3);
    const int t2 = b.accessor(delta, kFloat, "VEC3", 3);
    b.json["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", t0}}, {{"POSITION", t1}}, {{"POSITION", t2}}};
    b.json["meshes"][0]["extras"] = {{"targetNames", {"eyeBlink_L", "viseme_aa", "EyeBlinkLeft"}}};
    b.json["meshes"][0]["weights"] = {0.5, 0.0, 0.25};
    const LoadResult r = loadGltf(b.writeGltf(dir));
    const Mesh& m = r.scene.meshes[0];
    EXPECT_EQ(m.targetFacs, (std::vector<int>{facsIndex("eyeBlinkLeft"), -1, -1}));
    EXPECT_EQ(m.targetFacs[0], 8);
    EXPECT_EQ(m.weights, (std::vector<float>{0.5f, 0.0f, 0.25f}));
    EXPECT_EQ(m.primitives[0].targets[1].positions[2], glm::vec3(0.25f));
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_TRUE(contains(r.warnings[0], "morph targets 0 (\"eyeBlink_L\") and 2 (\"EyeBlinkLeft\") both name the FACS "
                                        "weight eyeBlinkLeft: the first carries it, the second keeps a weight of its own"))
        << r.warnings[0];
}

// glTF §3.7.2.1: strip triangle i is (p_i, p_{i+1+i%2}, p_{i+2-i%2}), as a list.
TEST(GltfLoader, TriangleStripBecomesAList) {
    TempDir dir;
    GltfBuilder b = triangle();
    b.json["accessors"][0]["count"] = 3;
    auto& prim = b.json["meshes"][0]["primitives"][0];
    prim["mode"] = 5;
    const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    prim["attributes"] = {{"POSITION", b.accessor(pos, kFloat, "VEC3", 4)},
                          {"NORMAL", b.accessor(std::vector<float>(12, 0.0f), kFloat, "VEC3", 4)}};
    prim.erase("indices");
    const LoadResult r = loadGltf(b.writeGltf(dir));
    EXPECT_EQ(r.scene.meshes[0].primitives[0].indices, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2}));
}

// Materials: factors, emissive strength and extras.sss; a texture with the default sampler.
TEST(GltfLoader, MaterialFactorsAndExtras) {
    TempDir dir;
    GltfBuilder b = triangle();
    b.json["materials"] = {{{"name", "skin"},
                            {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 1, 1}}, {"metallicFactor", 0.0}}},
                            {"emissiveFactor", {1, 0, 0}},
                            {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4.0}}}}},
                            {"alphaMode", "MASK"},
                            {"extras", {{"sss", true}}}}};
    b.json["nodes"][0]["extras"] = {{"background", true}};
    const LoadResult r = loadGltf(b.writeGltf(dir));
    const Material& m = r.scene.materials[0];
    EXPECT_EQ(m.baseColorFactor, glm::vec4(0.5f, 0.25f, 1, 1));
    EXPECT_EQ(m.metallicFactor, 0.0f);
    EXPECT_EQ(m.emissiveStrength, 4.0f);
    EXPECT_EQ(m.alphaMode, AlphaMode::Mask);
    EXPECT_TRUE(m.sss);
    EXPECT_TRUE(r.scene.nodes[0].background);
}

// docs/scene.md "Textures": grey expands to (g, g, g, 255) and 16 bits round to 8:
// 32896 = 128·257 gives 128, 1000 gives round(1000/257) = 4, 65535 gives 255.
TEST(GltfLoader, SixteenBitGreyPngBecomesRgba8) {
    TempDir dir;
    const std::string png = dir.file("grey16.png");
    const std::vector<std::uint16_t> pixels = {32896, 1000, 65535};
    auto out = OIIO::ImageOutput::create(png);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(png, OIIO::ImageSpec(3, 1, 1, OIIO::TypeDesc::UINT16)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT16, pixels.data()));
    out->close();
    GltfBuilder b = triangle();
    b.json["images"] = {{{"uri", "grey16.png"}}};
    b.json["textures"] = {{{"source", 0}}};
    const LoadResult r = loadGltf(b.writeGltf(dir));
    ASSERT_EQ(r.scene.textures.size(), 1u);
    const auto& img = r.scene.textures[0].image;
    ASSERT_EQ(img.width, 3);
    EXPECT_EQ(img(0, 0), (raster::Rgba8{128, 128, 128, 255}));
    EXPECT_EQ(img(1, 0), (raster::Rgba8{4, 4, 4, 255}));
    EXPECT_EQ(img(2, 0), (raster::Rgba8{255, 255, 255, 255}));
    EXPECT_EQ(r.scene.textures[0].name, "grey16.png");
}

// A 1×1 RGBA8 PNG in `dir`, for materials that need a decodable texture.
std::string writeTinyPng(const TempDir& dir) {
    const std::string png = dir.file("tiny.png");
    const std::uint8_t pixel[4] = {10, 20, 30, 255};
    auto out = OIIO::ImageOutput::create(png);
    EXPECT_TRUE(out && out->open(png, OIIO::ImageSpec(1, 1, 4, OIIO::TypeDesc::UINT8)) &&
                out->write_image(OIIO::TypeDesc::UINT8, pixel));
    if (out) out->close();
    return "tiny.png";
}

// KHR_texture_transform on every textureInfo (docs/scene.md "Extensions"): offset, rotation and
// scale as float, defaults where absent, and its texCoord overriding the textureInfo's (kept as
// texCoordFallback). A required KHR_texture_transform is accepted.
TEST(GltfLoader, TextureTransformOnEveryTextureInfo) {
    TempDir dir;
    GltfBuilder b = triangle();
    b.json["images"] = {{{"uri", writeTinyPng(dir)}}};
    b.json["textures"] = {{{"source", 0}}};
    const nlohmann::json full = {{"offset", {0.25, -0.5}}, {"rotation", 1.5}, {"scale", {2, 3}}, {"texCoord", 1}};
    b.json["materials"] = {
        {{"pbrMetallicRoughness",
          {{"baseColorTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", full}}}}},
           {"metallicRoughnessTexture",
            {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"scale", {0.5, 0.5}}}}}}}}}},
         {"normalTexture", {{"index", 0}, {"scale", 0.5}, {"extensions", {{"KHR_texture_transform", {{"rotation", 0.1}}}}}}},
         {"occlusionTexture",
          {{"index", 0}, {"texCoord", 1}, {"extensions", {{"KHR_texture_transform", {{"texCoord", 0}}}}}}},
         {"emissiveTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", nlohmann::json::object()}}}}}}};
    b.json["extensionsUsed"] = {"KHR_texture_transform"};
    b.json["extensionsRequired"] = {"KHR_texture_transform"};
    const LoadResult r = loadGltf(b.writeGltf(dir));
    EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
    const Material& m = r.scene.materials[0];
    EXPECT_TRUE(m.baseColorTexture.hasTransform);
    EXPECT_EQ(m.baseColorTexture.offset, glm::vec2(0.25f, -0.5f));
    EXPECT_EQ(m.baseColorTexture.rotation, 1.5f);
    EXPECT_EQ(m.baseColorTexture.transformScale, glm::vec2(2.0f, 3.0f));
    EXPECT_EQ(m.baseColorTexture.texCoord, 1);
    EXPECT_EQ(m.baseColorTexture.texCoordFallback, 0);
    EXPECT_EQ(m.metallicRoughnessTexture.transformScale, glm::vec2(0.5f));
    EXPECT_EQ(m.metallicRoughnessTexture.offset, glm::vec2(0.0f));
    EXPECT_EQ(m.metallicRoughnessTexture.texCoordFallback, -1);
    EXPECT_EQ(m.normalTexture.rotation, 0.1f);
    EXPECT_EQ(m.normalTexture.scale, 0.5f);
    EXPECT_EQ(m.occlusionTexture.texCoord, 0);
    EXPECT_EQ(m.occlusionTexture.texCoordFallback, 1);
    EXPECT_TRUE(m.emissiveTexture.hasTransform);
    EXPECT_EQ(m.emissiveTexture.transformScale, glm::vec2(1.0f));
}

// A malformed KHR_texture_transform is an InputError naming the slot and the value, not repaired.
TEST(GltfLoader, MalformedTextureTransformIsAnInputError) {
    TempDir dir;
    for (const auto& [ext, what] : std::vector<std::pair<nlohmann::json, std::string>>{
             {{{"offset", {1}}}, "KHR_texture_transform: offset: expected an array of 2 numbers"},
             {{{"scale", {1, "x"}}}, "KHR_texture_transform: scale[1]: expected a finite number"},
             {{{"rotation", "half"}}, "KHR_texture_transform: rotation: expected a finite number"},
             {{{"texCoord", -1}}, "KHR_texture_transform: texCoord: expected a non-negative integer"}}) {
        GltfBuilder b = triangle();
        b.json["images"] = {{{"uri", writeTinyPng(dir)}}};
        b.json["textures"] = {{{"source", 0}}};
        b.json["materials"] = {
            {{"name", "m"}, {"emissiveTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", ext}}}}}}};
        const std::string path = b.writeGltf(dir);
        const std::string msg = errorOf([&] { loadGltf(path); });
        EXPECT_TRUE(contains(msg, path + ": material 0 (\"m\"): emissiveTexture: texture 0: " + what)) << msg;
    }
}

// glTF §3.11: animation outputs may be normalized integers; rotations as SHORT decode by
// max(c/32767, -1); weights take the target count as components; CUBICSPLINE keeps triples.
TEST(GltfLoader, AnimationOutputsAreDecoded) {
    TempDir dir;
    GltfBuilder b = triangle();
    const std::vector<float> delta(9, 0.5f);
    b.json["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", b.accessor(delta, kFloat, "VEC3", 3)}},
                                                       {{"POSITION", b.accessor(delta, kFloat, "VEC3", 3)}}};
    const int times = b.accessor(std::vector<float>{0.0f, 2.0f}, kFloat, "SCALAR", 2);
    const int rot = b.accessor(std::vector<std::int16_t>{0, 0, 0, 32767, 0, -32768, 0, 16384}, 5122, "VEC4", 2, true);
    const int wts = b.accessor(std::vector<float>(12, 0.25f), kFloat, "SCALAR", 12);
    b.json["animations"] = {{{"name", "clip"},
                             {"samplers", {{{"input", times}, {"output", rot}},
                                           {{"input", times}, {"output", wts}, {"interpolation", "CUBICSPLINE"}}}},
                             {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}},
                                           {{"sampler", 1}, {"target", {{"node", 0}, {"path", "weights"}}}}}}}};
    const LoadResult r = loadGltf(b.writeGltf(dir));
    ASSERT_EQ(r.scene.animations.size(), 1u);
    const Animation& a = r.scene.animations[0];
    EXPECT_EQ(a.samplers[0].components, 4);
    EXPECT_EQ(a.samplers[0].output[3], 1.0f);
    EXPECT_EQ(a.samplers[0].output[5], -1.0f);
    EXPECT_EQ(a.samplers[0].output[7], 16384.0f / 32767.0f);
    EXPECT_EQ(a.samplers[1].components, 2);
    EXPECT_EQ(a.samplers[1].interpolation, Interpolation::CubicSpline);
    EXPECT_EQ(a.samplers[1].output.size(), 12u);
    EXPECT_EQ(a.duration(), 2.0f);
    EXPECT_EQ(r.scene.findAnimation("clip"), 0);
}

}  // namespace
}  // namespace ohref::ref
