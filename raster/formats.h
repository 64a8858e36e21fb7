// raster/formats.h: the GPU storage formats the engine renders into, and how a store rounds.
//
// ALGORITHMS.md §7.7, §7.8 and §9.5: a store into RGBA16F/RGB16F rounds float32 to binary16
// toward zero and saturates finite overflow to ±65504 (D3D's conversion rules, the measured
// behaviour of render targets; INF and NaN are kept), unless the one switch kHalfRounding says
// NearestEven; a store into RGBA8 rounds round(clamp(x, 0, 1)·255); DEPTH_COMPONENT24 stores
// round(z·(2²⁴ − 1)) and reads back code/(2²⁴ − 1). Each format is a distinct type, so a buffer
// cannot be written with another format's rounding. Reads are exact (every half and every unorm
// code is a float32).
#pragma once

#include <Imath/half.h>

#include <cstdint>

namespace ohref::raster {

enum class HalfRounding { TowardZero, NearestEven };

// ALGORITHMS.md §9.5: the one place the fp16 store rounding is chosen.
inline constexpr HalfRounding kHalfRounding = HalfRounding::TowardZero;

// float32 → binary16 bits with the given rounding (NearestEven also overflows to ±INF, as IEEE does).
std::uint16_t floatToHalfBits(float value, HalfRounding rounding);
float halfBitsToFloat(std::uint16_t bits);

// A half as a render target stores it: rounded by kHalfRounding on store.
struct Half {
    std::uint16_t bits;  // trivial, as raster/image.h's pixel types; Half{} is 0
    static Half fromFloat(float v) { return Half{floatToHalfBits(v, kHalfRounding)}; }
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

// UNORM8 store: round(clamp(x, 0, 1)·255), NaN stores 0.
std::uint8_t toUnorm8(float value);
inline float fromUnorm8(std::uint8_t code) { return static_cast<float>(code) / 255.0f; }

// DEPTH_COMPONENT24: code = round(clamp(z, 0, 1)·(2²⁴ − 1)).
inline constexpr std::uint32_t kDepth24Max = (1u << 24) - 1u;
std::uint32_t toDepth24(float windowZ);
float fromDepth24(std::uint32_t code);

}  // namespace ohref::raster
