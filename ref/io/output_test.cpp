#include "ref/io/output.h"
#include "tests/support/test_temp_dir.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <unistd.h>

namespace ohref::ref {
namespace {

namespace fs = std::filesystem;
using raster::Half;
using raster::Image;
using raster::Rgb16f;
using raster::Rgba16f;
using raster::Rgba8;

// A fresh folder under the system temp directory, removed at the end of the test.
using testing::TempDir;

Half halfBits(std::uint16_t bits) { return Half{bits}; }

// A 5×3 Rgba16f image whose halves cover the interesting cases: ±0, 1, the largest finite half
// 65504, the smallest subnormal 2⁻²⁴, the largest subnormal, infinities, and distinct per-pixel values.
Image<Rgba16f> testHdr() {
    Image<Rgba16f> image(5, 3);
    const std::uint16_t special[] = {0x0000, 0x8000, 0x3c00, 0x7bff, 0x0001, 0x03ff, 0x7c00, 0xfc00};
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            const int i = y * 5 + x;
            image(x, y) = {halfBits(special[i % 8]), halfBits(static_cast<std::uint16_t>(0x3800 + i)),
                           Half::fromFloat(static_cast<float>(x) - 2.5f), Half::fromFloat(0.25f * y)};
        }
    return image;
}

std::uint32_t floatBits(float v) { return std::bit_cast<std::uint32_t>(v); }

bool hasAttribute(const ExrContents& c, const std::string& name) {
    return std::any_of(c.stringMetadata.begin(), c.stringMetadata.end(), [&](const auto& kv) { return kv.first == name; });
}

// Round trip (output.h): HALF channels keep the stored bits, including ±0, 65504, subnormals and
// infinities; row 0 comes back first. Half → float is exact, so comparing float bits compares halves.
TEST(Output, ExrRgba16fRoundTripIsBitExact) {
    TempDir dir;
    const Image<Rgba16f> hdr = testHdr();
    const ExrLayer layers[] = {{"hdr_color", &hdr}};
    writeExr(dir.file("frame.exr"), layers, {});

    const std::vector<float> back = readExrChannels(dir.file("frame.exr"), "hdr_color", 4);
    ASSERT_EQ(back.size(), 5u * 3u * 4u);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            const Rgba16f& p = hdr(x, y);
            const Half expected[4] = {p.r, p.g, p.b, p.a};
            for (int c = 0; c < 4; ++c)
                EXPECT_EQ(floatBits(back[(y * 5 + x) * 4 + c]), floatBits(expected[c].toFloat()))
                    << "pixel (" << x << ", " << y << ") channel " << c;
        }
    EXPECT_EQ(back[3 * 4 + 0], 65504.0f);
    EXPECT_EQ(back[4 * 4 + 0], std::ldexp(1.0f, -24));
}

// Round trip (output.h): an RGB16F layer keeps its bits too, alongside another layer.
TEST(Output, ExrRgb16fAndFloatLayersRoundTrip) {
    TempDir dir;
    const Image<Rgba16f> hdr = testHdr();
    Image<Rgb16f> sss(5, 3);
    Image<float> depth(5, 3);
    for (int i = 0; i < 15; ++i) {
        sss.pixels[i] = {halfBits(static_cast<std::uint16_t>(0x0100 + i)), halfBits(0x7bff), halfBits(0x8001)};
        depth.pixels[i] = 1.0f / static_cast<float>(i + 3);
    }
    const ExrLayer layers[] = {{"hdr_color", &hdr}, {"sss_accum", &sss}, {"depth", &depth}};
    writeExr(dir.file("frame.exr"), layers, {});

    const std::vector<float> rgb = readExrChannels(dir.file("frame.exr"), "sss_accum", 3);
    const std::vector<float> z = readExrChannels(dir.file("frame.exr"), "depth", 1);
    ASSERT_EQ(rgb.size(), 45u);
    ASSERT_EQ(z.size(), 15u);
    for (int i = 0; i < 15; ++i) {
        EXPECT_EQ(floatBits(rgb[i * 3 + 0]), floatBits(sss.pixels[i].r.toFloat())) << "pixel " << i;
        EXPECT_EQ(floatBits(rgb[i * 3 + 1]), floatBits(65504.0f)) << "pixel " << i;
        EXPECT_EQ(floatBits(rgb[i * 3 + 2]), floatBits(sss.pixels[i].b.toFloat())) << "pixel " << i;
        EXPECT_EQ(floatBits(z[i]), floatBits(depth.pixels[i])) << "pixel " << i;
    }
}

