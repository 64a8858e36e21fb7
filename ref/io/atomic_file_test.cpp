// ref/io/atomic_file_test.cpp: outputs are never lost, clobbered or half-written
// (ref/io/atomic_file.h, docs/robustness.md "Outputs"): every writer fails cleanly past a
// file-size limit (EFBIG, as ENOSPC on a full disk) and keeps the old file, only regular files
// are replaced, symbolic links are written through, the probes find unwritable outputs before
// any work, and the completeness checks find every truncation.
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/output.h"
#include "tests/support/test_temp_dir.h"

#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <climits>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

namespace fs = std::filesystem;
using raster::Half;
using raster::Image;
using raster::Rgba16f;
using raster::Rgba8;
using testing::TempDir;

void writeText(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// While alive: this process's files may not grow past `bytes` (RLIMIT_FSIZE, soft limit only, so
// it can be raised back) and SIGXFSZ is ignored, so a write(2) past the limit fails with EFBIG
// exactly as one on a full disk fails with ENOSPC.
class FileSizeLimit {
  public:
    explicit FileSizeLimit(rlim_t bytes) {
        ::getrlimit(RLIMIT_FSIZE, &saved_);
        previous_ = ::signal(SIGXFSZ, SIG_IGN);
        rlimit limit = saved_;
        limit.rlim_cur = bytes;
        ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    ~FileSizeLimit() {
        ::setrlimit(RLIMIT_FSIZE, &saved_);
        ::signal(SIGXFSZ, previous_);
    }

  private:
    rlimit saved_{};
    void (*previous_)(int) = nullptr;
};

// Pixels that do not compress: a 32-bit LCG's high bytes.
Image<Rgba8> noiseLdr(int w, int h) {
    Image<Rgba8> image(w, h);
    std::uint32_t s = 12345;
    for (Rgba8& p : image.pixels) {
        const auto next = [&] { return static_cast<std::uint8_t>((s = s * 1664525u + 1013904223u) >> 24); };
        p = {next(), next(), next(), 255};
    }
    return image;
}

Image<Rgba16f> noiseHdr(int w, int h) {
    Image<Rgba16f> image(w, h);
    std::uint32_t s = 777;
    for (Rgba16f& p : image.pixels) {
        const auto next = [&] { return Half::fromFloat(static_cast<float>((s = s * 1664525u + 1013904223u) >> 8) / 16777216.0f); };
        p = {next(), next(), next(), next()};
    }
    return image;
}

// Each writer, past a file-size limit far below its file: InputError naming the path and the
// problem, the old file as it was, no temporary. The small EXR (under the writer's 1 MiB buffer)
// fails only when OpenEXR's destructor writes the line offsets, inside its catch (...); the
// by-name writer is OpenImageIO's own PNG file writer, which ignores its failed writes.
TEST(AtomicFile, EveryWriterFailsPastAFileSizeLimitAndKeepsTheOldFile) {
    TempDir dir;
    const Image<Rgba8> ldr = noiseLdr(200, 200);
    const Image<Rgba16f> smallHdr = noiseHdr(64, 64), largeHdr = noiseHdr(600, 600);
    const ExrLayer smallLayers[] = {{"hdr_color", &smallHdr}};
    const ExrLayer largeLayers[] = {{"hdr_color", &largeHdr}};
    const std::string bigText(100000, 'x');
    const std::vector<std::pair<std::string, std::function<void(const std::string&)>>> writers = {
        {"text.json", [&](const std::string& p) { writeFileAtomic(p, bigText); }},
        {"final.png", [&](const std::string& p) { writePng(p, ldr); }},
        {"small.exr", [&](const std::string& p) { writeExr(p, smallLayers, {}); }},
        {"large.exr", [&](const std::string& p) { writeExr(p, largeLayers, {}); }},
        {"sheet.png",
         [&](const std::string& p) {
             OIIO::ImageBuf buffer(OIIO::ImageSpec(ldr.width, ldr.height, 4, OIIO::TypeDesc::UINT8), const_cast<Rgba8*>(ldr.pixels.data()));
             writeAtomically(p, [&](const std::string& tmp) {
                 if (!buffer.write(tmp, OIIO::TypeDesc::UINT8, "png")) throw InputError(p + ": " + buffer.geterror());
             });
         }},
    };
    for (std::size_t i = 0; i < writers.size(); ++i) {
        const std::string& name = writers[i].first;
        const auto& write = writers[i].second;  // clang 14 lambdas capture no structured bindings
        const std::string path = dir.file(name);
        writeText(path, "old");
        std::string error;
        {
            const FileSizeLimit limit(8192);
            error = errorOf([&] { write(path); });
        }
        EXPECT_TRUE(error.starts_with(path + ": cannot write: File too large")) << name << ": " << error;
        EXPECT_EQ(readBytes(path), "old") << name;
        EXPECT_EQ(dir.entries().size(), i + 1) << name << ": a temporary was left";
        // Without the limit the same write succeeds.
        write(path);
        EXPECT_NE(readBytes(path), "old") << name;
    }
    for (const std::string& entry : dir.entries()) EXPECT_FALSE(contains(entry, ".tmp-")) << entry;
}

// Only regular files are replaced (or created): a FIFO, a folder, a link to a FIFO, a dangling
// link and a loop of links are refused, by name, and stay as they were.
TEST(AtomicFile, OnlyRegularFilesAreReplaced) {
    TempDir dir;
    const std::string fifo = dir.file("fifo"), folder = dir.file("folder");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    fs::create_directory(folder);
    fs::create_symlink("fifo", dir.file("to_fifo"));
    fs::create_symlink("nowhere", dir.file("dangling"));
    fs::create_symlink("loop_b", dir.file("loop_a"));
    fs::create_symlink("loop_a", dir.file("loop_b"));
    const std::vector<std::pair<std::string, std::string>> cases = {
        {fifo, "is a FIFO; outputs replace only regular files"},
        {folder, "is a folder; outputs replace only regular files"},
        {dir.file("to_fifo"), "is a symbolic link to " + dir.file("fifo") + ", which is a FIFO; outputs replace only regular files"},
        {dir.file("dangling"), "is a symbolic link to " + dir.file("nowhere") + ", which does not exist"},
        {dir.file("loop_a"), "is a loop of symbolic links"},
    };
    for (const auto& c : cases) {
        const std::string& path = c.first;  // clang 14 lambdas capture no structured bindings
        const std::string& why = c.second;
        for (const std::string& error : {errorOf([&] { writeFileAtomic(path, "x"); }), errorOf([&] { probeOutput(path); }),
                                         errorOf([&] { writePng(path, noiseLdr(2, 2)); })})
            EXPECT_EQ(error, path + ": cannot write: " + why);
    }
    struct stat st {};
    ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
    EXPECT_TRUE(fs::is_directory(folder));
    EXPECT_TRUE(fs::is_empty(folder));
    EXPECT_FALSE(fs::exists(dir.file("nowhere")));
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"dangling", "fifo", "folder", "loop_a", "loop_b", "to_fifo"}));
}

