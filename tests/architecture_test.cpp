// tests/architecture_test.cpp: the rooms of the source tree and what each may include
// (docs/architecture.md "The dependency rule"), checked on the checked-out sources.
//
// Every #include "room/..." of a library file must name its own room or one below it. Tests
// (*_test.cpp), tests/ and fuzz/ may include anything. Also checked: no source file is over 600
// lines, and no source or doc cites the retired external contract or a tracker.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Rooms, lowest first, with the rooms each may include besides itself.
const std::map<std::string, std::set<std::string>>& allowedIncludes() {
    static const std::map<std::string, std::set<std::string>> rooms = {
        {"raster", {}},
        {"shading", {"raster"}},
        {"post", {"raster", "shading"}},
        {"ref/io", {"raster"}},
        {"ref/io/oiio", {"raster", "ref/io"}},  // the image plugin (ref/io/image_library.h)
        {"ref/scene", {"raster", "shading", "ref/io", "ref/scene/builtin"}},
        {"ref/scene/builtin", {"raster", "shading", "ref/io", "ref/scene"}},
        {"ref/pose", {"raster", "shading", "ref/io", "ref/scene", "ref/scene/builtin"}},
        {"ref/frame", {"raster", "shading", "post", "ref/io", "ref/scene", "ref/scene/builtin", "ref/pose"}},
        {"ref/verify", {"raster", "shading", "post", "ref/io", "ref/scene", "ref/scene/builtin", "ref/pose", "ref/frame"}},
        {"ref/verify/embree",
         {"raster", "shading", "post", "ref/io", "ref/scene", "ref/scene/builtin", "ref/pose", "ref/frame", "ref/verify"}},
        {"ref/app",
         {"raster", "shading", "post", "ref/io", "ref/scene", "ref/scene/builtin", "ref/pose", "ref/frame", "ref/verify",
          "ref/verify/embree"}},
        {"backends/gles",
         {"raster", "shading", "post", "ref/io", "ref/scene", "ref/scene/builtin", "ref/pose", "ref/frame", "ref/verify"}},
    };
    return rooms;
}

// The room a repository-relative path lives in: the longest room that is a prefix of its folder.
std::string roomOf(const std::string& path) {
    std::string best;
    for (const auto& [room, allowed] : allowedIncludes())
        if (path.rfind(room + "/", 0) == 0 && path.find('/', room.size() + 1) == std::string::npos && room.size() > best.size())
            best = room;
    return best;
}

std::string source() { return OHREF_SOURCE_DIR; }

// Every .h and .cpp under the source tree's code folders, repository-relative.
std::vector<std::string> sourceFiles() {
    std::vector<std::string> files;
    for (const char* top : {"raster", "shading", "post", "ref", "backends", "tests", "fuzz"}) {
        const fs::path dir = fs::path(source()) / top;
        if (!fs::exists(dir)) continue;
        for (const auto& e : fs::recursive_directory_iterator(dir)) {
            const std::string ext = e.path().extension().string();
            if (e.is_regular_file() && (ext == ".h" || ext == ".cpp"))
                files.push_back(fs::relative(e.path(), source()).generic_string());
        }
    }
    std::sort(files.begin(), files.end());
    return files;
}

std::vector<std::string> lines(const std::string& relative) {
    std::ifstream in(fs::path(source()) / relative);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

bool isTest(const std::string& path) {
    return path.rfind("tests/", 0) == 0 || path.rfind("fuzz/", 0) == 0 || path.find("_test.cpp") != std::string::npos ||
           path.find("_test_util.h") != std::string::npos;
}

TEST(Architecture, EveryLibraryFileIncludesOnlyItsRoomAndTheRoomsBelow) {
    const std::vector<std::string> files = sourceFiles();
    ASSERT_GT(files.size(), 100u) << "the source tree was not found at " << source();
    const std::regex include(R"re(^\s*#\s*include\s+"([a-z_0-9/]+)/[a-zA-Z_0-9]+\.h")re");
    std::vector<std::string> violations;
    int checked = 0;
    for (const std::string& file : files) {
        if (isTest(file)) continue;
        const std::string room = roomOf(file);
        ASSERT_FALSE(room.empty()) << file << " is in no room of docs/architecture.md";
        const std::set<std::string>& allowed = allowedIncludes().at(room);
        for (const std::string& line : lines(file)) {
            std::smatch m;
            if (!std::regex_search(line, m, include)) continue;
            const std::string target = m[1].str();
            ++checked;
            if (target != room && !allowed.count(target)) violations.push_back(file + " (" + room + ") includes " + target);
        }
    }
    EXPECT_GT(checked, 300);
    std::ostringstream all;
    for (const std::string& v : violations) all << "\n  " << v;
    EXPECT_TRUE(violations.empty()) << "includes against the dependency rule:" << all.str();
}

TEST(Architecture, RoomsFindTheFilesTheyHold) {
    EXPECT_EQ(roomOf("ref/verify/embree/shadow_check.cpp"), "ref/verify/embree");
    EXPECT_EQ(roomOf("ref/verify/diff.cpp"), "ref/verify");
    EXPECT_EQ(roomOf("ref/io/oiio/oiio_image_library.cpp"), "ref/io/oiio");
    EXPECT_EQ(roomOf("ref/scene/builtin/builtin_human.cpp"), "ref/scene/builtin");
    EXPECT_EQ(roomOf("ref/frame.cpp"), "");  // ref/ itself holds no files
    EXPECT_EQ(roomOf("raster/image.h"), "raster");
}

TEST(Architecture, NoSourceFileIsOver600Lines) {
    std::vector<std::string> long_;
    for (const std::string& file : sourceFiles())
        if (const std::size_t n = lines(file).size(); n > 600) long_.push_back(file + " (" + std::to_string(n) + " lines)");
    std::ostringstream all;
    for (const std::string& v : long_) all << "\n  " << v;
    EXPECT_TRUE(long_.empty()) << "files over 600 lines:" << all.str();
}

TEST(Architecture, MainOnlyDispatches) { EXPECT_LT(lines("ref/app/main.cpp").size(), 150u); }

// The contract is docs/pipeline.md and docs/algorithms.md; nothing cites the external copies it
// was restated from, or a tracker's numbers.
TEST(Architecture, NothingCitesTheExternalSpecOrAnIssueNumber) {
    std::vector<std::string> files = sourceFiles();
    for (const auto& e : fs::directory_iterator(fs::path(source()) / "docs"))
        if (e.path().extension() == ".md") files.push_back(fs::relative(e.path(), source()).generic_string());
    files.push_back("README.md");
    const std::regex external(R"((PIPELINE|ALGORITHMS|STYLE)\.md|shared/spec|shared/seed)");
    const std::regex issue(R"(\b[Ii]ssues? [0-9]+\b)");
    std::vector<std::string> found;
    for (const std::string& file : files) {
        if (file == "tests/architecture_test.cpp") continue;  // spells the patterns it looks for
        const std::vector<std::string> text = lines(file);
        for (std::size_t i = 0; i < text.size(); ++i)
            if (std::regex_search(text[i], external) || std::regex_search(text[i], issue))
                found.push_back(file + ":" + std::to_string(i + 1) + ": " + text[i]);
    }
    std::ostringstream all;
    for (std::size_t i = 0; i < found.size() && i < 40; ++i) all << "\n  " << found[i];
    EXPECT_TRUE(found.empty()) << found.size() << " citations:" << all.str();
}

}  // namespace
