// post/simd_targets_test.cpp: the post passes' vector forms give the scalar reference's bits on
// every Highway target this build compiled (raster/simd_targets.h), forced one at a time with
// hwy::SetSupportedTargetsForTest, the one-lane scalar fallback included (HWY_BASELINE_SCALAR), and for every fp16
// store rule (raster::HalfStore).
#include "raster/simd_targets.h"  // before Highway: the same target list as the passes

#include "post/bloom.h"
#include "post/dof.h"
#include "post/fxaa.h"
#include "post/half_simd.h"
#include "post/sss.h"
#include "post/unorm8_simd.h"

#include <gtest/gtest.h>
#include <hwy/highway.h>
#include <hwy/targets.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace ohref::post {
namespace {

using raster::HalfOverflow;
using raster::HalfRounding;
using raster::HalfStore;
using raster::Image;
using raster::Rgb16f;
using raster::Rgba16f;

// Runs fn(targetName) once per compiled target the CPU supports, with that target forced.
template <class Fn>
void forEachTarget(const Fn& fn) {
    const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
    // the one-lane scalar fallback and at least one x86 target (SSE4, AVX2, AVX-512)
    ASSERT_GE(targets.size(), 2u);
    ASSERT_EQ(targets.back(), HWY_BASELINE_SCALAR);
    for (std::int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        fn(std::string(hwy::TargetName(target)));
    }
    hwy::SetSupportedTargetsForTest(0);
}

// Every store rule a profile can choose, the default first.
std::vector<HalfStore> allHalfStores() {
    std::vector<HalfStore> stores;
    for (HalfRounding rounding : {HalfRounding::TowardZero, HalfRounding::NearestEven})
        for (HalfOverflow overflow : {HalfOverflow::Saturate, HalfOverflow::Infinity, HalfOverflow::NaN})
            for (HalfOverflow infinity : {HalfOverflow::Infinity, HalfOverflow::Saturate, HalfOverflow::NaN})
                for (bool flush : {false, true}) stores.push_back({rounding, overflow, infinity, flush});
    return stores;
}

// Sets a store rule for the scope, then the default again.
struct ScopedHalfStore {
    explicit ScopedHalfStore(const HalfStore& s) { raster::setHalfStore(s); }
    ~ScopedHalfStore() { raster::setHalfStore(HalfStore{}); }
};

// A fixed integer hash (splitmix32), so the inputs are the same on every machine.
std::uint32_t hash(std::uint32_t x) {
    x += 0x9E3779B9u;
    x = (x ^ (x >> 16)) * 0x85EBCA6Bu;
    x = (x ^ (x >> 13)) * 0xC2B2AE35u;
    return x ^ (x >> 16);
}

float unit(std::uint32_t key) { return static_cast<float>(hash(key) >> 8) * (1.0f / 16777216.0f); }

// Floats that probe every branch of a store: each half's value and its float neighbours, the
// boundaries (2⁻¹⁴, 65504, 65520, 65536, INF, NaN), both signs, and hashed bit patterns.
std::vector<float> storeProbes() {
    std::vector<float> v;
    for (std::uint32_t h = 0; h < 0x10000u; ++h) {
        const std::uint32_t f = std::bit_cast<std::uint32_t>(raster::halfBitsToFloat(static_cast<std::uint16_t>(h)));
        for (std::uint32_t d : {0u, 1u, 0xFFFu, 0x1000u, 0x1001u}) {
            v.push_back(std::bit_cast<float>(f + d));
            v.push_back(std::bit_cast<float>(f - d));
        }
    }
    for (float f : {6.103515625e-05f, 65504.0f, 65519.99f, 65520.0f, 65535.99f, 65536.0f, 1e30f, 1e-30f, 1e-45f})
        for (float s : {1.0f, -1.0f}) v.push_back(s * f);
    for (std::uint32_t i = 0; i < 200000; ++i) v.push_back(std::bit_cast<float>(hash(i)));
    v.resize(v.size() / 64 * 64 + 13);  // a tail shorter than a vector
    return v;
}

// raster/formats.h: a vector store is raster::Half::fromFloat, lane for lane, on every target
// and for every store rule (the default's vector path, every other rule's scalar fallback).
TEST(SimdTargets, HalfStoreMatchesScalarForEveryRuleAndTarget) {
    const std::vector<float> values = storeProbes();
    for (const HalfStore& store : allHalfStores()) {
        const ScopedHalfStore scoped(store);
        std::vector<std::uint16_t> expected(values.size());
        for (std::size_t i = 0; i < values.size(); ++i) expected[i] = raster::Half::fromFloat(values[i]).bits;
        forEachTarget([&](const std::string& target) {
            std::vector<std::uint16_t> got(values.size(), 0x1234u);
            storeHalfRow(values.data(), got.data(), values.size());
            for (std::size_t i = 0; i < values.size(); ++i)
                ASSERT_EQ(got[i], expected[i]) << target << ": value " << values[i] << " (bits 0x" << std::hex
                                               << std::bit_cast<std::uint32_t>(values[i]) << "), rounding "
                                               << static_cast<int>(store.rounding) << ", overflow "
                                               << static_cast<int>(store.overflow) << ", infinity "
                                               << static_cast<int>(store.infinity) << ", flush " << store.flushSubnormals;
        });
    }
}

// A load is exact: every one of the 65536 halves reads back as raster::Half::toFloat's bits
// (NaN payloads included), on every target.
TEST(SimdTargets, HalfLoadIsExactForEveryHalfAndTarget) {
    std::vector<std::uint16_t> halves(0x10000u + 7);
    for (std::size_t i = 0; i < halves.size(); ++i) halves[i] = static_cast<std::uint16_t>(i);
    forEachTarget([&](const std::string& target) {
        std::vector<float> got(halves.size());
        loadHalfRow(halves.data(), got.data(), halves.size());
        for (std::size_t i = 0; i < halves.size(); ++i)
            ASSERT_EQ(std::bit_cast<std::uint32_t>(got[i]), std::bit_cast<std::uint32_t>(raster::halfBitsToFloat(halves[i])))
                << target << ": half 0x" << std::hex << halves[i];
    });
}

// The SSS inputs of a small frame-like image: skin blobs with smooth depth and colour, holes
// and edges, and odd sizes (a row is not a whole number of vectors).
struct SssInputs {
    Image<Rgb16f> colour;
    Image<std::uint8_t> skin;
    Image<float> depth;
};

SssInputs sssInputs(int w, int h) {
    SssInputs in{Image<Rgb16f>(w, h), Image<std::uint8_t>(w, h), Image<float>(w, h)};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint32_t key = static_cast<std::uint32_t>(y * w + x) * 4u;
            const float dx = (x - 0.45f * w) / w, dy = (y - 0.5f * h) / h;
            const bool blob = dx * dx + dy * dy < 0.09f;
            const bool skin = blob ? unit(key) > 0.05f : unit(key) > 0.97f;
            in.skin(x, y) = skin ? 1 : 0;
            in.depth(x, y) = skin ? 0.4f + 0.3f * (dx * dx) + 0.002f * unit(key + 1) : (unit(key + 2) > 0.5f ? 0.0f : 7.0f);
            const float base = skin ? 0.6f : 0.0f;
            in.colour(x, y) = {raster::Half::fromFloat(base + 0.3f * unit(key + 1)),
                               raster::Half::fromFloat(base * 0.5f + 0.2f * unit(key + 2)),
                               raster::Half::fromFloat(base * 0.4f + 0.1f * unit(key + 3))};
        }
    return in;
}