// output.h: RGBA8 is stored as HALF code/255, and round(h·255) recovers every one of the 256 codes.
TEST(Output, ExrRgba8RecoversAll256Codes) {
    TempDir dir;
    Image<Rgba8> ldr(256, 1);
    for (int code = 0; code < 256; ++code) {
        const auto c = static_cast<std::uint8_t>(code);
        ldr(code, 0) = {c, static_cast<std::uint8_t>(255 - code), c, static_cast<std::uint8_t>(code ^ 0x5a)};
    }
    const ExrLayer layers[] = {{"ldr_tonemap", &ldr}};
    writeExr(dir.file("ldr.exr"), layers, {});

    const std::vector<float> back = readExrChannels(dir.file("ldr.exr"), "ldr_tonemap", 4);
    ASSERT_EQ(back.size(), 256u * 4u);
    for (int x = 0; x < 256; ++x) {
        const Rgba8& p = ldr(x, 0);
        const int expected[4] = {p.r, p.g, p.b, p.a};
        for (int c = 0; c < 4; ++c)
            EXPECT_EQ(static_cast<int>(std::lround(back[x * 4 + c] * 255.0f)), expected[c])
                << "pixel " << x << " channel " << c << " half " << back[x * 4 + c];
    }
}

// output.h: a UINT layer (triangle IDs, depth24 codes) round-trips exactly, including 2³²−1.
TEST(Output, ExrUintLayerRoundTripsExactly) {
    TempDir dir;
    Image<std::uint32_t> ids(4, 2);
    const std::uint32_t values[] = {0u, 1u, 0xffffffffu, 0x00ffffffu, 12345678u, 0x80000000u, 7u, 0xfffffffeu};
    std::copy(std::begin(values), std::end(values), ids.pixels.begin());
    Image<float> depth(4, 2, 0.5f);
    const ExrLayer layers[] = {{"depth", &depth}, {"triangle_id", &ids}};
    writeExr(dir.file("ids.exr"), layers, {});

    EXPECT_EQ(readExrUintChannel(dir.file("ids.exr"), "triangle_id"),
              std::vector<std::uint32_t>(ids.pixels.begin(), ids.pixels.end()));
    EXPECT_THROW(readExrUintChannel(dir.file("ids.exr"), "depth"), InputError);
}

// output.h: channel names are "<layer>.R/G/B/A", "<layer>.R/G/B" and "<layer>.Y", and the size is kept.
TEST(Output, ExrChannelNamesFollowLayers) {
    TempDir dir;
    const Image<Rgba16f> hdr = testHdr();
    const Image<Rgb16f> sss(5, 3);
    const Image<Rgba8> ldr(5, 3);
    const Image<float> depth(5, 3);
    const Image<std::uint32_t> ids(5, 3);
    const ExrLayer layers[] = {
        {"hdr_color", &hdr}, {"sss_accum", &sss}, {"final", &ldr}, {"depth", &depth}, {"triangle_id", &ids}};
    writeExr(dir.file("frame.exr"), layers, {});

    const ExrContents contents = readExrHeader(dir.file("frame.exr"));
    EXPECT_EQ(contents.width, 5);
    EXPECT_EQ(contents.height, 3);
    // EXR keeps channels sorted by name, whatever order the layers came in
    const std::vector<std::string>& names = contents.channelNames;
    const std::vector<std::string> expected = {
        "depth.Y",     "final.A",     "final.B",     "final.G",     "final.R",     "hdr_color.A",
        "hdr_color.B", "hdr_color.G", "hdr_color.R", "sss_accum.B", "sss_accum.G", "sss_accum.R",
        "triangle_id.Y"};
    EXPECT_EQ(names, expected);
}

