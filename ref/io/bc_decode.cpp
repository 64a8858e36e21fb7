#include "ref/io/bc_decode.h"

#include "ref/io/error.h"
#include "ref/io/image_library.h"


#include <cstring>
#include <vector>

namespace ohref::ref {

namespace {

void putU32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// "DDS ", a DDS_HEADER (124 bytes) whose pixel format is the FourCC "DX10", then the
// DDS_HEADER_DXT10 (20 bytes): a 2D texture of one level and one array element.
constexpr std::size_t kDdsHeaderBytes = 4 + 124 + 20;

std::vector<std::uint8_t> bc7Dds(std::span<const std::uint8_t> blocks, std::uint32_t width, std::uint32_t height) {
    std::vector<std::uint8_t> dds(kDdsHeaderBytes + blocks.size(), 0);
    std::memcpy(dds.data(), "DDS ", 4);
    putU32(dds, 4, 124);                                 // dwSize
    putU32(dds, 8, 0x1 | 0x2 | 0x4 | 0x1000 | 0x80000);  // CAPS, HEIGHT, WIDTH, PIXELFORMAT, LINEARSIZE
    putU32(dds, 12, height);
    putU32(dds, 16, width);
    putU32(dds, 20, static_cast<std::uint32_t>(blocks.size()));  // dwPitchOrLinearSize
    putU32(dds, 28, 1);                                           // dwMipMapCount
    putU32(dds, 76, 32);                                          // ddspf.dwSize
    putU32(dds, 80, 0x4);                                         // ddspf.dwFlags: DDPF_FOURCC
    std::memcpy(dds.data() + 84, "DX10", 4);
    putU32(dds, 108, 0x1000);  // dwCaps: DDSCAPS_TEXTURE
    putU32(dds, 128, 98);      // DXGI_FORMAT_BC7_UNORM
    putU32(dds, 132, 3);       // D3D10_RESOURCE_DIMENSION_TEXTURE2D
    putU32(dds, 140, 1);       // arraySize
    std::memcpy(dds.data() + kDdsHeaderBytes, blocks.data(), blocks.size());
    return dds;
}

}  // namespace

std::uint64_t bcLevelBytes(std::uint64_t width, std::uint64_t height) {
    return ((width + 3) / 4) * ((height + 3) / 4) * kBcBlockBytes;
}

raster::Image<raster::Rgba8> decodeBc7(std::span<const std::uint8_t> blocks, int width, int height,
                                       const std::string& place) {
    OHREF_CHECK(width > 0 && height > 0 && blocks.size() == bcLevelBytes(width, height), "a level of whole 16-byte blocks");
    // Whole blocks: the DDS is the padded size, the texels past the level's edge are cropped below.
    const int paddedW = (width + 3) / 4 * 4, paddedH = (height + 3) / 4 * 4;
    std::vector<std::uint8_t> dds = bc7Dds(blocks, paddedW, paddedH);
    // OpenImageIO's DDS reader, in the image plugin (ref/io/image_library.h).
    std::vector<std::uint8_t> padded;
    if (const std::string error = imageLibrary().decodeDds(dds, paddedW, paddedH, padded); !error.empty())
        throw InputError(place + ": BC7: " + error);
    raster::Image<raster::Rgba8> out(width, height);
    for (int y = 0; y < height; ++y)
        std::memcpy(out.row(y).data(), padded.data() + static_cast<std::size_t>(y) * paddedW * 4,
                    sizeof(raster::Rgba8) * width);
    return out;
}

void decodeBc4Unorm(const std::uint8_t* b, float out[16]) {
    // The eight values the 3-bit indices select, in real arithmetic over the endpoints c0, c1
    // (bytes 0 and 1): c0 > c1 gives c0, c1 and six interpolants (7−k)/7·c0 + k/7·c1;
    // otherwise c0, c1, four interpolants over fifths, then 0 and 255. Each value is the
    // double (a·c0 + b·c1) / (d·255), rounded once to float (exact in double: small integers).
    const double c0 = b[0], c1 = b[1];
    float value[8];
    value[0] = static_cast<float>(c0 / 255.0);
    value[1] = static_cast<float>(c1 / 255.0);
    if (b[0] > b[1]) {
        for (int k = 1; k <= 6; ++k) value[k + 1] = static_cast<float>(((7 - k) * c0 + k * c1) / (7.0 * 255.0));
    } else {
        for (int k = 1; k <= 4; ++k) value[k + 1] = static_cast<float>(((5 - k) * c0 + k * c1) / (5.0 * 255.0));
        value[6] = 0.0f;
        value[7] = 1.0f;
    }
    std::uint64_t bits = 0;  // 48 bits of indices, little-endian, texel i at bits 3i..3i+2
    for (int i = 0; i < 6; ++i) bits |= static_cast<std::uint64_t>(b[2 + i]) << (8 * i);
    for (int i = 0; i < 16; ++i) out[i] = value[(bits >> (3 * i)) & 7];
}

raster::Image<raster::Rgba32f> decodeBc5(std::span<const std::uint8_t> blocks, int width, int height) {
    OHREF_CHECK(width > 0 && height > 0 && blocks.size() == bcLevelBytes(width, height), "a level of whole 16-byte blocks");
    raster::Image<raster::Rgba32f> out(width, height, raster::Rgba32f{0.0f, 0.0f, 0.0f, 1.0f});
    const int blocksX = (width + 3) / 4, blocksY = (height + 3) / 4;
    for (int by = 0; by < blocksY; ++by)
        for (int bx = 0; bx < blocksX; ++bx) {
            const std::uint8_t* block = blocks.data() + (static_cast<std::size_t>(by) * blocksX + bx) * kBcBlockBytes;
            float red[16], green[16];
            decodeBc4Unorm(block, red);
            decodeBc4Unorm(block + 8, green);
            for (int i = 0; i < 16; ++i) {
                const int x = bx * 4 + i % 4, y = by * 4 + i / 4;
                if (x >= width || y >= height) continue;
                raster::Rgba32f& t = out.row(y)[x];
                t.r = red[i];
                t.g = green[i];
            }
        }
    return out;
}

}  // namespace ohref::ref
