// ref/io/sha256.h: SHA-256 (FIPS 180-4) through OpenSSL's libcrypto (the EVP digest interface).
//
// Used by the golden set (ref/verify/golden.h) to name a buffer's pixel bytes by a digest, and by
// the IBL cache (ref/frame/ibl_cache.h) for its content keys. Incremental: update() any number of
// times, then finish() once. Tested with the FIPS 180-2 appendix vectors.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

struct evp_md_ctx_st;  // OpenSSL's EVP_MD_CTX

namespace ohref::ref {

class Sha256 {
  public:
    using Digest = std::array<std::uint8_t, 32>;

    Sha256();
    void update(std::span<const std::byte> bytes);
    void update(std::string_view text) { update(std::as_bytes(std::span<const char>(text.data(), text.size()))); }
    // The digest of everything given to update(). Call once.
    Digest finish();

  private:
    struct ContextDeleter {
        void operator()(evp_md_ctx_st* context) const;
    };
    std::unique_ptr<evp_md_ctx_st, ContextDeleter> context_;
};

// 64 lowercase hex digits.
std::string toHex(const Sha256::Digest& digest);
std::string sha256Hex(std::span<const std::byte> bytes);
std::string sha256Hex(std::string_view text);

}  // namespace ohref::ref
