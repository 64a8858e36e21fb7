#include "raster/formats.h"
#include "raster/rounding.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace ohref::raster {
namespace {

float rtz(float v) { return halfBitsToFloat(floatToHalfBits(v, HalfRounding::TowardZero)); }
float rtne(float v) { return halfBitsToFloat(floatToHalfBits(v, HalfRounding::NearestEven)); }

// docs/algorithms.md §7.7 test values for fp16 stores.
TEST(Formats, HalfStoreMatchesAlgorithmsTestValues) {
    EXPECT_EQ(floatToHalfBits(0.1f, HalfRounding::TowardZero), 0x2E66);
    EXPECT_EQ(floatToHalfBits(0.1f, HalfRounding::NearestEven), 0x2E66);
    EXPECT_EQ(floatToHalfBits(0.7269474f, HalfRounding::TowardZero), 0x39D0);
    EXPECT_EQ(floatToHalfBits(0.7269474f, HalfRounding::NearestEven), 0x39D1);
    EXPECT_FLOAT_EQ(rtz(0.7269474f), 0.7265625f);
    EXPECT_EQ(rtz(1.0005f), 1.0f);
    EXPECT_FLOAT_EQ(rtne(1.0005f), 1.00097656f);
    EXPECT_EQ(rtz(70000.0f), 65504.0f);
    EXPECT_TRUE(std::isinf(rtne(70000.0f)));
    EXPECT_FLOAT_EQ(rtz(1e-5f), 9.95397568e-06f);
    EXPECT_FLOAT_EQ(rtne(1e-5f), 1.00135803e-05f);
}

// Round toward zero is symmetric in sign, keeps INF and NaN, and saturates exactly at 65504.
TEST(Formats, HalfTowardZeroEdgeCases) {
    EXPECT_EQ(rtz(-0.7269474f), -0.7265625f);
    EXPECT_EQ(rtz(-70000.0f), -65504.0f);
    EXPECT_EQ(rtz(65504.0f), 65504.0f);
    EXPECT_EQ(rtz(65519.0f), 65504.0f);
    EXPECT_EQ(floatToHalfBits(std::numeric_limits<float>::infinity(), HalfRounding::TowardZero), 0x7C00);
    EXPECT_TRUE(std::isnan(rtz(std::numeric_limits<float>::quiet_NaN())));
    EXPECT_EQ(floatToHalfBits(-0.0f, HalfRounding::TowardZero), 0x8000);
    EXPECT_EQ(rtz(5.9604645e-08f), 5.9604645e-08f);  // the smallest subnormal, 2⁻²⁴
    EXPECT_EQ(rtz(5.9e-08f), 0.0f);
    EXPECT_EQ(rtz(6.103515625e-05f), 6.103515625e-05f);  // the smallest normal, 2⁻¹⁴
    EXPECT_EQ(Half::fromFloat(0.7269474f).bits, 0x39D0);  // the default switch is toward zero
}

// Every half value is representable: converting it back and storing again is the identity.
TEST(Formats, HalfStoreIsIdentityOnHalfValues) {
    for (std::uint32_t bits = 0; bits < 0x7C00; ++bits) {
        const float v = halfBitsToFloat(static_cast<std::uint16_t>(bits));
        ASSERT_EQ(floatToHalfBits(v, HalfRounding::TowardZero), bits) << "bits " << bits;
        ASSERT_EQ(floatToHalfBits(-v, HalfRounding::TowardZero), bits | 0x8000u) << "bits " << bits;
    }
}

// The full store rules: each field of HalfStore changes exactly the values it names.
TEST(Formats, HalfStoreRules) {
    const float inf = std::numeric_limits<float>::infinity();
    const HalfStore reference{};
    for (float v : {0.7269474f, -0.7269474f, 1e-5f, 65519.0f, 70000.0f, -70000.0f, inf, -inf, 0.0f, -0.0f})
        EXPECT_EQ(floatToHalfBits(v, reference), floatToHalfBits(v, HalfRounding::TowardZero)) << v;

    HalfStore nearest{HalfRounding::NearestEven, HalfOverflow::Infinity, HalfOverflow::Infinity, false};
    for (float v : {0.7269474f, -0.7269474f, 1e-5f, 65519.0f, 65520.0f, 70000.0f, inf, -inf})
        EXPECT_EQ(floatToHalfBits(v, nearest), floatToHalfBits(v, HalfRounding::NearestEven)) << v;

    // Overflow is decided after rounding: to nearest even 65519 is 65504, 65520 overflows; toward
    // zero everything below 65536 is 65504.
    HalfStore nanOverflow{HalfRounding::NearestEven, HalfOverflow::NaN, HalfOverflow::NaN, false};
    EXPECT_EQ(floatToHalfBits(65519.0f, nanOverflow), 0x7BFF);
    EXPECT_EQ(floatToHalfBits(65520.0f, nanOverflow), 0x7E00);
    EXPECT_EQ(floatToHalfBits(-inf, nanOverflow), 0x7E00);
    HalfStore rtzInf{HalfRounding::TowardZero, HalfOverflow::Infinity, HalfOverflow::Saturate, false};
    EXPECT_EQ(floatToHalfBits(65535.0f, rtzInf), 0x7BFF);
    EXPECT_EQ(floatToHalfBits(65536.0f, rtzInf), 0x7C00);
    EXPECT_EQ(floatToHalfBits(-65536.0f, rtzInf), 0xFC00);
    EXPECT_EQ(floatToHalfBits(inf, rtzInf), 0x7BFF);
    EXPECT_EQ(floatToHalfBits(-inf, rtzInf), 0xFBFF);
    HalfStore saturateNearest{HalfRounding::NearestEven, HalfOverflow::Saturate, HalfOverflow::Infinity, false};
    EXPECT_EQ(floatToHalfBits(65520.0f, saturateNearest), 0x7BFF);
    EXPECT_EQ(floatToHalfBits(inf, saturateNearest), 0x7C00);

    // SwiftShader's: ±INF where the value rounds to 2¹⁶, NaN beyond (and for ±INF itself).
    HalfStore wrap{HalfRounding::NearestEven, HalfOverflow::InfinityOrNaN, HalfOverflow::NaN, false};
    EXPECT_EQ(floatToHalfBits(65519.0f, wrap), 0x7BFF);
    EXPECT_EQ(floatToHalfBits(65520.0f, wrap), 0x7C00);
    EXPECT_EQ(floatToHalfBits(65536.0f, wrap), 0x7C00);
    EXPECT_EQ(floatToHalfBits(65567.0f, wrap), 0x7C00);  // below 2¹⁶ + 32: rounds to 2¹⁶
    EXPECT_EQ(floatToHalfBits(-65540.0f, wrap), 0xFC00);
    EXPECT_EQ(floatToHalfBits(65600.0f, wrap), 0x7E00);  // 2¹⁶ + 64: one half ulp past 2¹⁶
    EXPECT_EQ(floatToHalfBits(131072.0f, wrap), 0x7E00);
    EXPECT_EQ(floatToHalfBits(1e6f, wrap), 0x7E00);
    EXPECT_EQ(floatToHalfBits(inf, wrap), 0x7E00);

    // Flushing: a subnormal result becomes a signed zero, the smallest normal stays.
    HalfStore flush{};
    flush.flushSubnormals = true;
    EXPECT_EQ(floatToHalfBits(1e-5f, flush), 0x0000);
    EXPECT_EQ(floatToHalfBits(-1e-5f, flush), 0x8000);
    EXPECT_EQ(floatToHalfBits(6.103515625e-05f, flush), 0x0400);
    EXPECT_TRUE(std::isnan(halfBitsToFloat(floatToHalfBits(std::numeric_limits<float>::quiet_NaN(), flush))));
}

// Half::fromFloat follows the active rules, and the reference's come back with setHalfStore({}).
TEST(Formats, HalfFromFloatFollowsTheActiveStore) {
    ASSERT_EQ(halfStore(), HalfStore{});
    setHalfStore({HalfRounding::NearestEven, HalfOverflow::NaN, HalfOverflow::NaN, false});
    EXPECT_EQ(Half::fromFloat(0.7269474f).bits, 0x39D1);
    EXPECT_EQ(Half::fromFloat(70000.0f).bits, 0x7E00);
    setHalfStore({});
    EXPECT_EQ(Half::fromFloat(0.7269474f).bits, 0x39D0);
    EXPECT_EQ(Half::fromFloat(70000.0f).bits, 0x7BFF);
}

// The two unorm8 roundings differ only where the float product x·255 is a tie.
TEST(Formats, Unorm8TiesUpOrToEven) {
    const float tie = 7.5f / 255.0f;  // 7.5/255 as a float: the product rounds back to 7.5
    ASSERT_EQ(tie * 255.0f, 7.5f);
    EXPECT_EQ(toUnorm8(tie, Unorm8Rounding::NearestTiesUp), 8);
    EXPECT_EQ(toUnorm8(tie, Unorm8Rounding::NearestTiesEven), 8);
    const float tie2 = 200.5f / 255.0f;
    ASSERT_EQ(tie2 * 255.0f, 200.5f);
    EXPECT_EQ(toUnorm8(tie2, Unorm8Rounding::NearestTiesUp), 201);
    EXPECT_EQ(toUnorm8(tie2, Unorm8Rounding::NearestTiesEven), 200);
    EXPECT_EQ(toUnorm8(0.2f, Unorm8Rounding::NearestTiesEven), 51);
    EXPECT_EQ(toUnorm8(-1.0f, Unorm8Rounding::NearestTiesEven), 0);
    EXPECT_EQ(toUnorm8(std::numeric_limits<float>::quiet_NaN(), Unorm8Rounding::NearestTiesEven), 0);
    ASSERT_EQ(unorm8Rounding(), Unorm8Rounding::NearestTiesUp);
    EXPECT_EQ(toUnorm8(tie2), 201);
    setUnorm8Rounding(Unorm8Rounding::NearestTiesEven);
    EXPECT_EQ(toUnorm8(tie2), 200);
    setUnorm8Rounding(Unorm8Rounding::NearestTiesUp);
}

// Depth codes: 24-bit codes by default; float32's bits under a float32 storage, ordered as the
// depths, and the depth layer rounded to the 24-bit code either way.
TEST(Formats, DepthCodesOfBothStorages) {
    ASSERT_EQ(depthStorage(), DepthStorage::Unorm24);
    const float a = 0.03125f, b = 0.03125f - 0x1p-27f;
    EXPECT_EQ(toDepthCode(0.5f), toDepth24(0.5f));
    EXPECT_EQ(toDepthCode(a), toDepthCode(b));  // one 24-bit code
    EXPECT_EQ(fromDepthCode(toDepthCode(0.75f)), fromDepth24(toDepth24(0.75f)));
    EXPECT_EQ(depthLayerValue(12345u), fromDepth24(12345u));
    setDepthStorage(DepthStorage::Float32);
    EXPECT_EQ(toDepthCode(0.25f), 0x3E800000u);
    EXPECT_EQ(toDepthCode(1.0f), 0x3F800000u);
    EXPECT_EQ(toDepthCode(2.0f), 0x3F800000u);
    EXPECT_EQ(toDepthCode(-0.5f), 0u);
    EXPECT_EQ(toDepthCode(std::numeric_limits<float>::quiet_NaN()), 0u);
    EXPECT_LT(toDepthCode(b), toDepthCode(a));  // apart, in order
    EXPECT_EQ(fromDepthCode(toDepthCode(b)), b);
    EXPECT_EQ(depthLayerValue(toDepthCode(0.3f)), fromDepth24(toDepth24(0.3f)));
    setDepthStorage(DepthStorage::Unorm24);
}

// docs/algorithms.md §7.7: UNORM8 stores round(clamp(x, 0, 1)·255).
TEST(Formats, Unorm8RoundsToNearest) {
    EXPECT_EQ(toUnorm8(0.5f), 128);  // 127.5 rounds away from zero
    EXPECT_EQ(toUnorm8(0.2f), 51);
    EXPECT_EQ(toUnorm8(0.501f), 128);
    EXPECT_EQ(toUnorm8(0.498f), 127);
    EXPECT_EQ(toUnorm8(-1.0f), 0);
    EXPECT_EQ(toUnorm8(2.0f), 255);
    EXPECT_EQ(toUnorm8(std::numeric_limits<float>::quiet_NaN()), 0);
    for (int c = 0; c < 256; ++c) EXPECT_EQ(toUnorm8(fromUnorm8(static_cast<std::uint8_t>(c))), c);
}

// docs/algorithms.md §7.8 test values for DEPTH_COMPONENT24.
TEST(Formats, Depth24MatchesAlgorithmsTestValues) {
    EXPECT_EQ(toDepth24(0.5f), 8388608u);
    EXPECT_FLOAT_EQ(fromDepth24(8388608u), 0.5000000298f);
    EXPECT_EQ(toDepth24(0.25f), 4194304u);
    EXPECT_EQ(toDepth24(0.999f), 16760438u);
    EXPECT_EQ(toDepth24(0.900900901f), 15114608u);
    EXPECT_EQ(toDepth24(0.990990991f), 16626069u);
    EXPECT_EQ(toDepth24(1.0f), kDepth24Max);
    EXPECT_EQ(toDepth24(-0.5f), 0u);
}

}  // namespace
}  // namespace ohref::raster

// raster/rounding.h: std::llround's value for halves, their neighbours, negatives, the range edge,
// and the values the depth store and the snap round.
TEST(Rounding, RoundHalfAwayIsLlround) {
    std::vector<double> xs{0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994, -0.49999999999999994,
                           4503599627370495.5, -4503599627370495.5, 0x1p52, 0x1p53 + 2.0, 0x1p62 - 1024.0, -0x1p62 + 1024.0,
                           0x1p62, -0x1p62, 1e300, -1e300};
    for (int i = 0; i < 200000; ++i) {
        const float z = static_cast<float>(i) / 200000.0f;
        xs.push_back(static_cast<double>(z) * ohref::raster::kDepth24Max);
        xs.push_back(static_cast<double>(z * 4000.0f - 1000.0f) * 256.0);
        xs.push_back(std::nextafter(static_cast<double>(i) + 0.5, 0.0));
        xs.push_back(-(static_cast<double>(i) + 0.5));
    }
    for (double x : xs) ASSERT_EQ(ohref::raster::roundHalfAway(x), std::llround(x)) << x;
}
