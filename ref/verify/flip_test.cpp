#include "ref/verify/flip.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace ohref::ref {
namespace {

constexpr int kSize = 16;

std::vector<float> constantImage(float r, float g, float b) {
    std::vector<float> v;
    for (int i = 0; i < kSize * kSize; ++i) v.insert(v.end(), {r, g, b});
    return v;
}

// A deterministic pattern with edges, points and colour (no generator: a fixed formula).
std::vector<float> patternImage() {
    std::vector<float> v;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x)
            v.insert(v.end(), {x < 8 ? 0.9f : 0.1f, static_cast<float>((x * 7 + y * 3) % 16) / 15.0f, (x == 5 && y == 9) ? 1.0f : 0.3f});
    return v;
}

// Andersson et al. 2020: the error of an image against itself is 0 at every pixel.
TEST(Flip, IdenticalImagesAreZeroEverywhere) {
    const std::vector<float> image = patternImage();
    const std::vector<float> map = flipErrorMap(FlipParams{}, image, image, kSize, kSize);
    for (int i = 0; i < kSize * kSize; ++i) EXPECT_EQ(map[i], 0.0f) << "pixel (" << i % kSize << ", " << i / kSize << ")";
    EXPECT_EQ(flipMean(map), 0.0);
}

// The paper's normalisation: cmax is the HyAB^qc of pure green against pure blue, so that pair
// maps to exactly 1 at every pixel (flat images have no features, ΔE = ΔEc).
TEST(Flip, GreenAgainstBlueIsOneEverywhere) {
    const std::vector<float> map = flipErrorMap(FlipParams{}, constantImage(0, 1, 0), constantImage(0, 0, 1), kSize, kSize);
    for (int i = 0; i < kSize * kSize; ++i) EXPECT_NEAR(map[i], 1.0f, 1e-6f) << "pixel (" << i % kSize << ", " << i / kSize << ")";
}

// Black against white: HyAB = ΔL = 100 (a = b = 0 for both), so every pixel holds
// pt + (100^qc − pc·cmax)/(cmax − pc·cmax)·(1 − pt). With the textbook CIELAB of sRGB green
// (87.7347, −86.1827, 83.1793) and blue (32.2970, 79.1875, −107.8602), Hunt-adjusted, that is
// 0.9674, not 1: the paper's maximum is the green–blue pair (tolerance: the 4-decimal Lab values).
TEST(Flip, BlackAgainstWhiteIsTheClosedFormEverywhere) {
    auto hunt = [](double l, double a, double b) { return std::array<double, 3>{l, 0.01 * l * a, 0.01 * l * b}; };
    const auto g = hunt(87.7347, -86.1827, 83.1793), b = hunt(32.2970, 79.1875, -107.8602);
    const double cmax = std::pow(std::abs(g[0] - b[0]) + std::hypot(g[1] - b[1], g[2] - b[2]), 0.7);
    const double expected = 0.95 + (std::pow(100.0, 0.7) - 0.4 * cmax) / (cmax - 0.4 * cmax) * 0.05;
    EXPECT_NEAR(expected, 0.9674, 1e-4);
    const std::vector<float> map = flipErrorMap(FlipParams{}, constantImage(0, 0, 0), constantImage(1, 1, 1), kSize, kSize);
    for (int i = 0; i < kSize * kSize; ++i) {
        EXPECT_NEAR(map[i], expected, 1e-4) << "pixel (" << i % kSize << ", " << i / kSize << ")";
        EXPECT_EQ(map[i], map[0]) << "pixel (" << i % kSize << ", " << i / kSize << "): a flat pair gives one value";
    }
}

// HyAB and the feature difference are symmetric, so swapping test and reference gives the same map.
TEST(Flip, SwappingTheImagesGivesTheSameMap) {
    const std::vector<float> a = patternImage(), b = constantImage(0.5f, 0.5f, 0.5f);
    const std::vector<float> ab = flipErrorMap(FlipParams{}, a, b, kSize, kSize);
    const std::vector<float> ba = flipErrorMap(FlipParams{}, b, a, kSize, kSize);
    for (int i = 0; i < kSize * kSize; ++i) EXPECT_EQ(ab[i], ba[i]) << "pixel (" << i % kSize << ", " << i / kSize << ")";
}

