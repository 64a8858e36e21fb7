// tests/support/ktx2_writer.h: small KTX2 files made in a test (test-only, header-only).
//
// Writes the identifier, the header, the level index, a basic DFD of one sample and the
// levels' bytes as given (already Zstandard-compressed when `scheme` is 2), level 0 last in
// the file as KTX2 lays them out. Every field can be set wrong on purpose.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

namespace ohref::ref::testutil {

struct Ktx2Spec {
    std::uint32_t vkFormat = 146;  // BC7_SRGB_BLOCK
    std::uint32_t width = 4, height = 4, depth = 0, layers = 0, faces = 1;
    std::uint32_t levelCount = 1;  // the header's field; the index has max(1, levelCount) entries
    std::uint32_t scheme = 0;
    std::uint8_t model = 134, transfer = 2;  // KHR_DF_MODEL_BC7, sRGB
    std::uint8_t bytesPlane0 = 16;
    std::vector<std::vector<std::uint8_t>> levels;  // stored bytes, level 0 first
    std::vector<std::uint64_t> uncompressed;        // per level; empty: each level's stored size
};

inline void ktx2Put32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
    std::memcpy(b.data() + at, &v, 4);
}
inline void ktx2Put64(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) {
    std::memcpy(b.data() + at, &v, 8);
}

inline std::vector<std::uint8_t> writeKtx2(const Ktx2Spec& s) {
    static const std::uint8_t kId[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
    const std::size_t entries = s.levelCount == 0 ? 1 : s.levelCount;
    const std::size_t dfdAt = 80 + 24 * entries, dfdBytes = 44;
    std::vector<std::uint8_t> b(dfdAt + dfdBytes, 0);
    std::memcpy(b.data(), kId, 12);
    const std::uint32_t header[9] = {s.vkFormat, 1, s.width, s.height, s.depth, s.layers, s.faces, s.levelCount, s.scheme};
    for (int i = 0; i < 9; ++i) ktx2Put32(b, 12 + 4 * i, header[i]);
    ktx2Put32(b, 48, static_cast<std::uint32_t>(dfdAt));
    ktx2Put32(b, 52, static_cast<std::uint32_t>(dfdBytes));
    // DFD: total size, vendor 0 / type 0, version 2 / block size 40, model, primaries BT.709,
    // transfer, flags, texel block 4×4 (stored as 3, 3), bytesPlane0, one sample.
    ktx2Put32(b, dfdAt, static_cast<std::uint32_t>(dfdBytes));
    ktx2Put32(b, dfdAt + 4, 0);
    ktx2Put32(b, dfdAt + 8, 2u | (40u << 16));
    b[dfdAt + 12] = s.model;
    b[dfdAt + 13] = 1;
    b[dfdAt + 14] = s.transfer;
    b[dfdAt + 16] = 3;
    b[dfdAt + 17] = 3;
    b[dfdAt + 20] = s.bytesPlane0;
    ktx2Put32(b, dfdAt + 28, 127u << 16);  // sample 0: 128 bits from bit 0
    for (std::size_t l = s.levels.size(); l-- > 0;) {
        while (b.size() % 16 != 0) b.push_back(0);
        const std::size_t at = b.size();
        b.insert(b.end(), s.levels[l].begin(), s.levels[l].end());
        if (l < entries) {
            ktx2Put64(b, 80 + 24 * l, at);
            ktx2Put64(b, 80 + 24 * l + 8, s.levels[l].size());
            ktx2Put64(b, 80 + 24 * l + 16, l < s.uncompressed.size() ? s.uncompressed[l] : s.levels[l].size());
        }
    }
    return b;
}

// Deterministic BC7 blocks: each a valid block (byte 0 non-zero picks one of the eight modes).
inline std::vector<std::uint8_t> someBc7Blocks(std::size_t blocks, std::uint32_t seed) {
    std::vector<std::uint8_t> out(blocks * 16);
    std::uint32_t x = seed * 2654435761u + 12345u;
    for (std::size_t i = 0; i < out.size(); ++i) {
        x ^= x << 13, x ^= x >> 17, x ^= x << 5;
        out[i] = static_cast<std::uint8_t>(x >> 8);
        if (i % 16 == 0) out[i] |= static_cast<std::uint8_t>(1u << (x % 8));
    }
    return out;
}

}  // namespace ohref::ref::testutil
