// ref/scene/gltf_files_test.cpp: the files a glTF's uris name (ref/scene/gltf_files.h): only
// regular files within their limits, refused with the field's JSON pointer before tinygltf
// opens them; a bad percent escape is refused; a .bin longer than its byteLength is read.
#include "ref/io/error.h"
#include "tests/support/input_error.h"
#include "ref/scene/gltf_loader.h"
#include "tests/support/gltf_test_util.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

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

// A glTF in `dir` whose buffer 0 is the file `uri` (byteLength that of the triangle's data).
std::string withBufferUri(const TempDir& dir, const std::string& uri) {
    GltfBuilder g = triangle();
    g.json["buffers"] = {{{"byteLength", g.bin.size()}, {"uri", uri}}};
    return g.writeGltf(dir, "a.gltf");
}

TEST(GltfFiles, BufferUrisThatAreNotRegularFilesAreRefusedNamingTheField) {
    TempDir dir;
    std::filesystem::create_directories(dir.path() / "subdir");
    ASSERT_EQ(::mkfifo(dir.file("fifo.bin").c_str(), 0600), 0);
    for (const auto& [uri, says] : std::vector<std::pair<std::string, std::string>>{
             {".", "not a regular file (a directory)"},
             {"subdir", "not a regular file (a directory)"},
             {"", "not a regular file (a directory)"},
             {"fifo.bin", "not a regular file (a FIFO)"},
             {"missing.bin", "no such file"},
             {"%ZZ", "\"%ZZ\" has a bad percent escape at byte 0"},
             {"a%2", "\"a%2\" has a bad percent escape at byte 1"},
             {"a%00b", "a NUL byte"},
         }) {
        const std::string path = withBufferUri(dir, uri);
        const std::string e = loadError(path);
        EXPECT_NE(e.find(path + ": /buffers/0/uri: "), std::string::npos) << uri << ": " << e;
        EXPECT_NE(e.find(says), std::string::npos) << uri << ": " << e;
    }
}

TEST(GltfFiles, ImageUrisThatAreNotRegularFilesAreRefusedNamingTheField) {
    TempDir dir;
    ASSERT_EQ(::mkfifo(dir.file("fifo.png").c_str(), 0600), 0);
    std::filesystem::create_directories(dir.path() / "subdir");
    for (const auto& [uri, says] : std::vector<std::pair<std::string, std::string>>{
             {"fifo.png", "not a regular file (a FIFO)"},
             {"subdir", "not a regular file (a directory)"},
             {"%ZZ", "bad percent escape"},
         }) {
        GltfBuilder g = triangle();
        g.json["images"] = {{{"uri", uri}}};
        const std::string path = g.writeGltf(dir, "a.gltf");
        const std::string e = loadError(path);
        EXPECT_NE(e.find(path + ": /images/0/uri: "), std::string::npos) << uri << ": " << e;
        EXPECT_NE(e.find(says), std::string::npos) << uri << ": " << e;
    }
}

// glTF: byteLength is the buffer's length; a file holding more is read up to it.
TEST(GltfFiles, ABinLongerThanItsByteLengthIsReadUpToIt) {
    TempDir dir;
    GltfBuilder g = triangle();
    writeBytes(dir.file("long.bin"), g.bin + std::string(64, '\x7f'));
    g.json["buffers"] = {{{"byteLength", g.bin.size()}, {"uri", "long.bin"}}};
    const std::string path = g.writeGltf(dir, "a.gltf");
    EXPECT_EQ(loadError(path), "");
    const LoadResult loaded = loadGltf(path);
    ASSERT_EQ(loaded.scene.meshes.size(), 1u);
}

}  // namespace
}  // namespace ohref::ref
