// ref/scene/gltf_quantization_test.cpp: KHR_mesh_quantization and glTF's normalized-integer
// animation outputs. Every attribute the extension widens (POSITION, NORMAL, TANGENT,
// TEXCOORD_0, morph target POSITION/NORMAL deltas) in each of BYTE, UNSIGNED_BYTE, SHORT and
// UNSIGNED_SHORT, normalized and not where the extension allows it, each element padded to
// 4 bytes as glTF asks; and rotation and weights outputs in the four normalized types. The
// expected values are glTF 2.0's formulas: c as it is when not normalized; c/255, c/65535,
// max(c/127, -1), max(c/32767, -1) when normalized.
#include "ref/scene/gltf_loader.h"

#include "ref/io/error.h"
#include "tests/support/gltf_test_util.h"
#include "tests/support/input_error.h"

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

using testutil::contains;
using testutil::GltfBuilder;
using testutil::TempDir;
using testutil::triangle;

constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123;

int sizeOf(int type) { return type == kByte || type == kUByte ? 1 : 2; }
bool isSigned(int type) { return type == kByte || type == kShort; }

// The extremes and a few ordinary values of `type`, 12 of them (3 vertices × up to 4 components).
std::vector<int> valuesOf(int type) {
    switch (type) {
        case kByte: return {-128, 127, -1, 0, 5, -5, 2, -127, 64, 1, -64, 100};
        case kUByte: return {0, 255, 1, 128, 5, 200, 2, 254, 64, 3, 17, 100};
        case kShort: return {-32768, 32767, -1, 0, 500, -500, 2, -32767, 6400, 1, -64, 10000};
        default: return {0, 65535, 1, 32768, 500, 20000, 2, 65534, 6400, 3, 17, 10000};
    }
}

float expected(int type, bool normalized, int c) {
    if (!normalized) return static_cast<float>(c);
    switch (type) {
        case kByte: return std::max(static_cast<float>(c) / 127.0f, -1.0f);
        case kUByte: return static_cast<float>(c) / 255.0f;
        case kShort: return std::max(static_cast<float>(c) / 32767.0f, -1.0f);
        default: return static_cast<float>(c) / 65535.0f;
    }
}

// An accessor of 3 elements of `components` values of `type`, each element padded to 4 bytes.
int quantized(GltfBuilder& b, int type, int components, bool normalized, const std::vector<int>& values) {
    const int size = sizeOf(type), stride = (components * size + 3) / 4 * 4;
    std::vector<unsigned char> bytes(3 * stride, 0);
    for (int v = 0; v < 3; ++v)
        for (int c = 0; c < components; ++c) {
            const int x = values[v * components + c];
            if (size == 1) {
                bytes[v * stride + c] = static_cast<unsigned char>(x);
            } else {
                const std::uint16_t u = static_cast<std::uint16_t>(x);
                std::memcpy(&bytes[v * stride + c * 2], &u, 2);
            }
        }
    const int view = b.view(bytes.data(), bytes.size());
    b.json["bufferViews"][view]["byteStride"] = stride;
    nlohmann::json acc = {{"bufferView", view}, {"componentType", type}, {"type", components == 2   ? "VEC2"
                                                                                 : components == 3 ? "VEC3"
                                                                                                   : "VEC4"},
                          {"count", 3}};
    if (normalized) acc["normalized"] = true;
    b.json["accessors"].push_back(acc);
    return static_cast<int>(b.json["accessors"].size()) - 1;
}

TEST(GltfQuantization, EveryIntegerTypeOfEveryQuantizedAttributeDecodes) {
    TempDir dir;
    for (int type : {kByte, kUByte, kShort, kUShort})
        for (bool normalized : {false, true}) {
            SCOPED_TRACE("componentType " + std::to_string(type) + (normalized ? " normalized" : ""));
            const std::vector<int> values = valuesOf(type);
            GltfBuilder b = triangle();
            b.json["extensionsUsed"] = {"KHR_mesh_quantization"};
            b.json["extensionsRequired"] = {"KHR_mesh_quantization"};
            auto& prim = b.json["meshes"][0]["primitives"][0];
            prim["attributes"]["POSITION"] = quantized(b, type, 3, normalized, values);
            prim["attributes"]["TEXCOORD_0"] = quantized(b, type, 2, normalized, values);
            // The extension gives NORMAL and TANGENT (and their deltas) only as signed normalized.
            const bool unit = isSigned(type) && normalized;
            if (unit) {
                prim["attributes"]["NORMAL"] = quantized(b, type, 3, true, values);
                prim["attributes"]["TANGENT"] = quantized(b, type, 4, true, values);
            }
            nlohmann::json target = {{"POSITION", quantized(b, type, 3, normalized, values)}};
            if (unit) target["NORMAL"] = quantized(b, type, 3, true, values);
            prim["targets"] = nlohmann::json::array({target});
            const LoadResult r = loadGltf(b.writeGltf(dir));
            const Primitive& p = r.scene.meshes[0].primitives[0];
            for (int v = 0; v < 3; ++v)
                for (int c = 0; c < 3; ++c) {
                    EXPECT_EQ(p.positions[v][c], expected(type, normalized, values[v * 3 + c])) << v << "," << c;
                    EXPECT_EQ(p.targets[0].positions[v][c], expected(type, normalized, values[v * 3 + c]));
                    if (unit) {
                        EXPECT_EQ(p.normals[v][c], expected(type, true, values[v * 3 + c]));
                        EXPECT_EQ(p.targets[0].normals[v][c], expected(type, true, values[v * 3 + c]));
                    }
                }
            for (int v = 0; v < 3; ++v)
                for (int c = 0; c < 2; ++c) EXPECT_EQ(p.uv0[v][c], expected(type, normalized, values[v * 2 + c]));
            if (unit) {
                for (int v = 0; v < 3; ++v)
                    for (int c = 0; c < 4; ++c) EXPECT_EQ(p.tangents[v][c], expected(type, true, values[v * 4 + c]));
            }
        }
    // The extremes, spelled out: the most negative code is -1, not below.
    EXPECT_EQ(expected(kByte, true, -128), -1.0f);
    EXPECT_EQ(expected(kShort, true, -32768), -1.0f);
    EXPECT_EQ(expected(kUShort, true, 65535), 1.0f);
}

