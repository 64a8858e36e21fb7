#include "ref/io/exr_header_check.h"

#include "ref/io/error.h"
#include "ref/io/input_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace ohref::ref {

namespace {

// EXR version field flags (OpenEXR's "Technical Introduction", the version field).
constexpr std::uint32_t kLongNames = 0x400;
constexpr std::uint32_t kMultiPart = 0x1000;
constexpr std::uint32_t kMagic = 20000630u;  // 76 2f 31 01, little-endian

// A name as it goes into a message: printable ASCII as is, any other byte as \xNN.
std::string printable(const std::string& name) {
    static const char kHex[] = "0123456789abcdef";
    std::string out;
    for (const char c : name) {
        const unsigned char u = static_cast<unsigned char>(c);
        if (u >= 0x20 && u < 0x7F && u != '\\') {
            out.push_back(c);
        } else {
            out += "\\x";
            out.push_back(kHex[u >> 4]);
            out.push_back(kHex[u & 0xF]);
        }
    }
    return out;
}

class HeaderReader {
public:
    explicit HeaderReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
        if (!in_) throw InputError(path + ": cannot read: " + std::strerror(errno));
        in_.seekg(0, std::ios::end);
        size_ = static_cast<std::int64_t>(in_.tellg());
        in_.seekg(0, std::ios::beg);
    }

    [[noreturn]] void fail(const std::string& what) const { throw InputError(path_ + ": cannot read: not a valid EXR: " + what); }

    std::int64_t offset() { return static_cast<std::int64_t>(in_.tellg()); }
    std::int64_t size() const { return size_; }

    void bytes(char* out, std::int64_t n, const char* what) {
        if (n > size_ - offset()) fail(std::string("the file ends inside ") + what);
        in_.read(out, n);
        if (!in_) fail(std::string("cannot read ") + what);
    }

    std::uint32_t u32(const char* what) {
        unsigned char b[4];
        bytes(reinterpret_cast<char*>(b), 4, what);
        return std::uint32_t{b[0]} | (std::uint32_t{b[1]} << 8) | (std::uint32_t{b[2]} << 16) | (std::uint32_t{b[3]} << 24);
    }

    // A NUL-terminated name of at most maxLength characters ("" for the NUL that ends a header).
    std::string name(std::size_t maxLength, const char* what) {
        std::string s;
        for (;;) {
            char c;
            bytes(&c, 1, what);
            if (c == '\0') return s;
            if (s.size() == maxLength)
                fail(std::string(what) + " '" + printable(s) + "...' is longer than " + std::to_string(maxLength) + " characters");
            s.push_back(c);
        }
    }

    void skip(std::int64_t n) { in_.seekg(n, std::ios::cur); }

private:
    std::string path_;
    std::ifstream in_;
    std::int64_t size_ = 0;
};

// box2i: four int32, xMin yMin xMax yMax.
void checkWindow(HeaderReader& reader, const std::string& attribute, int part) {
    std::int32_t v[4];
    for (std::int32_t& x : v) x = static_cast<std::int32_t>(reader.u32("a window"));
    const std::int64_t width = std::int64_t{v[2]} - v[0] + 1, height = std::int64_t{v[3]} - v[1] + 1;
    if (width < 1 || height < 1 || width > kMaxExrSide || height > kMaxExrSide)
        reader.fail("part " + std::to_string(part) + ": " + attribute + " is " + std::to_string(width) + "x" +
                    std::to_string(height) + " (expected 1 to " + std::to_string(kMaxExrSide) + " a side)");
}

}  // namespace

bool isExrFile(const std::string& path) {
    // Only a regular file is looked into: opening a FIFO would wait for a writer.
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    std::ifstream in(path, std::ios::binary);
    unsigned char magic[4] = {};
    in.read(reinterpret_cast<char*>(magic), 4);
    return in && (std::uint32_t{magic[0]} | (std::uint32_t{magic[1]} << 8) | (std::uint32_t{magic[2]} << 16) |
                  (std::uint32_t{magic[3]} << 24)) == kMagic;
}

void checkExrHeaders(const std::string& path) {
    // A regular file within the limit, before anything opens it (a FIFO would block the open).
    checkInputFile(path, kMaxExrInputBytes, "an EXR input");
    HeaderReader reader(path);
    if (reader.u32("the magic number") != kMagic) reader.fail("no EXR magic number");
    const std::uint32_t version = reader.u32("the version field");
    const std::size_t maxName = (version & kLongNames) ? 255 : 31;
    const bool multiPart = (version & kMultiPart) != 0;
    for (int part = 0;; ++part) {
        int attributes = 0;
        for (;; ++attributes) {
            const std::string attribute = reader.name(maxName, "an attribute name");
            if (attribute.empty()) break;  // the end of this header
            const std::string type = reader.name(maxName, "an attribute type");
            const std::int64_t claimed = static_cast<std::int32_t>(reader.u32("an attribute size"));
            const std::int64_t left = reader.size() - reader.offset();
            if (claimed < 0 || claimed > left)
                reader.fail("part " + std::to_string(part) + ": attribute '" + printable(attribute) + "' (" + printable(type) + ") claims " +
                            std::to_string(claimed) + " bytes, and " + std::to_string(left) +
                            " bytes of the file follow it");
            if ((attribute == "dataWindow" || attribute == "displayWindow") && type == "box2i" && claimed == 16) {
                checkWindow(reader, attribute, part);
            } else {
                reader.skip(claimed);
            }
        }
        if (!multiPart) {
            if (attributes == 0) reader.fail("an empty header");
            return;
        }
        if (attributes == 0) {
            if (part == 0) reader.fail("a multi-part file with no part");
            return;  // the empty header that ends the list of parts
        }
    }
}

}  // namespace ohref::ref
