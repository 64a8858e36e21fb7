#include "ref/io/radiance_hdr.h"
#include "tests/support/test_temp_dir.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace ohref::ref {
namespace {

using testing::TempDir;

std::span<const std::uint8_t> bytesOf(const std::string& s) {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// Pixels with every exponent class: 0 (black), small, 128 (around 1), large; varied mantissas.
std::vector<std::uint8_t> rgbePixels(int w, int h) {
    std::vector<std::uint8_t> p(static_cast<std::size_t>(w) * h * 4);
    for (std::size_t i = 0; i < p.size() / 4; ++i) {
        const std::uint8_t e = i % 7 == 0 ? 0 : i % 5 == 0 ? 1 : i % 3 == 0 ? 250 : static_cast<std::uint8_t>(120 + i % 16);
        p[4 * i + 0] = static_cast<std::uint8_t>(i % 9 < 4 ? 200 : i * 37);
        p[4 * i + 1] = static_cast<std::uint8_t>(i * 11);
        p[4 * i + 2] = 128;
        p[4 * i + 3] = e;
    }
    return p;
}

std::string header(int w, int h) {
    return "#?RADIANCE\n# made by a test\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n-Y " + std::to_string(h) + " +X " +
           std::to_string(w) + "\n";
}

// Each row run-length encoded per channel: runs where bytes repeat, literals elsewhere.
std::string rleFile(int w, int h, const std::vector<std::uint8_t>& px) {
    std::string out = header(w, h);
    for (int y = 0; y < h; ++y) {
        out += std::string{2, 2, static_cast<char>(w >> 8), static_cast<char>(w & 255)};
        for (int c = 0; c < 4; ++c) {
            std::vector<std::uint8_t> ch(w);
            for (int x = 0; x < w; ++x) ch[x] = px[(static_cast<std::size_t>(y) * w + x) * 4 + c];
            for (int x = 0; x < w;) {
                int run = 1;
                while (x + run < w && run < 127 && ch[x + run] == ch[x]) ++run;
                if (run >= 3) {
                    out += static_cast<char>(128 + run);
                    out += static_cast<char>(ch[x]);
                    x += run;
                } else {
                    const int n = std::min(w - x, 2);
                    out += static_cast<char>(n);
                    for (int k = 0; k < n; ++k) out += static_cast<char>(ch[x + k]);
                    x += n;
                }
            }
        }
    }
    return out;
}

std::string flatFile(int w, int h, const std::vector<std::uint8_t>& px) {
    return header(w, h) + std::string(reinterpret_cast<const char*>(px.data()), px.size());
}

std::vector<float> readWithOiio(const std::string& path, int& w, int& h) {
    auto in = OIIO::ImageInput::open(path);
    EXPECT_TRUE(in) << OIIO::geterror();
    if (!in) return {};
    w = in->spec().width, h = in->spec().height;
    std::vector<float> out(static_cast<std::size_t>(w) * h * 3);
    EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, out.data()));
    return out;
}

void expectSameAsOiio(const std::string& path) {
    const std::string file = readFile(path);
    const std::optional<RadianceHeader> h = radianceHeader(bytesOf(file));
    ASSERT_TRUE(h) << path;
    int w = 0, hh = 0;
    const std::vector<float> oiio = readWithOiio(path, w, hh);
    ASSERT_EQ(h->width, w);
    ASSERT_EQ(h->height, hh);
    const std::vector<float> ours = decodeRadiance(bytesOf(file), *h, path);
    ASSERT_EQ(ours.size(), oiio.size());
    EXPECT_EQ(std::memcmp(ours.data(), oiio.data(), ours.size() * sizeof(float)), 0) << path << ": not the same bits";
}

// Run-length encoded, flat, and narrow (always flat) files decode to OpenImageIO's bits.
TEST(RadianceHdr, DecodesToTheBitsOpenImageIOGives) {
    const TempDir dir;
    for (const auto& [w, h] : {std::pair{37, 5}, std::pair{8, 3}, std::pair{300, 2}}) {
        const std::vector<std::uint8_t> px = rgbePixels(w, h);
        writeFileAtomic(dir.file("rle.hdr"), rleFile(w, h, px));
        expectSameAsOiio(dir.file("rle.hdr"));
        writeFileAtomic(dir.file("flat.hdr"), flatFile(w, h, px));
        expectSameAsOiio(dir.file("flat.hdr"));
    }
    const std::vector<std::uint8_t> narrow = rgbePixels(5, 4);
    writeFileAtomic(dir.file("narrow.hdr"), flatFile(5, 4, narrow));
    expectSameAsOiio(dir.file("narrow.hdr"));
}

// The shared assets' environments (skipped when ../shared is absent).
TEST(RadianceHdr, SharedEnvironmentsDecodeToOpenImageIOsBits) {
    const std::filesystem::path env = std::filesystem::path(OHREF_SHARED_DIR) / "assets" / "env";
    if (!std::filesystem::exists(env)) GTEST_SKIP() << env << " is absent";
    int checked = 0;
    for (const auto& e : std::filesystem::directory_iterator(env))
        if (e.path().extension() == ".hdr") expectSameAsOiio(e.path().string()), ++checked;
    EXPECT_GT(checked, 0);
}

// Not taken: no "#?", XYZE, another orientation; taken, a cut file is an InputError.
TEST(RadianceHdr, OtherFilesAreLeftAndCutOnesRefused) {
    EXPECT_FALSE(radianceHeader(bytesOf("P6\n1 1\n255\nabc")));
    EXPECT_FALSE(radianceHeader(bytesOf("#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\nabcd")));
    EXPECT_FALSE(radianceHeader(bytesOf("#?RADIANCE\n\n+Y 1 +X 1\nabcd")));
    EXPECT_FALSE(radianceHeader(bytesOf("#?RADIANCE\n\n-Y 1 +X 1")));
    const std::optional<RadianceHeader> plain = radianceHeader(bytesOf("#?RGBE\n\n-Y 1 +X 2\nabcdabcd"));
    ASSERT_TRUE(plain);
    EXPECT_EQ(plain->width, 2);
    const std::vector<std::uint8_t> px = rgbePixels(20, 3);
    const std::string whole = rleFile(20, 3, px);
    const std::string cut = whole.substr(0, whole.size() - 5);
    const std::optional<RadianceHeader> h = radianceHeader(bytesOf(cut));
    ASSERT_TRUE(h);
    EXPECT_THROW(decodeRadiance(bytesOf(cut), *h, "cut.hdr"), InputError);
    std::string overflow = header(20, 1) + std::string{2, 2, 0, 20} + std::string{static_cast<char>(128 + 30), 1};
    const std::optional<RadianceHeader> o = radianceHeader(bytesOf(overflow));
    ASSERT_TRUE(o);
    EXPECT_THROW(decodeRadiance(bytesOf(overflow), *o, "overflow.hdr"), InputError);
}

}  // namespace
}  // namespace ohref::ref
