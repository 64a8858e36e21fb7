// ref/scene/gltf_meshopt_test.cpp: EXT_meshopt_compression (ref/scene/gltf_meshopt.h). The
// compressed files are made here with libmeshoptimizer's own encoder: a grid mesh whose
// positions, octahedral normals, texcoords and indices, and an animation whose times,
// quaternion rotations and exponential translations, are compressed into buffer 0 while every
// bufferView points into a placeholder buffer 1 without uri. Loaded as .glb and .gltf, they
// must give back what was encoded; every corruption must be an InputError naming the file and
// the bufferView's extension.
#include "ref/scene/gltf_meshopt.h"

#include "ref/io/error.h"
#include "ref/scene/gltf_loader.h"
#include "ref/scene/limits.h"
#include "tests/support/gltf_test_util.h"
#include "tests/support/input_error.h"

#include <glm/glm.hpp>
#include <gtest/gtest.h>
#include <meshoptimizer.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

using testutil::contains;
using testutil::GltfBuilder;
using testutil::TempDir;
using testutil::writeBytes;

constexpr int kGrid = 9;  // kGrid × kGrid vertices
constexpr int kVertices = kGrid * kGrid;

std::vector<unsigned char> encodeVertices(const void* data, std::size_t count, std::size_t stride) {
    std::vector<unsigned char> out(meshopt_encodeVertexBufferBound(count, stride));
    out.resize(meshopt_encodeVertexBuffer(out.data(), out.size(), data, count, stride));
    return out;
}

std::vector<unsigned int> gridIndices() {
    std::vector<unsigned int> idx;
    for (int y = 0; y + 1 < kGrid; ++y)
        for (int x = 0; x + 1 < kGrid; ++x) {
            const unsigned a = y * kGrid + x, b = a + 1, c = a + kGrid, d = c + 1;
            idx.insert(idx.end(), {a, b, d, a, d, c});
        }
    return idx;
}

// The grid's float positions (a bumpy sheet), its unit normals, and quaternions of an animation.
glm::vec3 gridPosition(int i) {
    const float x = static_cast<float>(i % kGrid), y = static_cast<float>(i / kGrid);
    return {x * 0.25f, y * 0.25f, 0.1f * std::sin(x) * std::cos(y)};
}
glm::vec3 gridNormal(int i) { return glm::normalize(glm::vec3(std::sin(0.3f * i), std::cos(0.7f * i), 1.5f)); }
glm::vec4 keyRotation(int k) {
    return glm::normalize(glm::vec4(0.1f * k, -0.3f, 0.2f + 0.05f * k, 0.9f));
}

constexpr int kKeys = 7;

struct MeshoptFile {
    GltfBuilder b;
    std::uint64_t fallbackLength = 0;

    // Appends `encoded` to buffer 0 and returns a new bufferView of buffer 1 (placeholder) with
    // the extension pointing at it.
    int compressed(const std::vector<unsigned char>& encoded, std::uint64_t count, std::uint64_t stride, const char* mode,
                   const char* filter = nullptr, bool viewStride = false) {
        while (b.bin.size() % 4) b.bin.push_back('\0');
        nlohmann::json ext = {{"buffer", 0}, {"byteOffset", b.bin.size()}, {"byteLength", encoded.size()},
                              {"byteStride", stride}, {"count", count}, {"mode", mode}};
        if (filter) ext["filter"] = filter;
        b.bin.append(reinterpret_cast<const char*>(encoded.data()), encoded.size());
        nlohmann::json view = {{"buffer", 1}, {"byteOffset", fallbackLength}, {"byteLength", count * stride},
                               {"extensions", {{"EXT_meshopt_compression", ext}}}};
        if (viewStride) view["byteStride"] = stride;
        fallbackLength += (count * stride + 3) / 4 * 4;
        b.json["bufferViews"].push_back(view);
        return static_cast<int>(b.json["bufferViews"].size()) - 1;
    }

    int accessor(int view, int componentType, const char* type, int count, bool normalized = false) {
        nlohmann::json acc = {{"bufferView", view}, {"componentType", componentType}, {"type", type}, {"count", count}};
        if (normalized) acc["normalized"] = true;
        b.json["accessors"].push_back(acc);
        return static_cast<int>(b.json["accessors"].size()) - 1;
    }