template <class T>
void expectSameImage(const Image<T>& got, const Image<T>& expected, const std::string& what) {
    ASSERT_EQ(got.width, expected.width);
    ASSERT_EQ(got.height, expected.height);
    for (int y = 0; y < got.height; ++y)
        for (int x = 0; x < got.width; ++x)
            ASSERT_EQ(std::memcmp(&got(x, y), &expected(x, y), sizeof(T)), 0) << what << ": pixel (" << x << ", " << y << ")";
}

// post/sss_simd.h: both directions of the SSS blur, with and without follow-surface, at 25 and
// 17 taps, under the default and a nearest-even store: the reference's bits on every target.
TEST(SimdTargets, SssBlurPassMatchesReferenceOnEveryTarget) {
    const SssInputs in = sssInputs(83, 47);
    for (const HalfStore& store : {HalfStore{}, HalfStore{HalfRounding::NearestEven, HalfOverflow::Infinity}}) {
        const ScopedHalfStore scoped(store);
        for (int taps : {25, 17})
            for (bool follow : {true, false})
                for (SssDirection direction : {SssDirection::Horizontal, SssDirection::Vertical}) {
                    SssParams params;
                    params.taps = taps;
                    params.followSurface = follow;
                    params.widthMetres = 0.05f;  // a wide step: taps reach past the image's edges
                    Image<Rgb16f> expected(in.colour.width, in.colour.height);
                    sssBlurPassReference(params, direction, in.colour.view(), in.skin.view(), in.depth.view(), expected.view());
                    forEachTarget([&](const std::string& target) {
                        Image<Rgb16f> got(in.colour.width, in.colour.height);
                        SssPlanes planes;
                        sssBlurPass(params, direction, in.colour.view(), in.skin.view(), in.depth.view(), planes, got.view());
                        expectSameImage(got, expected,
                                        target + (direction == SssDirection::Vertical ? " vertical" : " horizontal") +
                                            ", taps " + std::to_string(taps) + (follow ? ", follow" : "") +
                                            (store == HalfStore{} ? "" : ", nearest-even store"));
                    });
                }
    }
}


