// ref/io/sha256.h: SHA-256, FIPS 180-4 §6.2, written from the standard.
//
// Used by the golden set (ref/verify/golden.h) to name a buffer's pixel bytes by a digest. Incremental:
// update() any number of times, then finish() once. Not constant-time and not meant for secrets;
// it only has to give the standard's digests (tested with the FIPS 180-2 appendix vectors).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace ohref::ref {

class Sha256 {
  public:
    using Digest = std::array<std::uint8_t, 32>;

    Sha256();
    void update(std::span<const std::byte> bytes);
    void update(std::string_view text) { update(std::as_bytes(std::span<const char>(text.data(), text.size()))); }
    // Pads (§5.1.1), processes the last block(s) and returns H(N) (§6.2.2 step 4). Call once.
    Digest finish();

  private:
    void compress(const std::uint8_t* block);
    std::array<std::uint32_t, 8> h_;
    std::array<std::uint8_t, 64> block_{};
    std::size_t blockFill_ = 0;
    std::uint64_t totalBytes_ = 0;
};

// 64 lowercase hex digits.
std::string toHex(const Sha256::Digest& digest);
std::string sha256Hex(std::span<const std::byte> bytes);
std::string sha256Hex(std::string_view text);

}  // namespace ohref::ref