    nlohmann::json buffers(bool glb) const {
        nlohmann::json b0 = {{"byteLength", b.bin.size()}};
        if (!glb) b0["uri"] = "data:application/octet-stream;base64," + testutil::base64(b.bin);
        return {b0, {{"byteLength", fallbackLength}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}};
    }

    std::string write(const TempDir& dir, bool glb) {
        GltfBuilder g = b;
        g.json["buffers"] = buffers(glb);
        if (!glb) return g.writeGltf(dir, "meshopt.gltf");
        const std::string path = dir.file("meshopt.glb");
        writeBytes(path, g.glbBytes());
        return path;
    }
};

MeshoptFile gridFile() {
    MeshoptFile f;
    f.b.json["extensionsUsed"] = {"EXT_meshopt_compression", "KHR_mesh_quantization"};
    f.b.json["extensionsRequired"] = f.b.json["extensionsUsed"];
    std::vector<float> pos;
    std::vector<std::int8_t> nrm(kVertices * 4);
    std::vector<std::uint16_t> uv;
    std::vector<float> normalFloats;
    for (int i = 0; i < kVertices; ++i) {
        const glm::vec3 p = gridPosition(i), n = gridNormal(i);
        pos.insert(pos.end(), {p.x, p.y, p.z});
        normalFloats.insert(normalFloats.end(), {n.x, n.y, n.z, 0.0f});
        uv.insert(uv.end(), {static_cast<std::uint16_t>(i * 700), static_cast<std::uint16_t>(65535 - i * 300)});
    }
    meshopt_encodeFilterOct(nrm.data(), kVertices, 4, 8, normalFloats.data());
    const std::vector<unsigned int> idx = gridIndices();
    std::vector<std::uint16_t> idx16(idx.begin(), idx.end());
    std::vector<unsigned char> encodedIdx(meshopt_encodeIndexBufferBound(idx.size(), kVertices));
    encodedIdx.resize(meshopt_encodeIndexBuffer(encodedIdx.data(), encodedIdx.size(), idx.data(), idx.size()));

    const int vPos = f.compressed(encodeVertices(pos.data(), kVertices, 12), kVertices, 12, "ATTRIBUTES");
    const int vNrm = f.compressed(encodeVertices(nrm.data(), kVertices, 4), kVertices, 4, "ATTRIBUTES", "OCTAHEDRAL", true);
    const int vUv = f.compressed(encodeVertices(uv.data(), kVertices, 4), kVertices, 4, "ATTRIBUTES");
    const int vIdx = f.compressed(encodedIdx, idx.size(), 2, "TRIANGLES");
    // TRIANGLES decodes into 2-byte indices whichever width was encoded (here 32-bit input).
    nlohmann::json attrs = {{"POSITION", f.accessor(vPos, testutil::kFloat, "VEC3", kVertices)},
                            {"NORMAL", f.accessor(vNrm, 5120, "VEC3", kVertices, true)},
                            {"TEXCOORD_0", f.accessor(vUv, testutil::kUShort, "VEC2", kVertices, true)}};
    const int indices = f.accessor(vIdx, testutil::kUShort, "SCALAR", static_cast<int>(idx.size()));
    f.b.json["meshes"] = {{{"name", "Grid"}, {"primitives", {{{"attributes", attrs}, {"indices", indices}}}}}};
    f.b.json["nodes"] = {{{"name", "root"}, {"mesh", 0}}};
    f.b.json["scenes"] = {{{"nodes", {0}}}};
    f.b.json["scene"] = 0;

    // An animation: times (float, no filter), rotations (QUATERNION, 16-bit), translations (EXPONENTIAL).
    std::vector<float> times, rot, trans;
    for (int k = 0; k < kKeys; ++k) {
        times.push_back(0.5f * k);
        const glm::vec4 q = keyRotation(k);
        rot.insert(rot.end(), {q.x, q.y, q.z, q.w});
        trans.insert(trans.end(), {1.5f * k, -0.125f * k, 1000.0f + k});
    }
    std::vector<std::int16_t> rotQ(kKeys * 4);
    meshopt_encodeFilterQuat(rotQ.data(), kKeys, 8, 16, rot.data());
    std::vector<std::uint32_t> transQ(kKeys * 3);
    meshopt_encodeFilterExp(transQ.data(), kKeys, 12, 24, trans.data());
    const int vTime = f.compressed(encodeVertices(times.data(), kKeys, 4), kKeys, 4, "ATTRIBUTES");
    const int vRot = f.compressed(encodeVertices(rotQ.data(), kKeys, 8), kKeys, 8, "ATTRIBUTES", "QUATERNION");
    const int vTrans = f.compressed(encodeVertices(transQ.data(), kKeys, 12), kKeys, 12, "ATTRIBUTES", "EXPONENTIAL");
    const int aTime = f.accessor(vTime, testutil::kFloat, "SCALAR", kKeys);
    const int aRot = f.accessor(vRot, 5122, "VEC4", kKeys, true);
    const int aTrans = f.accessor(vTrans, testutil::kFloat, "VEC3", kKeys);
    f.b.json["animations"] = {{{"name", "move"},
                               {"samplers", {{{"input", aTime}, {"output", aRot}}, {{"input", aTime}, {"output", aTrans}}}},
                               {"channels",
                                {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "rotation"}}}},
                                 {{"sampler", 1}, {"target", {{"node", 0}, {"path", "translation"}}}}}}}};
    return f;
}

