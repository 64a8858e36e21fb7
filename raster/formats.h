// raster/formats.h: the GPU storage formats the engine renders into, and how a store rounds.
//
// docs/algorithms.md §7.7, §7.8 and §9.5: a store into RGBA16F/RGB16F rounds float32 to binary16
// toward zero and saturates finite overflow to ±65504 (D3D's conversion rules, the measured
// behaviour of render targets; INF and NaN are kept), unless the active implementation profile
// says otherwise (HalfStore, docs/profiles.md); a store into RGBA8 rounds round(clamp(x, 0, 1)·255); DEPTH_COMPONENT24 stores
// round(z·(2²⁴ − 1)) and reads back code/(2²⁴ − 1). Each format is a distinct type, so a buffer
// cannot be written with another format's rounding. Reads are exact (every half and every unorm
// code is a float32).
#pragma once

#include <Imath/half.h>

#include <bit>
#include <cstdint>

namespace ohref::raster {

enum class HalfRounding { TowardZero, NearestEven };

// What a store does with a finite value beyond the largest half after rounding, and with ±INF:
// ±65504, ±INF, NaN, or (InfinityOrNaN, measured on SwiftShader) ±INF where the value rounds to
// exactly 2¹⁶ at half precision and NaN beyond.
enum class HalfOverflow { Saturate, Infinity, NaN, InfinityOrNaN };

// The rules of an RGBA16F/RGB16F store: GL leaves them to the implementation, so they are part of
// an implementation profile (raster/profile.h, docs/profiles.md). The default is the reference's
// (docs/algorithms.md §9.5): toward zero, finite overflow saturated to ±65504, ±INF kept,
// subnormals kept.
struct HalfStore {
    HalfRounding rounding = HalfRounding::TowardZero;
    HalfOverflow overflow = HalfOverflow::Saturate;  // finite values that round past ±65504
    HalfOverflow infinity = HalfOverflow::Infinity;  // ±INF itself
    bool flushSubnormals = false;                    // results below 2⁻¹⁴ stored as ±0
    friend bool operator==(const HalfStore&, const HalfStore&) = default;
};

// float32 → binary16 bits, rounded toward zero or to nearest even, with IEEE's overflow (toward
// zero: saturate to ±65504; nearest even: ±INF) and subnormals. NaN stays a quiet NaN.
// Inline: every fp16 render-target load and store of the post passes goes through these.
inline std::uint16_t floatToHalfBits(float value, HalfRounding rounding) {
    if (rounding == HalfRounding::NearestEven) return Imath::half(value).bits();  // Imath rounds to nearest even

    // Round toward zero, saturating finite values to ±65504 (0x7BFF).
    const std::uint32_t f = std::bit_cast<std::uint32_t>(value);
    const std::uint16_t sign = static_cast<std::uint16_t>((f >> 16) & 0x8000u);
    const std::uint32_t absBits = f & 0x7FFFFFFFu;
    if (absBits >= 0x7F800000u) return absBits == 0x7F800000u ? sign | 0x7C00u : sign | 0x7E00u;  // INF, NaN
    const float a = std::bit_cast<float>(absBits);
    if (a >= 65504.0f) return sign | 0x7BFFu;
    if (a < 6.103515625e-05f) {
        // Subnormal half: m·2⁻²⁴ with m = floor(a·2²⁴); the scaling by a power of two is exact.
        return sign | static_cast<std::uint16_t>(static_cast<std::uint32_t>(a * 16777216.0f));
    }
    // Normal half: rebias the exponent (127 → 15) and drop the 13 low mantissa bits.
    const std::uint32_t exponent = (absBits >> 23) - 127u + 15u;
    const std::uint32_t mantissa = (absBits >> 13) & 0x3FFu;
    return sign | static_cast<std::uint16_t>((exponent << 10) | mantissa);
}

// float32 → binary16 bits under a store's full rules.
std::uint16_t floatToHalfBits(float value, const HalfStore& store);

// The store rules of this process's render targets: the active implementation profile's, set
// once before any frame work starts (ref::applyProfile) and only read while frames render.
const HalfStore& halfStore();
void setHalfStore(const HalfStore& store);
namespace detail {
extern HalfStore activeHalfStore;
extern bool halfStoreIsDefault;
}  // namespace detail

inline float halfBitsToFloat(std::uint16_t bits) {
    Imath::half h;
    h.setBits(bits);
    return static_cast<float>(h);
}

// A half as a render target stores it: by the active store rules (halfStore()).
struct Half {
    std::uint16_t bits;  // trivial, as raster/image.h's pixel types; Half{} is 0
    static Half fromFloat(float v) {
        if (detail::halfStoreIsDefault) return Half{floatToHalfBits(v, HalfRounding::TowardZero)};
        return Half{floatToHalfBits(v, detail::activeHalfStore)};
    }
    float toFloat() const { return halfBitsToFloat(bits); }
    Imath::half imath() const {
        Imath::half h;
        h.setBits(bits);
        return h;
    }
    friend bool operator==(Half, Half) = default;
};

struct Rgba16f {
    Half r, g, b, a;
    friend bool operator==(const Rgba16f&, const Rgba16f&) = default;
};

struct Rgb16f {
    Half r, g, b;
    friend bool operator==(const Rgb16f&, const Rgb16f&) = default;
};

// UNORM8 store: the float product clamp(x, 0, 1)·255 rounded to nearest, ties up (the
// reference's) or to even (an implementation profile's, docs/profiles.md); NaN stores 0.
enum class Unorm8Rounding { NearestTiesUp, NearestTiesEven };
std::uint8_t toUnorm8(float value, Unorm8Rounding rounding);
// With the active rounding, process-wide like the fp16 store rules (set before any frame work).
std::uint8_t toUnorm8(float value);
Unorm8Rounding unorm8Rounding();
void setUnorm8Rounding(Unorm8Rounding rounding);
inline float fromUnorm8(std::uint8_t code) { return static_cast<float>(code) / 255.0f; }

// DEPTH_COMPONENT24: code = round(clamp(z, 0, 1)·(2²⁴ − 1)).
inline constexpr std::uint32_t kDepth24Max = (1u << 24) - 1u;
std::uint32_t toDepth24(float windowZ);
float fromDepth24(std::uint32_t code);

// What a DEPTH_COMPONENT24 attachment really holds: 24-bit codes (the reference's, GL's minimum)
// or float32 (measured on SwiftShader; an implementation profile's, docs/profiles.md). The depth
// and shadow buffers hold a depth code either way, ordered as the depth: the 24-bit code, or the
// bits of the float32 (for z in [0, 1] the bits order as the values). Process-wide, set before any
// frame work starts.
enum class DepthStorage { Unorm24, Float32 };
DepthStorage depthStorage();
void setDepthStorage(DepthStorage storage);
std::uint32_t toDepthCode(float windowZ);   // clamped to [0, 1]; NaN is 0
float fromDepthCode(std::uint32_t code);    // the depth the test and the shadow lookup compare
// The `depth`/`shadow_depth` layer's value of a code: the depth as a 24-bit buffer would hold it,
// code/(2²⁴ − 1), whatever the storage (a capture rounds a float32 buffer's depths the same way).
float depthLayerValue(std::uint32_t code);

}  // namespace ohref::raster