// One animation on node 0: sampler 0 (rotation) and sampler 1 (weights of the triangle's two
// morph targets), outputs of `type`, keys at 0 and 1 s.
GltfBuilder animated(int rotationType, bool rotationNormalized, int weightsType, int translationType = -1) {
    GltfBuilder b = triangle();
    const std::vector<float> delta(9, 0.5f);
    b.json["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", b.accessor(delta, testutil::kFloat, "VEC3", 3)}},
                                                       {{"POSITION", b.accessor(delta, testutil::kFloat, "VEC3", 3)}}};
    const int input = b.accessor(std::vector<float>{0.0f, 1.0f}, testutil::kFloat, "SCALAR", 2);
    const std::vector<int> rot = isSigned(rotationType) ? std::vector<int>{0, 0, 0, 127, -128, 0, 0, 0}
                                                        : std::vector<int>{0, 0, 0, 255, 255, 0, 0, 0};
    std::vector<unsigned char> bytes;
    const auto put = [&](int type, int x) {
        if (sizeOf(type) == 1) return bytes.push_back(static_cast<unsigned char>(x));
        const std::uint16_t u = static_cast<std::uint16_t>(isSigned(type) && x == 127 ? 32767 : x == 255 ? 65535 : x == -128 ? -32768 : x);
        bytes.push_back(u & 0xFF), bytes.push_back(u >> 8);
    };
    for (int x : rot) put(rotationType, x);
    const int rotView = b.view(bytes.data(), bytes.size());
    bytes.clear();
    for (int x : std::vector<int>{0, 255, 255, 1}) put(weightsType, isSigned(weightsType) && x == 255 ? 127 : x);
    const int wView = b.view(bytes.data(), bytes.size());
    nlohmann::json rotAcc = {{"bufferView", rotView}, {"componentType", rotationType}, {"type", "VEC4"}, {"count", 2}};
    if (rotationNormalized) rotAcc["normalized"] = true;
    b.json["accessors"].push_back(rotAcc);
    b.json["accessors"].push_back(
        {{"bufferView", wView}, {"componentType", weightsType}, {"type", "SCALAR"}, {"count", 4}, {"normalized", true}});
    const int n = static_cast<int>(b.json["accessors"].size());
    nlohmann::json samplers = {{{"input", input}, {"output", n - 2}}, {{"input", input}, {"output", n - 1}}};
    nlohmann::json channels = {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}},
                               {{"sampler", 1}, {"target", {{"node", 0}, {"path", "weights"}}}}};
    if (translationType >= 0) {
        bytes.assign(6 * sizeOf(translationType), 0);
        const int tView = b.view(bytes.data(), bytes.size());
        b.json["accessors"].push_back(
            {{"bufferView", tView}, {"componentType", translationType}, {"type", "VEC3"}, {"count", 2}, {"normalized", true}});
        samplers.push_back({{"input", input}, {"output", n}});
        channels.push_back({{"sampler", 2}, {"target", {{"node", 0}, {"path", "translation"}}}});
    }
    b.json["animations"] = {{{"name", "a"}, {"samplers", samplers}, {"channels", channels}}};
    return b;
}

TEST(GltfQuantization, NormalizedRotationAndWeightsOutputsDecode) {
    TempDir dir;
    for (int type : {kByte, kUByte, kShort, kUShort}) {
        SCOPED_TRACE("componentType " + std::to_string(type));
        const LoadResult r = loadGltf(animated(type, true, type).writeGltf(dir));
        const AnimationSampler& rot = r.scene.animations.at(0).samplers.at(0);
        const AnimationSampler& w = r.scene.animations[0].samplers.at(1);
        EXPECT_EQ(rot.output, (std::vector<float>{0, 0, 0, 1, isSigned(type) ? -1.0f : 1.0f, 0, 0, 0}));
        const float one = 1.0f, least = expected(type, true, 1);
        EXPECT_EQ(w.output, (std::vector<float>{0, one, one, least}));
        EXPECT_GT(least, 0.0f);
        EXPECT_LT(least, 0.01f);
    }
}

TEST(GltfQuantization, OutputsGlTFDoesNotAllowAreInputErrors) {
    TempDir dir;
    {
        const std::string path = animated(kShort, false, kUByte).writeGltf(dir);
        const std::string msg = testutil::inputErrorOf([&] { loadGltf(path); });
        EXPECT_TRUE(contains(msg, path + ": animation 0 (\"a\"): sampler 0: accessor")) << msg;
        EXPECT_TRUE(contains(msg, "componentType 5122: a rotation output is float or a normalized BYTE")) << msg;
    }
    {
        const std::string path = animated(kShort, true, kUByte, kByte).writeGltf(dir);
        const std::string msg = testutil::inputErrorOf([&] { loadGltf(path); });
        EXPECT_TRUE(contains(msg, "sampler 2: accessor")) << msg;
        EXPECT_TRUE(contains(msg, "componentType 5120 normalized: a translation or scale output is float")) << msg;
    }
}

}  // namespace
}  // namespace ohref::ref