// post/dof_simd.h: the DoF gather on an image with a character blob (copied), background with
// depths in and out of focus, clear pixels (depth 0 and INF) and −0 colours: the reference's
// bits on every target, under the default and a nearest-even store.
TEST(SimdTargets, DofMatchesReferenceOnEveryTarget) {
    const int w = 77, h = 41;
    Image<Rgba16f> hdr(w, h);
    Image<std::uint8_t> background(w, h);
    Image<float> depth(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint32_t key = static_cast<std::uint32_t>(y * w + x) * 8u + 1u;
            const float dx = (x - 0.5f * w) / w, dy = (y - 0.5f * h) / h;
            background(x, y) = dx * dx + dy * dy < 0.05f ? 0 : 1;
            const float u = unit(key);
            depth(x, y) = u < 0.1f ? 0.0f : u < 0.15f ? std::bit_cast<float>(0x7F800000u) : 0.5f + 6.0f * unit(key + 1);
            const float sign = unit(key + 2) < 0.1f ? -0.0f : 1.0f;
            hdr(x, y) = {raster::Half::fromFloat(sign * 4.0f * unit(key + 3)), raster::Half::fromFloat(sign * unit(key + 4)),
                         raster::Half::fromFloat(0.3f * unit(key + 5)), raster::Half::fromFloat(1.0f)};
        }
    DofParams params;
    params.maxBlur = 9.5f;  // taps reach past the image's edges
    for (const HalfStore& store : {HalfStore{}, HalfStore{HalfRounding::NearestEven, HalfOverflow::Infinity}}) {
        const ScopedHalfStore scoped(store);
        Image<Rgba16f> expected(w, h);
        dofReference(params, 8.0f, std::as_const(hdr).view(), std::as_const(background).view(), std::as_const(depth).view(), expected.view());
        DofScratch scratch;  // reused by every target, as the frame reuses it (stale planes)
        forEachTarget([&](const std::string& target) {
            Image<Rgba16f> got(w, h);
            dof(params, 8.0f, std::as_const(hdr).view(), std::as_const(background).view(), std::as_const(depth).view(),
                scratch, got.view());
            expectSameImage(got, expected, target + (store == HalfStore{} ? "" : ", nearest-even store"));
        });
    }
}