void expectGrid(const Scene& s) {
    ASSERT_EQ(s.meshes.size(), 1u);
    const Primitive& p = s.meshes[0].primitives.at(0);
    ASSERT_EQ(p.positions.size(), static_cast<std::size_t>(kVertices));
    for (int i = 0; i < kVertices; ++i) {
        EXPECT_EQ(p.positions[i], gridPosition(i)) << i;  // ATTRIBUTES is lossless
        // 8-bit octahedral: a few degrees at most (1/127 of the octahedron's side).
        EXPECT_GT(glm::dot(glm::normalize(p.normals[i]), gridNormal(i)), std::cos(glm::radians(1.5f))) << i;
        EXPECT_FLOAT_EQ(p.uv0[i].x, static_cast<float>(i * 700) / 65535.0f) << i;
    }
    // TRIANGLES keeps every triangle and their order, but may rotate a triangle's corners.
    const std::vector<unsigned int> idx = gridIndices();
    ASSERT_EQ(p.indices.size(), idx.size());
    const auto rotated = [](const auto& t, std::size_t i) {
        const std::size_t m = t[i] < t[i + 1] ? (t[i] < t[i + 2] ? 0 : 2) : (t[i + 1] < t[i + 2] ? 1 : 2);
        return glm::uvec3(t[i + m], t[i + (m + 1) % 3], t[i + (m + 2) % 3]);
    };
    for (std::size_t i = 0; i < idx.size(); i += 3) EXPECT_EQ(rotated(p.indices, i), rotated(idx, i)) << i / 3;
    ASSERT_EQ(s.animations.size(), 1u);
    const AnimationSampler& rot = s.animations[0].samplers.at(0);
    const AnimationSampler& trans = s.animations[0].samplers.at(1);
    ASSERT_EQ(rot.output.size(), static_cast<std::size_t>(kKeys * 4));
    ASSERT_EQ(trans.output.size(), static_cast<std::size_t>(kKeys * 3));
    for (int k = 0; k < kKeys; ++k) {
        EXPECT_EQ(rot.input[k], 0.5f * k);
        const glm::vec4 q = keyRotation(k);
        const glm::vec4 got(rot.output[k * 4], rot.output[k * 4 + 1], rot.output[k * 4 + 2], rot.output[k * 4 + 3]);
        EXPECT_GT(std::abs(glm::dot(got, q)), 0.9999f) << k;  // 16-bit quaternion: ~1e-4
        // 24-bit mantissa: float32 exactly (every value here has fewer than 24 significant bits).
        EXPECT_EQ(trans.output[k * 3], 1.5f * k);
        EXPECT_EQ(trans.output[k * 3 + 1], -0.125f * k);
        EXPECT_EQ(trans.output[k * 3 + 2], 1000.0f + k);
    }
}