// The EXR is an ordinary one to other tools: OpenImageIO reads it with the per-channel formats
// output.h documents (HALF for 16F and RGBA8 layers, FLOAT, UINT) and the same half bits.
TEST(Output, ExrReadsInOpenImageIO) {
    TempDir dir;
    const Image<Rgba16f> hdr = testHdr();
    const Image<Rgba8> ldr(5, 3, Rgba8{255, 0, 128, 255});
    const Image<float> depth(5, 3, 0.75f);
    const Image<std::uint32_t> ids(5, 3, 42u);
    const ExrLayer layers[] = {{"hdr_color", &hdr}, {"final", &ldr}, {"depth", &depth}, {"triangle_id", &ids}};
    writeExr(dir.file("frame.exr"), layers, {});

    auto in = OIIO::ImageInput::open(dir.file("frame.exr"));
    ASSERT_TRUE(in) << OIIO::geterror();
    const OIIO::ImageSpec& spec = in->spec();
    ASSERT_EQ(spec.nchannels, 10);
    for (int c = 0; c < spec.nchannels; ++c) {
        const std::string& name = spec.channelnames[c];
        const OIIO::TypeDesc expected = name == "depth.Y"         ? OIIO::TypeDesc::FLOAT
                                        : name == "triangle_id.Y" ? OIIO::TypeDesc::UINT
                                                                  : OIIO::TypeDesc::HALF;
        EXPECT_EQ(spec.channelformat(c), expected) << name;
    }
    const auto r = std::find(spec.channelnames.begin(), spec.channelnames.end(), "hdr_color.R");
    ASSERT_NE(r, spec.channelnames.end());
    const int first = static_cast<int>(r - spec.channelnames.begin());
    std::vector<std::uint16_t> bits(15);
    ASSERT_TRUE(in->read_image(0, 0, first, first + 1, OIIO::TypeDesc::HALF, bits.data())) << in->geterror();
    for (int i = 0; i < 15; ++i) EXPECT_EQ(bits[i], hdr.pixels[i].r.bits) << "pixel " << i;
}

// output.h: string metadata comes back as header attributes, and nothing time- or host-dependent
// (DateTime, Software, HostComputer) is in the header (docs/architecture.md §7).
TEST(Output, ExrMetadataRoundTripsWithoutTimeOrHost) {
    TempDir dir;
    const Image<Rgba16f> hdr = testHdr();
    const ExrLayer layers[] = {{"hdr_color", &hdr}};
    const std::string job = "{\n  \"output\": {\"width\": 5, \"height\": 3},\n  \"name\": \"caf\xc3\xa9\"\n}";
    writeExr(dir.file("frame.exr"), layers, {{"ohref:job", job}, {"ohref:version", "0.1.0"}});

    const ExrContents contents = readExrHeader(dir.file("frame.exr"));
    const auto find = [&](const std::string& name) -> std::string {
        for (const auto& [k, v] : contents.stringMetadata)
            if (k == name) return v;
        return "<missing>";
    };
    EXPECT_EQ(find("ohref:job"), job);
    EXPECT_EQ(find("ohref:version"), "0.1.0");
    // The caller's strings are the header's only string attributes
    const StringMetadata expected = {{"ohref:job", job}, {"ohref:version", "0.1.0"}};
    EXPECT_EQ(contents.stringMetadata, expected);
    for (const char* forbidden : {"DateTime", "Software", "HostComputer", "capDate", "utcOffset", "owner"})
        EXPECT_FALSE(hasAttribute(contents, forbidden)) << forbidden;
    // The raw bytes too, whatever names OpenImageIO maps attributes to when reading
    const std::string bytes = readFile(dir.file("frame.exr"));
    for (const char* forbidden : {"DateTime", "Software", "HostComputer", "capDate", "utcOffset"})
        EXPECT_EQ(bytes.find(forbidden), std::string::npos) << forbidden;
}

// docs/architecture.md §7: writing the same layers and metadata twice gives byte-identical files.
TEST(Output, ExrAndPngAreByteStable) {
    TempDir dir;
    const Image<Rgba16f> hdr = testHdr();
    Image<Rgba8> ldr(5, 3);
    for (std::size_t i = 0; i < ldr.pixels.size(); ++i) {
        const auto c = static_cast<std::uint8_t>(i * 17);
        ldr.pixels[i] = {c, static_cast<std::uint8_t>(c + 1), static_cast<std::uint8_t>(c + 2), 255};
    }
    const ExrLayer layers[] = {{"hdr_color", &hdr}, {"final", &ldr}};
    const StringMetadata metadata = {{"ohref:job", "{}"}, {"ohref:version", "0.1.0"}};
    writeExr(dir.file("a.exr"), layers, metadata);
    writeExr(dir.file("b.exr"), layers, metadata);
    EXPECT_EQ(readFile(dir.file("a.exr")), readFile(dir.file("b.exr")));

    writePng(dir.file("a.png"), ldr);
    writePng(dir.file("b.png"), ldr);
    const std::string png = readFile(dir.file("a.png"));
    EXPECT_EQ(png, readFile(dir.file("b.png")));
    EXPECT_EQ(png.find("tIME"), std::string::npos) << "PNG has a time chunk";
}

