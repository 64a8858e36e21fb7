#include "ref/io/sha256.h"

#include "raster/check.h"

#include <openssl/evp.h>

namespace ohref::ref {

void Sha256::ContextDeleter::operator()(evp_md_ctx_st* context) const { EVP_MD_CTX_free(context); }

Sha256::Sha256() : context_(EVP_MD_CTX_new()) {
    OHREF_CHECK(context_ != nullptr, "sha256: OpenSSL allocates a digest context");
    const int started = EVP_DigestInit_ex(context_.get(), EVP_sha256(), nullptr);
    OHREF_CHECK(started == 1, "sha256: OpenSSL starts a SHA-256 digest");
}

void Sha256::update(std::span<const std::byte> bytes) {
    const int digested = EVP_DigestUpdate(context_.get(), bytes.data(), bytes.size());
    OHREF_CHECK(digested == 1, "sha256: OpenSSL digests the bytes");
}

Sha256::Digest Sha256::finish() {
    Digest out;
    unsigned int size = 0;
    const int finished = EVP_DigestFinal_ex(context_.get(), out.data(), &size);
    OHREF_CHECK(finished == 1 && size == out.size(), "sha256: OpenSSL gives a 32-byte digest");
    return out;
}

std::string toHex(const Sha256::Digest& digest) {
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string s;
    for (std::uint8_t v : digest) s += kDigits[v >> 4], s += kDigits[v & 15];
    return s;
}

std::string sha256Hex(std::span<const std::byte> bytes) {
    Sha256 h;
    h.update(bytes);
    return toHex(h.finish());
}

std::string sha256Hex(std::string_view text) {
    Sha256 h;
    h.update(text);
    return toHex(h.finish());
}

}  // namespace ohref::ref