// A link to a regular file is written through: the target is replaced atomically, its temporary
// beside it (not beside the link), and the link stays a link. A chain of relative links too.
TEST(AtomicFile, SymbolicLinksAreWrittenThroughToTheirTarget) {
    TempDir dir;
    fs::create_directory(dir.path() / "data");
    writeText(dir.file("data/frame.exr"), "old");
    fs::create_symlink("data/frame.exr", dir.file("link.exr"));
    fs::create_symlink("link.exr", dir.file("chain.exr"));
    EXPECT_EQ(outputTarget(dir.file("chain.exr")), dir.file("data/frame.exr"));
    writeFileAtomic(dir.file("chain.exr"), "new");
    EXPECT_TRUE(fs::is_symlink(dir.file("link.exr")));
    EXPECT_TRUE(fs::is_symlink(dir.file("chain.exr")));
    EXPECT_EQ(readBytes(dir.file("data/frame.exr")), "new");
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"chain.exr", "data", "link.exr"}));
    std::vector<std::string> data;
    for (const auto& e : fs::directory_iterator(dir.path() / "data")) data.push_back(e.path().filename().string());
    EXPECT_EQ(data, std::vector<std::string>{"frame.exr"});
}

// The probe finds, before any work, what would fail only at the write: a name the temporary's
// ".tmp-<pid>" suffix pushes past the folder's limit (the name itself fits), a folder that is a
// regular file, a missing folder; it leaves nothing behind. A name that fits with the suffix
// passes.
TEST(AtomicFile, ProbeFindsUnwritableOutputsBeforeAnyWork) {
    TempDir dir;
    const long max = ::pathconf(dir.path().c_str(), _PC_NAME_MAX);
    ASSERT_GT(max, 20);
    const std::string suffix = ".tmp-" + std::to_string(::getpid());
    const std::string tooLong = dir.file(std::string(static_cast<std::size_t>(max) - 4, 'n') + ".exr");
    const std::string fits = dir.file(std::string(static_cast<std::size_t>(max) - suffix.size() - 4, 'f') + ".exr");
    const std::string error = errorOf([&] { probeOutput(tooLong); });
    EXPECT_TRUE(error.starts_with(tooLong + ": cannot write: the file name is " + std::to_string(max) + " bytes")) << error;
    EXPECT_TRUE(contains(error, "shorten it by " + std::to_string(suffix.size()) + " bytes")) << error;
    EXPECT_EQ(errorOf([&] { writeFileAtomic(tooLong, "x"); }), error);
    probeOutput(fits);
    writeText(dir.file("plain"), "file");
    EXPECT_EQ(errorOf([&] { probeOutput(dir.file("plain/out.exr")); }),
              dir.file("plain/out.exr") + ": cannot write: " + dir.file("plain") + " is not a folder");
    EXPECT_EQ(errorOf([&] { probeOutput(dir.file("missing/out.exr")); }),
              dir.file("missing/out.exr") + ": cannot write: no such folder " + dir.file("missing"));
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"plain"});
}