// An edge that moves is seen by the feature pipeline: errors rise near it and stay in [0, 1].
TEST(Flip, AMovedEdgeGivesErrorsNearTheEdgeOnly) {
    std::vector<float> a, b;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const float va = x < 8 ? 0.0f : 1.0f, vb = x < 9 ? 0.0f : 1.0f;
            a.insert(a.end(), {va, va, va});
            b.insert(b.end(), {vb, vb, vb});
        }
    const std::vector<float> map = flipErrorMap(FlipParams{}, a, b, kSize, kSize);
    for (float e : map) {
        EXPECT_GE(e, 0.0f);
        EXPECT_LE(e, 1.0f);
    }
    EXPECT_GT(map[8 * kSize + 8], 0.5f) << "the pixel that changed";
    EXPECT_LT(map[8 * kSize + 0], map[8 * kSize + 8]) << "far from the edge";
}

// Sharp edges and points at the border, against NVIDIA's own implementation (NVlabs/flip v1.6,
// its C++ tool on PNGs of exactly these 8-bit images, default pixels per degree, mean printed to
// 9 decimals). Its feature filters clamp to the edge like its colour filters; mirrored feature
// borders were 5.1e-4 to 4.1e-3 off on these pairs (3.0e-3 on the shifted checkerboard). The remaining difference is float (NVIDIA)
// against double (ohref) arithmetic.
struct NvidiaCase {
    const char* name;
    std::array<int, 3> (*reference)(int x, int y);
    std::array<int, 3> (*test)(int x, int y);
    double nvidiaMean;
};

std::array<int, 3> grey(int v) { return {v, v, v}; }

const NvidiaCase kNvidiaCases[] = {
    {"checkerboard shifted by a pixel", [](int x, int y) { return grey(((x / 4) + (y / 4)) % 2 ? 255 : 0); },
     [](int x, int y) { return grey((((x + 1) / 4) + (y / 4)) % 2 ? 255 : 0); }, 0.331611663},
    {"a point at the border moved by a pixel", [](int x, int y) { return grey(x == 1 && y == 1 ? 255 : 0); },
     [](int x, int y) { return grey(x == 2 && y == 1 ? 255 : 0); }, 0.009623944},
    {"an edge two pixels from the border moved by one", [](int x, int) { return grey(x < 2 ? 255 : 128); },
     [](int x, int) { return grey(x < 3 ? 255 : 128); }, 0.062712736},
    {"a coloured corner against none",
     [](int x, int y) { return x >= 30 && y >= 22 ? std::array<int, 3>{200, 40, 10} : grey(10); },
     [](int, int) { return grey(10); }, 0.014727581},
    {"a sawtooth brightened", [](int x, int) { return grey((x * 8) % 256); },
     [](int x, int) { return grey(std::min(255, (x * 8) % 256 + 20)); }, 0.301684767},
};

TEST(Flip, AgreesWithNvidiasImplementationAtTheBorders) {
    constexpr int w = 32, h = 24;
    for (const NvidiaCase& c : kNvidiaCases) {
        std::vector<float> ref, test;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int k = 0; k < 3; ++k) {
                    ref.push_back(static_cast<float>(c.reference(x, y)[k]) / 255.0f);
                    test.push_back(static_cast<float>(c.test(x, y)[k]) / 255.0f);
                }
        EXPECT_NEAR(flipMean(flipErrorMap(FlipParams{}, test, ref, w, h)), c.nvidiaMean, 1e-5) << c.name;
    }
}

// NVIDIA's default viewing conditions: 0.7 m from a 0.7 m wide display of 3840 pixels.
TEST(Flip, DefaultPixelsPerDegreeIsNvidias) {
    EXPECT_NEAR(FlipParams{}.ppd, 67.0206, 1e-4);
    EXPECT_DOUBLE_EQ(FlipParams{}.ppd, 0.7 * (3840.0 / 0.7) * std::numbers::pi / 180.0);
}

}  // namespace
}  // namespace ohref::ref
