// ref/io/ktx2.h writeKtx2: the layout of the file and readKtx2 reading it back as written.
#include "ref/io/ktx2.h"

#include "ref/io/bc_decode.h"

#include <gtest/gtest.h>

#include <cstring>

namespace ohref::ref {
namespace {

std::uint32_t at32(const std::vector<std::uint8_t>& b, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}
std::uint64_t at64(const std::vector<std::uint8_t>& b, std::size_t at) {
    std::uint64_t v;
    std::memcpy(&v, b.data() + at, 8);
    return v;
}

// A full chain of W×H with each level's bytes set to its level number plus one.
std::vector<Ktx2Level> chain(int w, int h) {
    std::vector<Ktx2Level> levels;
    for (int l = 0;; ++l) {
        Ktx2Level level;
        level.width = std::max(1, w >> l);
        level.height = std::max(1, h >> l);
        level.blocks.assign(bcLevelBytes(level.width, level.height), static_cast<std::uint8_t>(l + 1));
        levels.push_back(level);
        if (level.width == 1 && level.height == 1) break;
    }
    return levels;
}

TEST(Ktx2Write, ReadsBackLevelForLevel) {
    const Ktx2Format formats[] = {Ktx2Format::Bc7Unorm, Ktx2Format::Bc7Srgb, Ktx2Format::Bc5Unorm};
    for (Ktx2Format f : formats) {
        const std::vector<Ktx2Level> levels = chain(20, 9);
        ASSERT_EQ(levels.size(), 5u);  // 20x9, 10x4, 5x2, 2x1, 1x1
        const std::vector<std::uint8_t> file = writeKtx2(f, levels);
        const Ktx2Texture t = readKtx2(file, "t.ktx2", Ktx2Limits{4096, 1u << 24});
        EXPECT_EQ(t.format, f);
        EXPECT_EQ(t.levelCountField, 5u);
        EXPECT_EQ(t.supercompression, 0u);
        ASSERT_EQ(t.levels.size(), 5u);
        for (std::size_t l = 0; l < 5; ++l) {
            EXPECT_EQ(t.levels[l].width, levels[l].width);
            EXPECT_EQ(t.levels[l].height, levels[l].height);
            EXPECT_EQ(t.levels[l].blocks, levels[l].blocks);
        }
    }
}

TEST(Ktx2Write, TheHeaderIndexAndDfdAreAsKtx2LaysThemOut) {
    const std::vector<std::uint8_t> b = writeKtx2(Ktx2Format::Bc5Unorm, chain(8, 8));  // 4 levels
    EXPECT_EQ(at32(b, 12), 141u);  // vkFormat
    EXPECT_EQ(at32(b, 16), 1u);    // typeSize
    EXPECT_EQ(at32(b, 20), 8u);
    EXPECT_EQ(at32(b, 24), 8u);
    EXPECT_EQ(at32(b, 40), 4u);   // levelCount
    EXPECT_EQ(at32(b, 44), 0u);   // no supercompression
    const std::size_t dfd = 80 + 4 * 24;
    EXPECT_EQ(at32(b, 48), dfd);
    EXPECT_EQ(at32(b, 52), 4u + 24 + 2 * 16);  // two samples: red and green
    EXPECT_EQ(b[dfd + 12], 132);               // KHR_DF_MODEL_BC5
    EXPECT_EQ(b[dfd + 14], 1);                 // linear
    // Smallest level first in the file, each at a multiple of 16, level 0 last and at the end.
    std::uint64_t previous = 0;
    for (int l = 3; l >= 0; --l) {
        const std::uint64_t offset = at64(b, 80 + 24 * l), length = at64(b, 80 + 24 * l + 8);
        EXPECT_EQ(offset % 16, 0u);
        EXPECT_GT(offset, previous);
        EXPECT_EQ(length, 16u * (l == 0 ? 4 : 1));
        previous = offset;
    }
    EXPECT_EQ(at64(b, 80) + 64, b.size());
}

}  // namespace
}  // namespace ohref::ref
