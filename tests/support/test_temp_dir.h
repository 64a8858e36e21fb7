// tests/support/test_temp_dir.h: a fresh folder under the system temporary directory for one test,
// removed when it goes out of scope (test-only, header-only; docs/architecture.md §6: tests write nowhere else).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace ohref::ref::testing {

class TempDir {
  public:
    // Unique per process, test and instance, so parallel test processes never share one.
    explicit TempDir(const std::string& prefix = "ohref") {
        static int counter = 0;
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        const std::string test = info ? info->name() : "none";
        path_ = std::filesystem::temp_directory_path() /
                (prefix + "_" + test + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    const std::filesystem::path& path() const { return path_; }
    // The names in the folder, sorted (to check that nothing else was left behind).
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : std::filesystem::directory_iterator(path_)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }

  private:
    std::filesystem::path path_;
};

// A fresh folder for this process and test under the system temporary directory (not removed
// afterwards: for fixtures that outlive one test). Tests run in parallel processes, so a folder
// shared by name alone would be clobbered by another test's process.
inline std::filesystem::path processTestDir(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string test = info ? info->name() : "fixture";
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / (prefix + "_" + test + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace ohref::ref::testing