TEST(GltfMeshopt, CompressedGlbAndGltfLoadAsEncoded) {
    TempDir dir;
    MeshoptFile f = gridFile();
    for (bool glb : {true, false}) {
        SCOPED_TRACE(glb ? "glb" : "gltf");
        const LoadResult r = loadGltf(f.write(dir, glb));
        expectGrid(r.scene);
        EXPECT_TRUE(r.warnings.empty()) << r.warnings[0];
    }
}

TEST(GltfMeshopt, IndexSequenceAnd32BitIndicesDecode) {
    const std::vector<unsigned int> idx = {5, 1, 2, 100000, 3, 3, 0, 7, 65536};
    std::vector<unsigned char> enc(meshopt_encodeIndexSequenceBound(idx.size(), 100001));
    enc.resize(meshopt_encodeIndexSequence(enc.data(), enc.size(), idx.data(), idx.size()));
    gltf::MeshoptView v;
    v.mode = gltf::MeshoptMode::Indices;
    v.count = idx.size();
    v.byteStride = 4;
    std::vector<unsigned int> out(idx.size());
    gltf::decodeMeshoptStream(v, enc.data(), enc.size(), reinterpret_cast<unsigned char*>(out.data()), "test");
    EXPECT_EQ(out, idx);
}

// A malformed file: the InputError must name the file and `field`, and say `says`.
void expectRefused(const TempDir& dir, MeshoptFile f, const std::string& field, const std::string& says, bool glb = true) {
    SCOPED_TRACE(field + ": " + says);
    const std::string path = f.write(dir, glb);
    const std::string msg = testutil::inputErrorOf([&] { loadGltf(path); });
    EXPECT_TRUE(contains(msg, path + ": " + field)) << msg;
    EXPECT_TRUE(contains(msg, says)) << msg;
}

nlohmann::json& ext(MeshoptFile& f, int view) { return f.b.json["bufferViews"][view]["extensions"]["EXT_meshopt_compression"]; }

const std::string kExt0 = "/bufferViews/0/extensions/EXT_meshopt_compression";

TEST(GltfMeshopt, CorruptStreamsAreInputErrors) {
    TempDir dir;
    const MeshoptFile good = gridFile();
    {  // truncated stream: the tail is missing
        MeshoptFile f = good;
        ext(f, 0)["byteLength"] = ext(f, 0)["byteLength"].get<int>() - 7;
        expectRefused(dir, f, kExt0, "does not decode to 81 elements of 12 bytes");
    }
    {  // a wrong header byte
        MeshoptFile f = good;
        f.b.bin[ext(f, 0)["byteOffset"].get<std::size_t>()] = 0x17;
        expectRefused(dir, f, kExt0, "header byte 0x17");
    }
    {  // a stream of TRIANGLES cut short
        MeshoptFile f = good;
        ext(f, 3)["byteLength"] = 10;
        expectRefused(dir, f, "/bufferViews/3/extensions/EXT_meshopt_compression", "TRIANGLES stream (10 bytes");
    }
    {  // far more elements than were encoded (bufferView length agreeing). The stream has no
       // count of its own, so a count within the last group of 16 may still decode.
        MeshoptFile f = good;
        ext(f, 0)["count"] = kVertices * 4;
        f.b.json["bufferViews"][0]["byteLength"] = kVertices * 4 * 12;
        f.b.json["bufferViews"][0]["byteOffset"] = f.fallbackLength;
        f.fallbackLength += kVertices * 4 * 12;
        expectRefused(dir, f, kExt0, "does not decode");
    }
    {  // count that does not match the bufferView's byteLength
        MeshoptFile f = good;
        ext(f, 0)["count"] = kVertices + 1;
        expectRefused(dir, f, kExt0, "= 984 bytes, the bufferView's byteLength is 972");
    }
    {  // byteStride other than the bufferView's
        MeshoptFile f = good;
        ext(f, 1)["byteStride"] = 8;
        f.b.json["bufferViews"][1]["byteLength"] = kVertices * 8;
        expectRefused(dir, f, "/bufferViews/1/extensions/EXT_meshopt_compression", "differs from the bufferView's 4");
    }
}