// Sets a unorm8 ties rule for the scope, then the default again.
struct ScopedUnorm8Rounding {
    explicit ScopedUnorm8Rounding(raster::Unorm8Rounding r) { raster::setUnorm8Rounding(r); }
    ~ScopedUnorm8Rounding() { raster::setUnorm8Rounding(raster::Unorm8Rounding::NearestTiesUp); }
};

// post/unorm8_simd-inl.h: raster::toUnorm8's bits on every target under both ties rules, for the
// floats around every code's tie (k + 0.5)/255 and every code k/255, the ends (0, −0, 1, beyond),
// INF, NaN, subnormals and hashed values in [0, 1); ties (v·255 exactly k + 0.5) are among them.
TEST(SimdTargets, Unorm8StoreMatchesScalarOnEveryTarget) {
    std::vector<float> v;
    for (int k = 0; k < 256; ++k)
        for (float centre : {(static_cast<float>(k) + 0.5f) / 255.0f, static_cast<float>(k) / 255.0f})
            for (int d = -4; d <= 4; ++d) v.push_back(std::bit_cast<float>(std::bit_cast<std::uint32_t>(centre) + d));
    for (std::uint32_t bits : {0x00000000u, 0x80000000u, 0x3F800000u, 0x3F7FFFFFu, 0x3F800001u, 0x7F800000u, 0xFF800000u,
                               0x7FC00000u, 0xFFC00000u, 0x00000001u, 0x007FFFFFu, 0xBF800000u, 0x4B000000u})
        v.push_back(std::bit_cast<float>(bits));
    for (std::uint32_t key = 0; key < 4096; ++key) v.push_back(unit(key * 2u + 11u));
    int ties = 0;
    for (float f : v) {
        const float x = f * 255.0f;
        ties += (x > 0.0f && x < 255.0f && x - std::trunc(x) == 0.5f) ? 1 : 0;
    }
    EXPECT_GT(ties, 10);
    for (raster::Unorm8Rounding rounding : {raster::Unorm8Rounding::NearestTiesUp, raster::Unorm8Rounding::NearestTiesEven}) {
        const ScopedUnorm8Rounding scoped(rounding);
        forEachTarget([&](const std::string& target) {
            std::vector<std::uint8_t> got(v.size());
            storeUnorm8Row(v.data(), got.data(), v.size());
            for (std::size_t i = 0; i < v.size(); ++i)
                ASSERT_EQ(got[i], raster::toUnorm8(v[i])) << target << ": value 0x" << std::hex << std::bit_cast<std::uint32_t>(v[i])
                                                          << (rounding == raster::Unorm8Rounding::NearestTiesUp ? "" : ", ties even");
        });
    }
}

// An LDR image (luma in alpha and in green) with smooth gradients (early exits), hard-edged
// blocks, hashed noise and a black patch (range 0), 301 wide: more than one kFxaaChunk run.
Image<raster::Rgba8> fxaaProbeImage() {
    const int w = 301, h = 29;
    Image<raster::Rgba8> img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint32_t key = static_cast<std::uint32_t>(y * w + x) * 4u + 7u;
            int v = x < 100 ? (x + 2 * y) : x < 200 ? (((x / 9 + y / 5) % 2) ? 230 : 20) : static_cast<int>(255.0f * unit(key));
            if (x >= 140 && x < 160 && y < 12) v = 0;
            const auto c = static_cast<std::uint8_t>(std::min(v, 255));
            img(x, y) = {static_cast<std::uint8_t>(255 - c), c, static_cast<std::uint8_t>(unit(key + 1) * 255.0f), c};
        }
    return img;
}

