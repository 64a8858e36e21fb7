// tests/support/gltf_test_util.h: tiny glTF files built in code, for the loader and exporter tests.
//
// GltfBuilder holds a glTF JSON document and its single binary buffer; tests add bufferViews
// and accessors, edit the JSON freely (one corruption per test), then write a .gltf with the
// buffer as a base64 data URI, or a .glb. TempDir is a unique folder under the system's
// temporary directory, removed at the end of the test. Test-only: no library code uses it.
#pragma once

#include "tests/support/test_temp_dir.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace ohref::ref::testutil {

using TempDir = ::ohref::ref::testing::TempDir;

inline std::string base64(const std::string& in) {
    static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const std::uint32_t v = (std::uint8_t(in[i]) << 16) | (std::uint8_t(in[i + 1]) << 8) | std::uint8_t(in[i + 2]);
        for (int s = 18; s >= 0; s -= 6) out.push_back(kAlphabet[(v >> s) & 63]);
    }
    if (i + 1 == in.size()) {
        const std::uint32_t v = std::uint8_t(in[i]) << 16;
        out += {kAlphabet[(v >> 18) & 63], kAlphabet[(v >> 12) & 63], '=', '='};
    } else if (i + 2 == in.size()) {
        const std::uint32_t v = (std::uint8_t(in[i]) << 16) | (std::uint8_t(in[i + 1]) << 8);
        out += {kAlphabet[(v >> 18) & 63], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], '='};
    }
    return out;
}

inline void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

struct GltfBuilder {
    nlohmann::json json = {{"asset", {{"version", "2.0"}}}};
    std::string bin;

    int view(const void* data, std::size_t bytes) {
        while (bin.size() % 4) bin.push_back('\0');
        json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}});
        bin.append(static_cast<const char*>(data), bytes);
        return static_cast<int>(json["bufferViews"].size()) - 1;
    }

    // An accessor over a new bufferView holding `values`.
    template <class T>
    int accessor(const std::vector<T>& values, int componentType, const char* type, int count,
                 bool normalized = false) {
        const int v = view(values.data(), values.size() * sizeof(T));
        nlohmann::json acc = {{"bufferView", v}, {"componentType", componentType}, {"type", type}, {"count", count}};
        if (normalized) acc["normalized"] = true;
        json["accessors"].push_back(acc);
        return static_cast<int>(json["accessors"].size()) - 1;
    }

    nlohmann::json finalJson() const {
        nlohmann::json j = json;
        if (!bin.empty() && !j.contains("buffers"))
            j["buffers"] = {
                {{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
        return j;
    }

    std::string writeGltf(const TempDir& dir, const std::string& name = "test.gltf") const {
        const std::string path = dir.file(name);
        writeBytes(path, finalJson().dump());
        return path;
    }

    // The .glb bytes: JSON chunk, then the buffer as the BIN chunk (buffer 0 without uri).
    std::string glbBytes() const {
        nlohmann::json j = json;
        std::string body = bin;
        while (body.size() % 4) body.push_back('\0');
        if (!bin.empty() && !j.contains("buffers")) j["buffers"] = {{{"byteLength", bin.size()}}};
        std::string text = j.dump();
        while (text.size() % 4) text.push_back(' ');
        std::string out = "glTF";
        const auto u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
        u32(2);
        u32(static_cast<std::uint32_t>(12 + 8 + text.size() + (body.empty() ? 0 : 8 + body.size())));
        u32(static_cast<std::uint32_t>(text.size()));
        u32(0x4E4F534Au);
        out += text;
        if (!body.empty()) {
            u32(static_cast<std::uint32_t>(body.size()));
            u32(0x004E4942u);
            out += body;
        }
        return out;
    }
};

constexpr int kFloat = 5126, kUByte = 5121, kUShort = 5123, kUInt = 5125;

// One triangle in the XY plane, counter-clockwise seen from +Z, on node 0 of scene 0:
// accessor 0 POSITION, 1 NORMAL (unless `withNormals` is false), then TEXCOORD_0, indices.
inline GltfBuilder triangle(bool withNormals = true) {
    GltfBuilder b;
    const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    nlohmann::json attrs = {{"POSITION", b.accessor(pos, kFloat, "VEC3", 3)}};
    if (withNormals) attrs["NORMAL"] = b.accessor(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
    attrs["TEXCOORD_0"] = b.accessor(std::vector<float>{0, 1, 1, 1, 0, 0}, kFloat, "VEC2", 3);
    const int indices = b.accessor(std::vector<std::uint16_t>{0, 1, 2}, kUShort, "SCALAR", 3);
    b.json["meshes"] = {{{"name", "Tri"}, {"primitives", {{{"attributes", attrs}, {"indices", indices}}}}}};
    b.json["nodes"] = {{{"name", "root"}, {"mesh", 0}}};
    b.json["scenes"] = {{{"nodes", {0}}}};
    b.json["scene"] = 0;
    return b;
}

}  // namespace ohref::ref::testutil
