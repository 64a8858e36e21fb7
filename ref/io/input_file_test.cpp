// ref/io/input_file_test.cpp: only regular files are inputs, each within its size limit
// (ref/io/input_file.h): a FIFO is refused at once (never waited on), a device, a folder and a
// file above the limit are refused naming the path and what it is.
#include "ref/io/input_file.h"
#include "tests/support/input_error.h"

#include "ref/io/error.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <functional>
#include <string>

namespace ohref::ref {
namespace {

using testutil::contains;
const auto errorOf = [](const auto& f) { return testutil::inputErrorOrEmpty(f); };

TEST(InputFile, AFifoIsRefusedWithoutWaitingForAWriter) {
    const std::filesystem::path dir = testing::processTestDir("ohref_input_file");
    const std::string fifo = (dir / "fifo").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    for (const std::string& e : {errorOf([&] { readInputFile(fifo, 1024, "a test file"); }),
                                 errorOf([&] { checkInputFile(fifo, 1024, "a test file"); })})
        EXPECT_EQ(e, fifo + ": cannot read: not a regular file (a FIFO)");
    std::filesystem::remove_all(dir);
}

TEST(InputFile, DevicesAndFoldersAreRefused) {
    for (const std::string& e : {errorOf([] { readInputFile("/dev/zero", 1024, "a test file"); }),
                                 errorOf([] { checkInputFile("/dev/null", 1024, "a test file"); })})
        EXPECT_TRUE(contains(e, ": cannot read: not a regular file (a character device)")) << e;
    const testing::TempDir dir;
    EXPECT_EQ(errorOf([&] { readInputFile(dir.path().string(), 1024, "a test file"); }),
              dir.path().string() + ": cannot read: not a regular file (a directory)");
    EXPECT_EQ(errorOf([&] { readInputFile(dir.file("missing"), 1024, "a test file"); }), dir.file("missing") + ": cannot read: no such file");
    EXPECT_EQ(errorOf([] { readInputFile("", 1024, "a test file"); }), "(empty path): cannot read: no such file");
}

TEST(InputFile, AFileAboveItsLimitIsRefusedAndOneAtItIsRead) {
    const testing::TempDir dir;
    const std::string path = dir.file("data");
    std::ofstream(path, std::ios::binary) << std::string(100, 'x');
    EXPECT_EQ(readInputFile(path, 100, "a test file"), std::string(100, 'x'));
    EXPECT_EQ(checkInputFile(path, 100, "a test file"), 100u);
    for (const std::string& e : {errorOf([&] { readInputFile(path, 99, "a test file"); }),
                                 errorOf([&] { checkInputFile(path, 99, "a test file"); })})
        EXPECT_TRUE(contains(e, path + ": cannot read: 100 bytes, above the limit of 99 for a test file")) << e;
}

TEST(InputFile, AProcFileReportingNoSizeStopsAtTheLimit) {
    // /proc files report size 0 and are read to their end; more than the limit is refused.
    EXPECT_FALSE(readInputFile("/proc/self/status", 1 << 20, "a test file").empty());
    EXPECT_TRUE(contains(errorOf([] { readInputFile("/proc/self/status", 8, "a test file"); }), "more than 8 bytes, the limit for a test file"));
}

}  // namespace
}  // namespace ohref::ref
