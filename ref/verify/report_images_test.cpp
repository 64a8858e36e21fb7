#include "ref/verify/report_images.h"

#include "post/tonemap.h"

#include <gtest/gtest.h>

namespace ohref::ref {
namespace {

ImageLayer layer(const std::string& name, std::vector<std::string> channels, std::vector<double> values, bool half) {
    ImageLayer l;
    l.name = name;
    l.width = static_cast<int>(values.size() / channels.size());
    l.height = 1;
    l.isHalf.assign(channels.size(), half);
    l.channels = std::move(channels);
    for (double v : values) l.halfBits.push_back(half ? raster::floatToHalfBits(static_cast<float>(v), raster::HalfRounding::NearestEven) : 0);
    l.values = std::move(values);
    return l;
}

// RFC 4648 §10's test vectors.
TEST(ReportImages, Base64MatchesRfc4648) {
    for (const auto& [in, out] : std::vector<std::pair<std::string, std::string>>{
             {"", ""}, {"f", "Zg=="}, {"fo", "Zm8="}, {"foo", "Zm9v"}, {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="}, {"foobar", "Zm9vYmFy"}})
        EXPECT_EQ(base64Encode(in.data(), in.size()), out) << in;
}

// The page's kinds: from the buffer table where the name is a buffer, else from channels and values.
TEST(ReportImages, KindsFollowTheBufferTable) {
    EXPECT_EQ(layerKind(layer("hdr_color", {"R", "G", "B", "A"}, {1, 2, 3, 1}, true)), LayerKind::Hdr);
    EXPECT_EQ(layerKind(layer("final", {"R", "G", "B", "A"}, {1, 0, 0, 1}, true)), LayerKind::Ldr);
    EXPECT_EQ(layerKind(layer("skin_mask", {"Y"}, {0.5}, false)), LayerKind::Mask);
    EXPECT_EQ(layerKind(layer("triangle_id", {"Y"}, {7}, false)), LayerKind::Id);
    EXPECT_EQ(layerKind(layer("depth", {"Y"}, {0.5}, false)), LayerKind::Depth);
    EXPECT_EQ(layerKind(layer("image", {"R", "G", "B"}, {1, 0, 0}, false)), LayerKind::Ldr);
    EXPECT_EQ(layerKind(layer("mine", {"Y"}, {0, 1, 1}, false)), LayerKind::Mask);
    EXPECT_EQ(layerKind(layer("mine", {"Y"}, {0, 0.5}, false)), LayerKind::Depth);
}

// HDR thumbnails are what the tonemap pass stores (post/tonemap.h), at exposure 1.
TEST(ReportImages, HdrDisplayIsThePipelinesTonemap) {
    const ImageLayer hdr = layer("hdr_color", {"R", "G", "B", "A"}, {0.25, 1.5, 3.0, 1.0, 0.0, 0.01, 100.0, 0.0}, true);
    const raster::Image<raster::Rgba8> shown = displayImage(hdr, LayerKind::Hdr, {});
    for (int p = 0; p < 2; ++p) {
        const raster::Rgba8 want = post::tonemapPixel(glm::vec3(hdr.values[4 * p], hdr.values[4 * p + 1], hdr.values[4 * p + 2]));
        EXPECT_EQ(shown.pixels[p].r, want.r) << p;
        EXPECT_EQ(shown.pixels[p].g, want.g) << p;
        EXPECT_EQ(shown.pixels[p].b, want.b) << p;
        EXPECT_EQ(shown.pixels[p].a, 255) << p;
    }
}

// Reference and test share one false-colour scale: the same depth gets the same colour in both.
TEST(ReportImages, DepthOfBothImagesSharesOneScale) {
    const ImageLayer a = layer("depth", {"Y"}, {0.2, 0.4}, false), b = layer("depth", {"Y"}, {0.4, 0.8}, false);
    const DisplayRange range = displayRange(a, &b);
    EXPECT_EQ(range.low, 0.2);
    EXPECT_EQ(range.high, 0.8);
    const auto sa = displayImage(a, LayerKind::Depth, range), sb = displayImage(b, LayerKind::Depth, range);
    EXPECT_EQ(sa.pixels[1].r, sb.pixels[0].r);
    EXPECT_EQ(sa.pixels[1].g, sb.pixels[0].g);
    EXPECT_EQ((std::array<int, 3>{sa.pixels[0].r, sa.pixels[0].g, sa.pixels[0].b}), (std::array<int, 3>{68, 1, 84}));    // near: the ramp's start
    EXPECT_EQ((std::array<int, 3>{sb.pixels[1].r, sb.pixels[1].g, sb.pixels[1].b}), (std::array<int, 3>{253, 231, 37}));  // far: its end
}

// The readout's values: HALF layers as their bits, LDR as codes, IDs as uint32, little endian.
TEST(ReportImages, ValuesKeepTheStoredBits) {
    EXPECT_EQ(layerValues(layer("hdr_color", {"R", "G"}, {1.0, -2.0}, true), LayerKind::Hdr).type, "f16");
    EXPECT_EQ(layerValues(layer("hdr_color", {"R", "G"}, {1.0, -2.0}, true), LayerKind::Hdr).base64, "ADwAwA==");  // 0x3c00, 0xc000
    const LayerValues ldr = layerValues(layer("final", {"R", "G"}, {128.0 / 255.0, 1.0}, true), LayerKind::Ldr);
    EXPECT_EQ(ldr.type, "u8");
    EXPECT_EQ(ldr.base64, "gP8=");  // 128, 255
    const LayerValues ids = layerValues(layer("triangle_id", {"Y"}, {4294967295.0}, false), LayerKind::Id);
    EXPECT_EQ(ids.type, "u32");
    EXPECT_EQ(ids.base64, "/////w==");
}

}  // namespace
}  // namespace ohref::ref
