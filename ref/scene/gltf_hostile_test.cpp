// ref/scene/gltf_hostile_test.cpp: hostile and absurd glTF input (docs/scene.md "Limits"):
// URIs that leave the asset's folder or name a URL are refused unless allowed, and sizes beyond
// ref/scene/limits.h are refused before anything is allocated or decoded.
#include "ref/io/error.h"
#include "tests/support/input_error.h"
#include "ref/scene/gltf_loader.h"
#include "tests/support/gltf_test_util.h"
#include "ref/scene/limits.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace ohref::ref {
namespace {

using testutil::GltfBuilder;
using testutil::TempDir;
using testutil::triangle;
using testutil::writeBytes;

std::string loadError(const std::string& path) {
    return testutil::inputErrorOrEmpty([&] { loadGltf(path); });
}

// A 2×2 PNG (what OpenImageIO writes), to refer to from a glTF.
const std::string kPng = std::string("\x89PNG\r\n\x1a\n", 8);

struct AllowOutside {
    explicit AllowOutside(bool on) { setAllowUrisOutsideAssetFolder(on); }
    ~AllowOutside() { setAllowUrisOutsideAssetFolder(false); }
};

TEST(GltfHostile, BufferUrisOutsideTheFolderOrUrlsAreRefused) {
    TempDir dir;
    std::filesystem::create_directories(dir.path() / "asset");
    GltfBuilder b = triangle();
    writeBytes(dir.file("outside.bin"), b.bin);
    for (const auto& [uri, says] : std::vector<std::pair<std::string, std::string>>{
             {"../outside.bin", "leads outside the asset's folder"},
             {"..%2Foutside.bin", "leads outside the asset's folder"},
             {"sub/../../outside.bin", "leads outside the asset's folder"},
             {"../../../../../../etc/passwd", "leads outside the asset's folder"},
             {dir.file("outside.bin"), "is an absolute path"},
             {"http://example.com/x.bin", "is a URL (http:)"},
             {"file:///etc/passwd", "is a URL (file:)"},
         }) {
        GltfBuilder g = b;
        g.json["buffers"] = {{{"byteLength", b.bin.size()}, {"uri", uri}}};
        const std::string path = (dir.path() / "asset" / "a.gltf").string();
        writeBytes(path, g.json.dump());
        const std::string e = loadError(path);
        EXPECT_NE(e.find(says), std::string::npos) << uri << ": " << e;
        EXPECT_NE(e.find("/buffers/0/uri"), std::string::npos) << e;
    }
    // A symbolic link inside the folder that leads out is outside too.
    std::filesystem::create_symlink(dir.file("outside.bin"), dir.path() / "asset" / "link.bin");
    GltfBuilder g = b;
    g.json["buffers"] = {{{"byteLength", b.bin.size()}, {"uri", "link.bin"}}};
    writeBytes((dir.path() / "asset" / "a.gltf").string(), g.json.dump());
    EXPECT_NE(loadError((dir.path() / "asset" / "a.gltf").string()).find("leads outside"), std::string::npos);
    // The documented flag allows files outside (never URLs).
    {
        const AllowOutside allow(true);
        g.json["buffers"] = {{{"byteLength", b.bin.size()}, {"uri", "../outside.bin"}}};
        writeBytes((dir.path() / "asset" / "a.gltf").string(), g.json.dump());
        EXPECT_EQ(loadError((dir.path() / "asset" / "a.gltf").string()), "");
        g.json["buffers"] = {{{"byteLength", b.bin.size()}, {"uri", "https://example.com/a.bin"}}};
        writeBytes((dir.path() / "asset" / "a.gltf").string(), g.json.dump());
        EXPECT_NE(loadError((dir.path() / "asset" / "a.gltf").string()).find("is a URL"), std::string::npos);
    }
    // A file beside the asset, even in a subfolder and percent-encoded, is fine.
    std::filesystem::create_directories(dir.path() / "asset" / "sub folder");
    writeBytes((dir.path() / "asset" / "sub folder" / "in.bin").string(), b.bin);
    g.json["buffers"] = {{{"byteLength", b.bin.size()}, {"uri", "sub%20folder/in.bin"}}};
    writeBytes((dir.path() / "asset" / "a.gltf").string(), g.json.dump());
    EXPECT_EQ(loadError((dir.path() / "asset" / "a.gltf").string()), "");
}

TEST(GltfHostile, ImageUrisAreCheckedToo) {
    TempDir dir;
    GltfBuilder g = triangle();
    g.json["images"] = {{{"uri", "../../secret.png"}}};
    const std::string e = loadError(g.writeGltf(dir));
    EXPECT_NE(e.find("/images/0/uri: uri \"../../secret.png\" leads outside the asset's folder"), std::string::npos) << e;
}

TEST(GltfHostile, AbsurdCountsAndSizesAreRefusedBeforeAllocating) {
    TempDir dir;
    {
        GltfBuilder g = triangle();
        g.json["skins"] = {{{"joints", std::vector<int>(kMaxSkinJoints + 1, 0)}}};
        EXPECT_NE(loadError(g.writeGltf(dir)).find("skin 0: 4097 joints, above the limit of 4096"), std::string::npos);
    }
    {
        GltfBuilder g = triangle();
        g.json["meshes"][0]["primitives"][0]["targets"] = std::vector<nlohmann::json>(kMaxMorphTargets + 1, {{"POSITION", 0}});
        EXPECT_NE(loadError(g.writeGltf(dir)).find("mesh 0 primitive 0: 1025 morph targets, above the limit of 1024"), std::string::npos);
    }
    {
        // An accessor with no bufferView (all zeros) and a count of four billion.
        GltfBuilder g = triangle();
        g.json["accessors"][0] = {{"componentType", 5126}, {"type", "VEC3"}, {"count", 4000000000u}};
        EXPECT_NE(loadError(g.writeGltf(dir)).find("is implausibly large"), std::string::npos) << loadError(g.writeGltf(dir));
    }
    {
        // A PNG header declaring 100000 × 100000 texels: refused before the decoder allocates.
        std::string png = kPng + std::string("\0\0\0\x0dIHDR", 8);
        const auto be32 = [&](std::uint32_t v) {
            for (int i = 3; i >= 0; --i) png.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
        };
        be32(100000);
        be32(100000);
        png += std::string("\x08\x06\0\0\0", 5) + std::string(4, '\0');
        GltfBuilder g = triangle();
        const int view = g.view(png.data(), png.size());
        g.json["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}}};
        const std::string e = loadError(g.writeGltf(dir));
        EXPECT_NE(e.find("image 0 (\"\"): 100000x100000 texels, above the limit of 16384 a side"), std::string::npos) << e;
    }
    {
        // A data: URI larger than the limit is refused before it is decoded.
        GltfBuilder g = triangle();
        g.json["buffers"] = {{{"byteLength", 3}, {"uri", "data:application/octet-stream;base64," + std::string(kMaxDataUriBytes / 3 * 4 + 8, 'A')}}};
        const std::string e = loadError(g.writeGltf(dir));
        EXPECT_NE(e.find("/buffers/0/uri: a data: URI of"), std::string::npos) << e.substr(0, 200);
    }
}

}  // namespace
}  // namespace ohref::ref