// docs/architecture.md §5: a missing folder throws InputError naming the path and leaves no file behind.
TEST(Output, MissingFolderThrowsAndLeavesNoFile) {
    TempDir dir;
    const Image<Rgba16f> hdr = testHdr();
    const Image<Rgba8> ldr(5, 3);
    const ExrLayer layers[] = {{"hdr_color", &hdr}};
    for (const std::string& path : {dir.file("missing/frame.exr"), dir.file("missing/final.png")}) {
        try {
            if (path.ends_with(".exr"))
                writeExr(path, layers, {});
            else
                writePng(path, ldr);
            ADD_FAILURE() << "no error for " << path;
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()), path + ": cannot write: no such folder " + dir.file("missing"));
        }
        EXPECT_FALSE(fs::exists(path));
    }
    EXPECT_TRUE(dir.entries().empty());
}

// docs/architecture.md §5: a failed write (layers of different sizes, bad metadata) keeps the old file as it was.
TEST(Output, FailedWriteKeepsTheOldFile) {
    TempDir dir;
    const std::string path = dir.file("frame.exr");
    const Image<Rgba16f> hdr = testHdr();
    const ExrLayer good[] = {{"hdr_color", &hdr}};
    writeExr(path, good, {});
    const std::string before = readFile(path);

    const Image<Rgba8> small(4, 3);
    const ExrLayer mismatched[] = {{"hdr_color", &hdr}, {"final", &small}};
    try {
        writeExr(path, mismatched, {});
        ADD_FAILURE() << "no error for mismatched sizes";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  path + ": cannot write: layer 'final' is 4x3, expected 5x3 as layer 'hdr_color'");
    }
    EXPECT_THROW(writeExr(path, good, {{"job", "{}"}}), InputError);
    const ExrLayer twice[] = {{"hdr_color", &hdr}, {"hdr_color", &hdr}};
    EXPECT_THROW(writeExr(path, twice, {}), InputError);
    EXPECT_THROW(writeExr(path, std::span<const ExrLayer>{}, {}), InputError);
    const ExrLayer badName[] = {{"hdr.color", &hdr}};
    EXPECT_THROW(writeExr(path, badName, {}), InputError);
    const ExrLayer null[] = {{"hdr_color", static_cast<const Image<Rgba16f>*>(nullptr)}};
    EXPECT_THROW(writeExr(path, null, {}), InputError);

    EXPECT_EQ(readFile(path), before);
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"frame.exr"});
}

// output.h: a PNG reads back with the same RGBA bytes per pixel, row 0 on top.
TEST(Output, PngRoundTripKeepsBytes) {
    TempDir dir;
    Image<Rgba8> image(7, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 7; ++x)
            image(x, y) = {static_cast<std::uint8_t>(x * 36), static_cast<std::uint8_t>(y * 120),
                           static_cast<std::uint8_t>(x * y * 11), static_cast<std::uint8_t>(255 - x * 30)};
    writePng(dir.file("final.png"), image);

    // Read the bytes as stored: straight alpha, no premultiplication on read
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(dir.file("final.png"), &config);
    ASSERT_TRUE(in) << OIIO::geterror();
    ASSERT_EQ(in->spec().width, 7);
    ASSERT_EQ(in->spec().height, 3);
    ASSERT_EQ(in->spec().nchannels, 4);
    std::vector<Rgba8> back(21);
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, back.data())) << in->geterror();
    in->close();
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 7; ++x) {
            const Rgba8& a = image(x, y);
            const Rgba8& b = back[y * 7 + x];
            EXPECT_TRUE(a == b) << "pixel (" << x << ", " << y << "): wrote " << int(a.r) << "," << int(a.g) << ","
                                << int(a.b) << "," << int(a.a) << " read " << int(b.r) << "," << int(b.g) << ","
                                << int(b.b) << "," << int(b.a);
        }
}

// Reading errors name the file: a missing file, a PNG passed as EXR, a missing layer.
TEST(Output, ReadErrorsNameTheFile) {
    TempDir dir;
    EXPECT_THROW(readExrHeader(dir.file("none.exr")), InputError);
    const Image<Rgba8> ldr(2, 2);
    writePng(dir.file("final.png"), ldr);
    try {
        readExrHeader(dir.file("final.png"));
        ADD_FAILURE() << "a PNG read as EXR";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(dir.file("final.png") + ": cannot read: ", 0), 0u) << e.what();
    }
    const ExrLayer layers[] = {{"final", &ldr}};
    writeExr(dir.file("final.exr"), layers, {});
    try {
        readExrChannels(dir.file("final.exr"), "hdr_color", 4);
        ADD_FAILURE() << "a missing layer read";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), dir.file("final.exr") + ": cannot read: no channel hdr_color.R");
    }
}

}  // namespace
}  // namespace ohref::ref
