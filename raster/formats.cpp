#include "raster/formats.h"

#include <bit>
#include <cmath>

namespace ohref::raster {

std::uint8_t toUnorm8(float value) {
    if (!(value > 0.0f)) return 0;  // also NaN
    if (value >= 1.0f) return 255;
    return static_cast<std::uint8_t>(std::lround(value * 255.0f));
}

std::uint32_t toDepth24(float windowZ) {
    if (!(windowZ > 0.0f)) return 0;
    if (windowZ >= 1.0f) return kDepth24Max;
    // Double: z·(2²⁴ − 1) needs 24 bits of integer and the rounding bit below them.
    return static_cast<std::uint32_t>(std::llround(static_cast<double>(windowZ) * kDepth24Max));
}

namespace detail {
HalfStore activeHalfStore{};
bool halfStoreIsDefault = true;
}  // namespace detail

const HalfStore& halfStore() { return detail::activeHalfStore; }

void setHalfStore(const HalfStore& store) {
    detail::activeHalfStore = store;
    detail::halfStoreIsDefault = store == HalfStore{};
}

std::uint16_t floatToHalfBits(float value, const HalfStore& store) {
    const std::uint32_t f = std::bit_cast<std::uint32_t>(value);
    const std::uint16_t sign = static_cast<std::uint16_t>((f >> 16) & 0x8000u);
    const auto overflowed = [sign](HalfOverflow rule) -> std::uint16_t {
        switch (rule) {
            case HalfOverflow::Saturate: return sign | 0x7BFFu;
            case HalfOverflow::Infinity: return sign | 0x7C00u;
            case HalfOverflow::NaN: break;
        }
        return 0x7E00u;  // the canonical quiet NaN
    };
    const std::uint32_t absBits = f & 0x7FFFFFFFu;
    if (absBits > 0x7F800000u) return sign | 0x7E00u;                   // NaN stays NaN
    if (absBits == 0x7F800000u) return overflowed(store.infinity);     // ±INF
    // Round first, in the store's rounding; an overflow is a rounded result past ±65504 (toward
    // zero: a value ≥ 65536; to nearest even: a value ≥ 65520).
    const std::uint16_t rounded = store.rounding == HalfRounding::NearestEven
                                      ? Imath::half(value).bits()
                                      : floatToHalfBits(value, HalfRounding::TowardZero);
    const bool overflow = store.rounding == HalfRounding::NearestEven
                              ? (rounded & 0x7FFFu) == 0x7C00u
                              : std::bit_cast<float>(absBits) >= 65536.0f;
    if (overflow) return overflowed(store.overflow);
    if (store.flushSubnormals && (rounded & 0x7C00u) == 0) return sign;
    return rounded;
}

float fromDepth24(std::uint32_t code) { return static_cast<float>(static_cast<double>(code) / kDepth24Max); }

}  // namespace ohref::raster
