#include "raster/formats.h"
#include "raster/rounding.h"

#include <bit>
#include <cmath>

namespace ohref::raster {

namespace {
Unorm8Rounding activeUnorm8Rounding = Unorm8Rounding::NearestTiesUp;
}  // namespace

std::uint8_t toUnorm8(float value, Unorm8Rounding rounding) {
    if (!(value > 0.0f)) return 0;  // also NaN
    if (value >= 1.0f) return 255;
    if (rounding == Unorm8Rounding::NearestTiesEven) return static_cast<std::uint8_t>(std::nearbyint(value * 255.0f));
    return static_cast<std::uint8_t>(std::lround(value * 255.0f));
}

std::uint8_t toUnorm8(float value) { return toUnorm8(value, activeUnorm8Rounding); }
Unorm8Rounding unorm8Rounding() { return activeUnorm8Rounding; }
void setUnorm8Rounding(Unorm8Rounding rounding) { activeUnorm8Rounding = rounding; }

std::uint32_t toDepth24(float windowZ) {
    if (!(windowZ > 0.0f)) return 0;
    if (windowZ >= 1.0f) return kDepth24Max;
    // Double: z·(2²⁴ − 1) needs 24 bits of integer and the rounding bit below them.
    return static_cast<std::uint32_t>(roundHalfAway(static_cast<double>(windowZ) * kDepth24Max));
}

namespace {
DepthStorage activeDepthStorage = DepthStorage::Unorm24;
}  // namespace

DepthStorage depthStorage() { return activeDepthStorage; }
void setDepthStorage(DepthStorage storage) { activeDepthStorage = storage; }

std::uint32_t toDepthCode(float windowZ) {
    if (activeDepthStorage == DepthStorage::Unorm24) return toDepth24(windowZ);
    if (!(windowZ > 0.0f)) return 0;
    return std::bit_cast<std::uint32_t>(windowZ >= 1.0f ? 1.0f : windowZ);
}

float fromDepthCode(std::uint32_t code) {
    return activeDepthStorage == DepthStorage::Unorm24 ? fromDepth24(code) : std::bit_cast<float>(code);
}

float depthLayerValue(std::uint32_t code) {
    return activeDepthStorage == DepthStorage::Unorm24 ? fromDepth24(code) : fromDepth24(toDepth24(std::bit_cast<float>(code)));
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
    const auto overflowed = [sign, value, &store](HalfOverflow rule) -> std::uint16_t {
        switch (rule) {
            case HalfOverflow::Saturate: return sign | 0x7BFFu;
            case HalfOverflow::Infinity: return sign | 0x7C00u;
            case HalfOverflow::InfinityOrNaN: {
                if (std::isinf(value)) break;
                // The value rounded to 11 significant bits (in double: exact), in the store's rounding.
                int exponent = 0;
                std::frexp(static_cast<double>(value), &exponent);
                const double ulp = std::ldexp(1.0, exponent - 11);
                const double q = std::fabs(static_cast<double>(value)) / ulp;
                const double rounded = (store.rounding == HalfRounding::NearestEven ? std::nearbyint(q) : std::trunc(q)) * ulp;
                if (rounded == 65536.0) return sign | 0x7C00u;
                break;
            }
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
