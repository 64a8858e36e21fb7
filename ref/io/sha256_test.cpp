#include "ref/io/sha256.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace ohref::ref {
namespace {

// FIPS 180-2 Appendix B.1: the one-block message "abc".
TEST(Sha256, FipsOneBlockAbc) {
    EXPECT_EQ(sha256Hex(std::string_view("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

// FIPS 180-2 Appendix B.2: the 448-bit message, whose padding needs a second block.
TEST(Sha256, FipsTwoBlock448Bits) {
    EXPECT_EQ(sha256Hex(std::string_view("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

// FIPS 180-2 Appendix B.3: one million 'a', fed in uneven pieces so every buffering path runs.
TEST(Sha256, FipsMillionA) {
    const std::string chunk(997, 'a');
    Sha256 h;
    std::size_t left = 1000000;
    for (std::size_t piece = 1; left > 0; piece = piece % 997 + 13) {
        const std::size_t n = std::min({piece, left, chunk.size()});
        h.update(std::string_view(chunk.data(), n));
        left -= n;
    }
    EXPECT_EQ(toHex(h.finish()), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// The empty message (FIPS 180-4 padding of a zero-length input: one block).
TEST(Sha256, EmptyMessage) {
    EXPECT_EQ(sha256Hex(std::string_view("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

// Messages of 55, 56 and 64 bytes straddle the padding boundary; compared with known digests.
TEST(Sha256, PaddingBoundaries) {
    EXPECT_EQ(sha256Hex(std::string(55, 'a')), "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
    EXPECT_EQ(sha256Hex(std::string(56, 'a')), "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
    EXPECT_EQ(sha256Hex(std::string(64, 'a')), "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

}  // namespace
}  // namespace ohref::ref
