// ref/io/exr_header_check_test.cpp: an EXR's headers are checked against its own size before
// OpenEXR reads them (ref/io/exr_header_check.h).
#include "ref/io/exr_header_check.h"

#include "ref/io/error.h"
#include "tests/support/test_temp_dir.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <string>

namespace ohref::ref {
namespace {

using testing::TempDir;

// A synthetic EXR header, byte by byte (OpenEXR's file layout: magic, version, attributes of
// name\0 type\0 int32 size value, a NUL after each header).
struct Bytes {
    std::string s;
    Bytes& u32(std::uint32_t v) {
        for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
        return *this;
    }
    Bytes& cstr(const std::string& v) {
        s += v;
        s.push_back('\0');
        return *this;
    }
    Bytes& attribute(const std::string& name, const std::string& type, std::uint32_t claimed, const std::string& value) {
        cstr(name).cstr(type).u32(claimed);
        s += value;
        return *this;
    }
    Bytes& box(std::int32_t x0, std::int32_t y0, std::int32_t x1, std::int32_t y1) {
        return u32(static_cast<std::uint32_t>(x0)).u32(static_cast<std::uint32_t>(y0)).u32(static_cast<std::uint32_t>(x1)).u32(
            static_cast<std::uint32_t>(y1));
    }
    Bytes& end() {
        s.push_back('\0');
        return *this;
    }
};

Bytes start(std::uint32_t version = 2) {
    Bytes b;
    b.u32(20000630u).u32(version);
    return b;
}

std::string write(TempDir& dir, const std::string& name, const std::string& bytes) {
    const std::string path = dir.file(name);
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

// The InputError's message, or "" when the check passed.
std::string problem(const std::string& path) {
    try {
        checkExrHeaders(path);
        return "";
    } catch (const InputError& e) {
        return e.what();
    }
}

TEST(ExrHeaderCheck, OhrefsOwnReferencesPass) {
    for (const char* name : {"human_high.exr", "human_head_turned_before.exr"}) {
        const std::string path = std::string(OHREF_SOURCE_DIR) + "/golden/refs/" + name;
        EXPECT_EQ(problem(path), "") << path;
    }
}

TEST(ExrHeaderCheck, SoundSyntheticHeadersPass) {
    TempDir dir;
    Bytes one = start();
    one.attribute("compression", "compression", 1, std::string(1, '\0'));
    one.cstr("dataWindow").cstr("box2i").u32(16).box(0, 0, 15, 8);
    one.end();
    EXPECT_EQ(problem(write(dir, "one.exr", one.s + std::string(64, 'x'))), "");

    Bytes two = start(2 | 0x1000);
    two.attribute("name", "string", 1, "a").end();
    two.attribute("name", "string", 1, "b").end();
    two.end();
    EXPECT_EQ(problem(write(dir, "two.exr", two.s)), "");
}

TEST(ExrHeaderCheck, AnAttributeLargerThanTheRestOfTheFileIsRefusedNamingIt) {
    TempDir dir;
    Bytes b = start();
    b.attribute("compression", "compression", 1, std::string(1, '\0'));
    b.cstr("owner").cstr("string").u32(1416789223u);
    b.s += std::string(100, 'x');
    const std::string path = write(dir, "huge.exr", b.s);
    EXPECT_EQ(problem(path), path + ": cannot read: not a valid EXR: part 0: attribute 'owner' (string) claims 1416789223 bytes, "
                                   "and 100 bytes of the file follow it");
}

TEST(ExrHeaderCheck, BadSizesNamesWindowsAndEndsAreRefused) {
    TempDir dir;
    struct Case {
        const char* name;
        std::string bytes;
        std::string message;  // after "<path>: cannot read: not a valid EXR: "
    };
    Bytes negative = start();
    negative.cstr("owner").cstr("string").u32(0xFFFFFFF0u).end();
    Bytes longName = start();
    longName.attribute(std::string(32, 'n'), "string", 1, "a").end();
    Bytes longNameAllowed = start(2 | 0x400);
    longNameAllowed.attribute(std::string(32, 'n'), "string", 1, "a").end();
    Bytes unterminated = start();
    unterminated.attribute("owner", "string", 1, "a");
    Bytes wide = start();
    wide.cstr("dataWindow").cstr("box2i").u32(16).box(0, 0, 199999, 0).end();
    Bytes inverted = start();
    inverted.cstr("displayWindow").cstr("box2i").u32(16).box(0, 10, 15, 0).end();
    Bytes noPart = start(2 | 0x1000);
    noPart.end();
    const Case cases[] = {
        {"magic.exr", std::string("\x89PNG\r\n\x1a\n", 8), "no EXR magic number"},
        {"short.exr", std::string("v/1", 3), "the file ends inside the magic number"},
        {"negative.exr", negative.s, "part 0: attribute 'owner' (string) claims -16 bytes, and 1 bytes of the file follow it"},
        {"long-name.exr", longName.s, "an attribute name 'nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn...' is longer than 31 characters"},
        {"unterminated.exr", unterminated.s, "the file ends inside an attribute name"},
        {"wide.exr", wide.s, "part 0: dataWindow is 200000x1 (expected 1 to 131072 a side)"},
        {"inverted.exr", inverted.s, "part 0: displayWindow is 16x-9 (expected 1 to 131072 a side)"},
        {"no-part.exr", noPart.s, "a multi-part file with no part"},
    };
    for (const Case& c : cases) {
        const std::string path = write(dir, c.name, c.bytes);
        EXPECT_EQ(problem(path), path + ": cannot read: not a valid EXR: " + c.message) << c.name;
    }
    EXPECT_EQ(problem(write(dir, "long-name-allowed.exr", longNameAllowed.s)), "");
    // Bytes of a name that are not printable ASCII are written as \xNN in the message.
    Bytes binary = start();
    binary.cstr(std::string("o\x01\xe9") + "\\").cstr("string").u32(99).end();
    const std::string binaryPath = write(dir, "binary.exr", binary.s);
    EXPECT_EQ(problem(binaryPath), binaryPath + ": cannot read: not a valid EXR: part 0: attribute 'o\\x01\\xe9\\x5c' (string) claims 99 "
                                                "bytes, and 1 bytes of the file follow it");
    EXPECT_NE(problem(dir.file("missing.exr")).find("missing.exr: cannot read"), std::string::npos);
}

}  // namespace
}  // namespace ohref::ref
