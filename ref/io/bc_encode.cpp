#include "ref/io/bc_encode.h"

#include "raster/check.h"

#include <algorithm>
#include <cstdlib>

namespace ohref::ref {

namespace {

constexpr int kWeights4[16] = {0, 4, 9, 13, 17, 21, 26, 30, 34, 38, 43, 47, 51, 55, 60, 64};

// Appends `bits` low bits of `value` to a 128-bit block, LSB first.
class BitWriter {
  public:
    explicit BitWriter(std::uint8_t* out) : out_(out) {
        for (int i = 0; i < 16; ++i) out_[i] = 0;
    }
    void put(std::uint32_t value, int bits) {
        for (int i = 0; i < bits; ++i, ++at_)
            if ((value >> i) & 1u) out_[at_ / 8] |= static_cast<std::uint8_t>(1u << (at_ % 8));
    }
    int at() const { return at_; }

  private:
    std::uint8_t* out_;
    int at_ = 0;
};

// The 7-bit value v whose (v << 1 | p) is nearest `target` (the lower on a tie).
int quantise7(int target, int p) {
    int best = 0, bestErr = 1 << 30;
    for (int v = 0; v < 128; ++v) {
        const int err = std::abs(((v << 1) | p) - target);
        if (err < bestErr) best = v, bestErr = err;
    }
    return best;
}

struct Mode6 {
    int e[2][4];  // 7-bit endpoints, RGBA
    int p[2];
    int index[16];
    long long error = 0;
};

// Indices and total error for 8-bit endpoints e0, e1 (p-bits included).
void assignIndices(const raster::Rgba8 texels[16], const int e0[4], const int e1[4], Mode6& m) {
    int palette[16][4];
    for (int k = 0; k < 16; ++k)
        for (int c = 0; c < 4; ++c) palette[k][c] = ((64 - kWeights4[k]) * e0[c] + kWeights4[k] * e1[c] + 32) >> 6;
    m.error = 0;
    for (int i = 0; i < 16; ++i) {
        const int t[4] = {texels[i].r, texels[i].g, texels[i].b, texels[i].a};
        int best = 0;
        long long bestErr = -1;
        for (int k = 0; k < 16; ++k) {
            long long err = 0;
            for (int c = 0; c < 4; ++c) err += static_cast<long long>(palette[k][c] - t[c]) * (palette[k][c] - t[c]);
            if (bestErr < 0 || err < bestErr) best = k, bestErr = err;
        }
        m.index[i] = best;
        m.error += bestErr;
    }
}

}  // namespace

void encodeBc7Block(const raster::Rgba8 texels[16], std::uint8_t out[16]) {
    int lo[4] = {255, 255, 255, 255}, hi[4] = {0, 0, 0, 0};
    for (int i = 0; i < 16; ++i) {
        const int t[4] = {texels[i].r, texels[i].g, texels[i].b, texels[i].a};
        for (int c = 0; c < 4; ++c) lo[c] = std::min(lo[c], t[c]), hi[c] = std::max(hi[c], t[c]);
    }
    Mode6 best;
    bool have = false;
    for (int diagonal = 0; diagonal < 8; ++diagonal) {
        int a[4] = {lo[0], lo[1], lo[2], lo[3]}, b[4] = {hi[0], hi[1], hi[2], hi[3]};
        if (diagonal & 1) std::swap(a[1], b[1]);
        if (diagonal & 2) std::swap(a[2], b[2]);
        if (diagonal & 4) std::swap(a[3], b[3]);
        for (int pbits = 0; pbits < 4; ++pbits) {
            Mode6 m;
            m.p[0] = pbits & 1;
            m.p[1] = pbits >> 1;
            int e0[4], e1[4];
            for (int c = 0; c < 4; ++c) {
                m.e[0][c] = quantise7(a[c], m.p[0]);
                m.e[1][c] = quantise7(b[c], m.p[1]);
                e0[c] = (m.e[0][c] << 1) | m.p[0];
                e1[c] = (m.e[1][c] << 1) | m.p[1];
            }
            assignIndices(texels, e0, e1, m);
            if (!have || m.error < best.error) best = m, have = true;
        }
    }
    if (best.index[0] >= 8) {  // the anchor's top bit is implicit 0: swap the endpoints
        for (int c = 0; c < 4; ++c) std::swap(best.e[0][c], best.e[1][c]);
        std::swap(best.p[0], best.p[1]);
        for (int& i : best.index) i = 15 - i;
    }
    BitWriter w(out);
    w.put(1u << 6, 7);  // mode 6
    for (int c = 0; c < 4; ++c) {
        w.put(static_cast<std::uint32_t>(best.e[0][c]), 7);
        w.put(static_cast<std::uint32_t>(best.e[1][c]), 7);
    }
    w.put(static_cast<std::uint32_t>(best.p[0]), 1);
    w.put(static_cast<std::uint32_t>(best.p[1]), 1);
    w.put(static_cast<std::uint32_t>(best.index[0]), 3);
    for (int i = 1; i < 16; ++i) w.put(static_cast<std::uint32_t>(best.index[i]), 4);
    OHREF_CHECK(w.at() == 128, "a BC7 mode-6 block is 128 bits");
}

void encodeBc4Block(const std::uint8_t values[16], std::uint8_t out[8]) {
    int lo = 255, hi = 0;
    for (int i = 0; i < 16; ++i) lo = std::min<int>(lo, values[i]), hi = std::max<int>(hi, values[i]);
    // Index k's value times 7: 0 → 7·c0, 1 → 7·c1, 2..7 → (8 − k)·c0 + (k − 1)·c1 (c0 > c1). With
    // c0 = c1 the 6-value mode applies, but every index that is used (0) decodes to c0 too.
    const int c0 = hi, c1 = lo;
    int value7[8];
    value7[0] = 7 * c0;
    value7[1] = 7 * c1;
    for (int k = 2; k < 8; ++k) value7[k] = (8 - k) * c0 + (k - 1) * c1;
    std::uint64_t bits = 0;
    for (int i = 0; i < 16; ++i) {
        int best = 0, bestErr = 1 << 30;
        if (c0 != c1)
            for (int k = 0; k < 8; ++k) {
                const int err = std::abs(value7[k] - 7 * values[i]);
                if (err < bestErr) best = k, bestErr = err;
            }
        bits |= static_cast<std::uint64_t>(best) << (3 * i);
    }
    out[0] = static_cast<std::uint8_t>(c0);
    out[1] = static_cast<std::uint8_t>(c1);
    for (int i = 0; i < 6; ++i) out[2 + i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

namespace {

// The 16 texels of block (bx, by), the last column / row repeated past the edge.
void gatherBlock(const raster::Image<raster::Rgba8>& image, int bx, int by, raster::Rgba8 texels[16]) {
    for (int i = 0; i < 16; ++i) {
        const int x = std::min(bx * 4 + i % 4, image.width - 1), y = std::min(by * 4 + i / 4, image.height - 1);
        texels[i] = image.row(y)[x];
    }
}

template <class EncodeBlock>
std::vector<std::uint8_t> encodeLevel(const raster::Image<raster::Rgba8>& image, EncodeBlock encode) {
    OHREF_CHECK(image.width > 0 && image.height > 0, "a non-empty level");
    const int blocksX = (image.width + 3) / 4, blocksY = (image.height + 3) / 4;
    std::vector<std::uint8_t> out(static_cast<std::size_t>(blocksX) * blocksY * 16);
    raster::Rgba8 texels[16];
    for (int by = 0; by < blocksY; ++by)
        for (int bx = 0; bx < blocksX; ++bx) {
            gatherBlock(image, bx, by, texels);
            encode(texels, out.data() + (static_cast<std::size_t>(by) * blocksX + bx) * 16);
        }
    return out;
}

}  // namespace

std::vector<std::uint8_t> encodeBc7(const raster::Image<raster::Rgba8>& image) {
    return encodeLevel(image, [](const raster::Rgba8 texels[16], std::uint8_t* out) { encodeBc7Block(texels, out); });
}

std::vector<std::uint8_t> encodeBc5(const raster::Image<raster::Rgba8>& image) {
    return encodeLevel(image, [](const raster::Rgba8 texels[16], std::uint8_t* out) {
        std::uint8_t red[16], green[16];
        for (int i = 0; i < 16; ++i) red[i] = texels[i].r, green[i] = texels[i].g;
        encodeBc4Block(red, out);
        encodeBc4Block(green, out + 8);
    });
}

}  // namespace ohref::ref