TEST(GltfMeshopt, InvalidLayoutsAreRefusedBeforeDecoding) {
    TempDir dir;
    const MeshoptFile good = gridFile();
    const auto with = [&](const char* key, const nlohmann::json& value, int view = 0) {
        MeshoptFile f = good;
        ext(f, view)[key] = value;
        return f;
    };
    expectRefused(dir, with("mode", "LINES"), kExt0, "mode \"LINES\" is not \"ATTRIBUTES\"");
    expectRefused(dir, with("mode", 1), kExt0, "mode 1 is not");
    expectRefused(dir, with("filter", "ZIP"), kExt0, "filter \"ZIP\" is not");
    expectRefused(dir, with("filter", "OCTAHEDRAL"), kExt0, "byteStride 12: the OCTAHEDRAL filter needs 4 or 8");
    expectRefused(dir, with("filter", "QUATERNION", 1), "/bufferViews/1/extensions", "the QUATERNION filter needs 8");
    expectRefused(dir, with("filter", "EXPONENTIAL", 3), "/bufferViews/3/extensions", "TRIANGLES takes no filter");
    expectRefused(dir, with("byteStride", 4, 3), "/bufferViews/3/extensions", "the bufferView's byteLength is");
    expectRefused(dir, with("count", 5, 3), "/bufferViews/3/extensions", "count 5: TRIANGLES needs a multiple of 3");
    expectRefused(dir, with("byteStride", 0), kExt0, "byteStride 0: ATTRIBUTES needs a multiple of 4 from 4 to 256");
    expectRefused(dir, with("byteStride", 260), kExt0, "byteStride 260: ATTRIBUTES");
    expectRefused(dir, with("byteStride", -4), kExt0, "byteStride: expected a non-negative integer, got -4");
    expectRefused(dir, with("count", 1.5), kExt0, "count: expected a non-negative integer, got 1.5");
    expectRefused(dir, with("buffer", 7), kExt0, "buffer 7 does not exist (2 buffers)");
    expectRefused(dir, with("buffer", 1), kExt0, "buffer 1 holds no data");
    expectRefused(dir, with("byteOffset", 1u << 20), kExt0, "lie beyond buffer 0");
    expectRefused(dir, with("byteLength", std::uint64_t{1} << 62), kExt0, "lie beyond buffer 0");
    MeshoptFile noMode = good;
    ext(noMode, 0).erase("mode");
    expectRefused(dir, noMode, kExt0, "mode is missing");
    MeshoptFile notObject = good;
    ext(notObject, 0) = 3;
    expectRefused(dir, notObject, kExt0, "expected an object");
}

TEST(GltfMeshopt, HugeSizesAreRefusedBeforeAllocating) {
    TempDir dir;
    const MeshoptFile good = gridFile();
    {  // count × byteStride above the limit (and overflowing 64 bits in the product)
        MeshoptFile f = good;
        ext(f, 0)["count"] = std::uint64_t{1} << 62;
        f.b.json["bufferViews"][0]["byteLength"] = std::uint64_t{1} << 62;
        expectRefused(dir, f, kExt0, "above the limit of " + std::to_string(kMaxMeshoptDecodedBytes));
    }
    {  // a placeholder buffer of 1 TiB
        MeshoptFile f = good;
        f.fallbackLength = std::uint64_t{1} << 40;
        expectRefused(dir, f, "/buffers/1: byteLength 1099511627776", "above the limit");
    }
    {  // the decoded bytes beyond the placeholder buffer
        MeshoptFile f = good;
        f.b.json["bufferViews"][2]["byteOffset"] = f.fallbackLength;
        expectRefused(dir, f, "/bufferViews/2: bytes", "lie beyond buffer 1");
    }
    {  // an uncompressed bufferView reading the placeholder
        MeshoptFile f = good;
        f.b.json["bufferViews"][2].erase("extensions");
        expectRefused(dir, f, "/bufferViews/2: reads buffer 1, which holds no data", "without EXT_meshopt_compression");
    }
}

}  // namespace
}  // namespace ohref::ref