// post/fxaa_simd.h: the pass (vector early exit, scalar rest) gives fxaaReference's bytes on
// every target, for both presets, luma from green, edgeThresholdMin 0 and NaN thresholds
// (std::max's select, not the CPU's max: a NaN edgeThresholdMin never exits), under both unorm8
// ties rules; both kinds of pixel occur.
TEST(SimdTargets, FxaaMatchesReferenceOnEveryTarget) {
    const Image<raster::Rgba8> ldr = fxaaProbeImage();
    std::vector<FxaaParams> cases(6);
    cases[1].preset = FxaaPreset::P15;
    cases[2].lumaFromGreen = true;
    cases[3].edgeThresholdMin = 0.0f;
    cases[4].edgeThreshold = std::bit_cast<float>(0x7FC00000u);
    cases[5].edgeThresholdMin = std::bit_cast<float>(0x7FC00000u);
    int exits = 0, filtered = 0;
    for (int y = 0; y < ldr.height; ++y)
        for (int x = 0; x < ldr.width; ++x) {
            FxaaTrace trace;
            fxaaPixel(FxaaParams{}, ldr.view(), x, y, &trace);
            ++(trace.earlyExit ? exits : filtered);
        }
    EXPECT_GT(exits, 1000);
    EXPECT_GT(filtered, 1000);
    for (raster::Unorm8Rounding rounding : {raster::Unorm8Rounding::NearestTiesUp, raster::Unorm8Rounding::NearestTiesEven}) {
        const ScopedUnorm8Rounding scoped(rounding);
        for (std::size_t c = 0; c < cases.size(); ++c) {
            Image<raster::Rgba8> expected(ldr.width, ldr.height);
            fxaaReference(cases[c], ldr.view(), expected.view());
            forEachTarget([&](const std::string& target) {
                Image<raster::Rgba8> got(ldr.width, ldr.height);
                fxaa(cases[c], ldr.view(), got.view());
                expectSameImage(got, expected, target + ", case " + std::to_string(c) +
                                                   (rounding == raster::Unorm8Rounding::NearestTiesUp ? "" : ", ties even"));
            });
        }
    }
}

// post/bloom.cpp: the whole bloom chain, whose level loads and stores are the vector row forms,
// gives the same bytes on every target (the scalar fallback's first), under the default store and
// under a flushing nearest-even one (alpha, copied as bits, keeps its subnormals).
TEST(SimdTargets, BloomSameBitsOnEveryTarget) {
    const int w = 93, h = 57;
    Image<Rgba16f> hdr(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint32_t key = static_cast<std::uint32_t>(y * w + x) * 4u + 3u;
            const float lamp = (x - 30) * (x - 30) + (y - 20) * (y - 20) < 40 ? 20.0f : 1.0f;
            hdr(x, y) = {raster::Half::fromFloat(lamp * unit(key)), raster::Half::fromFloat(lamp * unit(key + 1)),
                         raster::Half::fromFloat(unit(key + 2)), raster::Half{static_cast<std::uint16_t>(x % 3 == 0 ? 0x0003u : 0x3C00u)}};
        }
    for (const HalfStore& store : {HalfStore{}, HalfStore{HalfRounding::NearestEven, HalfOverflow::Infinity,
                                                          HalfOverflow::Infinity, true}}) {
        const ScopedHalfStore scoped(store);
        std::vector<Image<Rgba16f>> outputs;
        std::vector<std::string> names;
        std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
        std::reverse(targets.begin(), targets.end());  // the scalar fallback first
        for (std::int64_t target : targets) {
            hwy::SetSupportedTargetsForTest(target);
            BloomScratch scratch;
            outputs.emplace_back(w, h);
            bloom(BloomParams{}, std::as_const(hdr).view(), scratch, outputs.back().view());
            names.push_back(hwy::TargetName(target));
        }
        hwy::SetSupportedTargetsForTest(0);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) ASSERT_EQ(outputs[0](x, y).a, hdr(x, y).a) << "alpha copied at (" << x << ", " << y << ")";
        for (std::size_t i = 1; i < outputs.size(); ++i) expectSameImage(outputs[i], outputs[0], names[i] + " vs " + names[0]);
    }
}

}  // namespace
}  // namespace ohref::post
