#include "ref/io/png_writer.h"

#include "raster/check.h"
#include "raster/parallel.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <string>

namespace ohref::ref {

namespace {

// Rows per deflate band: a constant, so the bytes never depend on the thread count.
constexpr int kRowsPerBand = 64;

void putBig32(std::vector<unsigned char>& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<unsigned char>(v >> shift));
}

void putChunk(std::vector<unsigned char>& out, const char type[4], const unsigned char* data, std::size_t size) {
    OHREF_CHECK(size <= 0x7fffffffu, "a PNG chunk under 2^31 bytes");
    putBig32(out, static_cast<std::uint32_t>(size));
    const std::size_t at = out.size();
    out.insert(out.end(), type, type + 4);
    if (size) out.insert(out.end(), data, data + size);
    const uLong crc = crc32(0L, out.data() + at, static_cast<uInt>(4 + size));
    putBig32(out, static_cast<std::uint32_t>(crc));
}

int paeth(int a, int b, int c) {
    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

// Filters `row` (with `prior` the row above, or null for row 0) into out[0] (the filter type)
// and out[1..]: the filter whose bytes, read as signed, have the smallest sum of magnitudes.
void filterRow(const std::uint8_t* row, const std::uint8_t* prior, std::size_t bytes, int bpp, unsigned char* out,
               std::vector<unsigned char>& scratch) {
    scratch.resize(5 * bytes);
    std::uint64_t best = ~std::uint64_t{0};
    int bestType = 0;
    for (int type = 0; type < 5; ++type) {
        unsigned char* f = scratch.data() + type * bytes;
        std::uint64_t sum = 0;
        for (std::size_t i = 0; i < bytes; ++i) {
            const int a = i >= static_cast<std::size_t>(bpp) ? row[i - bpp] : 0;
            const int b = prior ? prior[i] : 0;
            const int c = prior && i >= static_cast<std::size_t>(bpp) ? prior[i - bpp] : 0;
            const int predictor = type == 0 ? 0 : type == 1 ? a : type == 2 ? b : type == 3 ? (a + b) / 2 : paeth(a, b, c);
            const unsigned char v = static_cast<unsigned char>(row[i] - predictor);
            f[i] = v;
            sum += v < 128 ? v : 256 - v;
        }
        if (sum < best) best = sum, bestType = type;
    }
    out[0] = static_cast<unsigned char>(bestType);
    std::memcpy(out + 1, scratch.data() + bestType * bytes, bytes);
}

// Raw deflate of one band, byte-aligned at its end: a full flush, or the final block for the last.
std::vector<unsigned char> deflateBand(const unsigned char* data, std::size_t size, int level, bool last) {
    z_stream z{};
    OHREF_CHECK(deflateInit2(&z, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) == Z_OK, "zlib's deflate initialises");
    std::vector<unsigned char> out(deflateBound(&z, static_cast<uLong>(size)) + 64);
    z.next_in = const_cast<unsigned char*>(data);
    z.avail_in = static_cast<uInt>(size);
    const int flush = last ? Z_FINISH : Z_FULL_FLUSH;
    int status;
    do {
        if (z.total_out + 64 > out.size()) out.resize(out.size() * 2);
        z.next_out = out.data() + z.total_out;
        z.avail_out = static_cast<uInt>(out.size() - z.total_out);
        status = deflate(&z, flush);
        OHREF_CHECK(status == Z_OK || status == Z_STREAM_END || status == Z_BUF_ERROR, "zlib's deflate runs");
    } while (last ? status != Z_STREAM_END : (z.avail_in != 0 || z.avail_out == 0));
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

}  // namespace

std::vector<unsigned char> encodePng(const std::uint8_t* pixels, int width, int height, int channels, int zlibLevel) {
    OHREF_CHECK(width > 0 && height > 0 && (channels == 3 || channels == 4) && zlibLevel >= 0 && zlibLevel <= 9,
                "a non-empty RGB or RGBA image and a zlib level");
    const std::size_t rowBytes = static_cast<std::size_t>(width) * channels, lineBytes = rowBytes + 1;
    std::vector<unsigned char> filtered(lineBytes * height);
    const int bands = (height + kRowsPerBand - 1) / kRowsPerBand;
    std::vector<std::vector<unsigned char>> deflated(bands);
    parallelFor(
        tbb::blocked_range<int>(0, bands, 1),
        [&](const tbb::blocked_range<int>& range) {
            std::vector<unsigned char> scratch;
            for (int band = range.begin(); band != range.end(); ++band) {
                const int y0 = band * kRowsPerBand, y1 = std::min(height, y0 + kRowsPerBand);
                for (int y = y0; y < y1; ++y)
                    filterRow(pixels + rowBytes * y, y > 0 ? pixels + rowBytes * (y - 1) : nullptr, rowBytes, channels,
                              filtered.data() + lineBytes * y, scratch);
                deflated[band] = deflateBand(filtered.data() + lineBytes * y0, lineBytes * (y1 - y0), zlibLevel,
                                             band == bands - 1);
            }
        },
        tbb::simple_partitioner());

    // The zlib stream: its two-byte header (deflate, 32 KiB window, the level's class), the bands,
    // the Adler-32 of all the filtered bytes.
    std::vector<unsigned char> idat;
    const unsigned cmf = 0x78, flevel = zlibLevel < 2 ? 0 : zlibLevel < 6 ? 1 : zlibLevel == 6 ? 2 : 3;
    unsigned flg = flevel << 6;
    flg += 31 - (cmf * 256 + flg) % 31;
    idat.push_back(static_cast<unsigned char>(cmf));
    idat.push_back(static_cast<unsigned char>(flg));
    for (const std::vector<unsigned char>& band : deflated) idat.insert(idat.end(), band.begin(), band.end());
    uLong adler = adler32(0L, Z_NULL, 0);
    for (std::size_t at = 0; at < filtered.size();) {
        const std::size_t n = std::min<std::size_t>(filtered.size() - at, 1u << 30);
        adler = adler32(adler, filtered.data() + at, static_cast<uInt>(n));
        at += n;
    }
    putBig32(idat, static_cast<std::uint32_t>(adler));

    std::vector<unsigned char> png = {137, 80, 78, 71, 13, 10, 26, 10};
    std::vector<unsigned char> ihdr;
    putBig32(ihdr, static_cast<std::uint32_t>(width));
    putBig32(ihdr, static_cast<std::uint32_t>(height));
    ihdr.insert(ihdr.end(), {8, static_cast<unsigned char>(channels == 4 ? 6 : 2), 0, 0, 0});
    putChunk(png, "IHDR", ihdr.data(), ihdr.size());
    putChunk(png, "IDAT", idat.data(), idat.size());
    putChunk(png, "IEND", nullptr, 0);
    return png;
}

std::vector<unsigned char> encodePng(const raster::Image<raster::Rgba8>& image) {
    static_assert(sizeof(raster::Rgba8) == 4, "Rgba8 pixels are packed bytes");
    return encodePng(reinterpret_cast<const std::uint8_t*>(image.pixels.data()), image.width, image.height, 4,
                     kPngZlibLevel);
}

}  // namespace ohref::ref