// A read-only folder: root ignores folder permissions, so this runs only as another user.
TEST(AtomicFile, ProbeFindsAReadOnlyFolder) {
    if (::geteuid() == 0) GTEST_SKIP() << "running as root, which may write into a read-only folder";
    TempDir dir;
    fs::create_directory(dir.path() / "ro");
    fs::permissions(dir.path() / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    const std::string error = errorOf([&] { probeOutput(dir.file("ro/out.exr")); });
    fs::permissions(dir.path() / "ro", fs::perms::owner_all);
    EXPECT_EQ(error, dir.file("ro/out.exr") + ": cannot write: cannot create a file in " + dir.file("ro") + ": Permission denied");
}

// A folder that will be created: fine under an existing folder (nothing is made), refused under
// a regular file or with a component over the name limit.
TEST(AtomicFile, ProbeOutputFolderChecksWhereTheFolderWillBeMade) {
    TempDir dir;
    probeOutputFolder(dir.file("a/b/c"));
    probeOutputFolder(dir.path().string());
    EXPECT_TRUE(dir.entries().empty());
    writeText(dir.file("plain"), "file");
    EXPECT_EQ(errorOf([&] { probeOutputFolder(dir.file("plain/reports")); }),
              dir.file("plain/reports") + ": cannot write: cannot create the folder: " + dir.file("plain") + " is not a folder");
    EXPECT_EQ(errorOf([&] { probeOutputFolder(dir.file("plain")); }), dir.file("plain") + ": cannot write: is not a folder");
    EXPECT_TRUE(contains(errorOf([&] { probeOutputFolder(dir.file(std::string(300, 'd'))); }), "above the limit"));
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"plain"});
}

// Two paths are one output when they resolve to one file: "./x" and "x", a link and its target,
// a hard link, "sub/../x"; new files compare by their weakly canonical path.
TEST(AtomicFile, IdentityResolvesLinksAndDots) {
    TempDir dir;
    fs::create_directory(dir.path() / "sub");
    writeText(dir.file("a.exr"), "a");
    writeText(dir.file("b.exr"), "b");
    fs::create_symlink("a.exr", dir.file("link.exr"));
    fs::create_hard_link(dir.file("a.exr"), dir.file("hard.exr"));
    const std::string a = outputIdentity(dir.file("a.exr"));
    EXPECT_EQ(outputIdentity(dir.file("link.exr")), a);
    EXPECT_EQ(outputIdentity(dir.file("hard.exr")), a);
    EXPECT_EQ(outputIdentity(dir.file("sub/../a.exr")), a);
    EXPECT_EQ(outputIdentity(dir.path().string() + "/./a.exr"), a);
    EXPECT_NE(outputIdentity(dir.file("b.exr")), a);
    EXPECT_EQ(outputIdentity(dir.file("sub/../new.exr")), outputIdentity(dir.file("new.exr")));
    EXPECT_NE(outputIdentity(dir.file("new.exr")), outputIdentity(dir.file("new.png")));
}

// pngDefect finds a PNG cut at every length, and bytes after IEND; a whole PNG has none.
TEST(AtomicFile, PngDefectFindsEveryTruncation) {
    TempDir dir;
    writePng(dir.file("whole.png"), noiseLdr(16, 8));
    EXPECT_EQ(pngDefect(dir.file("whole.png")), "");
    EXPECT_EQ(outputDefect(dir.file("whole.png")), "");
    const std::string bytes = readBytes(dir.file("whole.png"));
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        writeText(dir.file("cut.png"), bytes.substr(0, n));
        EXPECT_NE(pngDefect(dir.file("cut.png")), "") << n << " of " << bytes.size() << " bytes";
    }
    writeText(dir.file("long.png"), bytes + "x");
    EXPECT_EQ(pngDefect(dir.file("long.png")), "1 bytes follow the IEND chunk");
}

// outputDefect finds an EXR (multi-part, as ohref writes frames) cut short anywhere: in the
// header, the offset tables, the first part or the last line block; the whole file has none.
TEST(AtomicFile, OutputDefectFindsATruncatedExr) {
    TempDir dir;
    const Image<Rgba16f> frame = noiseHdr(64, 48), shadow = noiseHdr(32, 32);
    const ExrPart parts[] = {{"frame", {{"hdr_color", &frame}}}, {"shadow", {{"shadow_color", &shadow}}}};
    writeExrParts(dir.file("whole.exr"), parts, {{"ohref:job", "{}"}});
    EXPECT_EQ(outputDefect(dir.file("whole.exr")), "");
    const std::string bytes = readBytes(dir.file("whole.exr"));
    for (const std::size_t n : {std::size_t{100}, std::size_t{600}, bytes.size() / 2, bytes.size() - 100, bytes.size() - 1}) {
        writeText(dir.file("cut.exr"), bytes.substr(0, n));
        EXPECT_NE(outputDefect(dir.file("cut.exr")), "") << n << " of " << bytes.size() << " bytes";
    }
}

}  // namespace
}  // namespace ohref::ref
