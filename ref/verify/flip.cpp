#include "ref/verify/flip.h"

#include "ref/io/error.h"
#include "raster/parallel.h"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace ohref::ref {

namespace {

using Vec3 = std::array<double, 3>;

constexpr double kQc = 0.7;   // exponent of the colour difference
constexpr double kPc = 0.4;   // share of cmax below which errors are compressed
constexpr double kPt = 0.95;  // error value at pc·cmax
constexpr double kQf = 0.5;   // exponent of the feature difference
constexpr double kFeatureWidthDegrees = 0.082;  // peak to trough of the edge detector, = 2σ

// A planar single-channel image, the unit every filter works on.
struct Plane {
    int width = 0, height = 0;
    std::vector<double> v;
    double& at(int x, int y) { return v[static_cast<std::size_t>(y) * width + x]; }
    double at(int x, int y) const { return v[static_cast<std::size_t>(y) * width + x]; }
};

// Every filter clamps to the edge (… a a | a b …), as NVIDIA's implementation does in both its
// colour and its feature filters.
int borderIndex(int i, int n) { return std::clamp(i, 0, n - 1); }

// One separable pass: out = in * k along x (horizontal) or y, k indexed from −r to r. Each
// output is Σ_t k[t]·in[i + t] in tap order in both directions; the border is resolved once per
// row (a padded copy) or once per source row, so the inner loops are plain dot products.
Plane convolve1d(const Plane& in, const std::vector<double>& k, bool horizontal) {
    Plane out{in.width, in.height, std::vector<double>(in.v.size(), 0.0)};
    const int r = static_cast<int>(k.size() / 2), w = in.width;
    ohref::parallelFor(tbb::blocked_range<int>(0, in.height, 16), [&](const tbb::blocked_range<int>& rows) {
        std::vector<double> padded(horizontal ? static_cast<std::size_t>(w + 2 * r) : 0);
        for (int y = rows.begin(); y < rows.end(); ++y) {
            double* dst = &out.at(0, y);
            if (horizontal) {
                for (int i = 0; i < w + 2 * r; ++i) padded[i] = in.at(borderIndex(i - r, w), y);
                for (int x = 0; x < w; ++x) {
                    double sum = 0.0;
                    for (int t = 0; t <= 2 * r; ++t) sum += k[t] * padded[x + t];
                    dst[x] = sum;
                }
            } else {
                for (int t = 0; t <= 2 * r; ++t) {
                    const double* src = in.v.data() + static_cast<std::size_t>(borderIndex(y + t - r, in.height)) * w;
                    for (int x = 0; x < w; ++x) dst[x] += k[t] * src[x];
                }
            }
        }
    });
    return out;
}

Plane separable(const Plane& in, const std::vector<double>& kx, const std::vector<double>& ky) {
    return convolve1d(convolve1d(in, kx, true), ky, false);
}

// sRGB transfer (IEC 61966-2-1) and the linear-sRGB ↔ XYZ (D65) matrices.
double srgbToLinear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

Vec3 linearRgbToXyz(const Vec3& c) {
    return {0.4124564 * c[0] + 0.3575761 * c[1] + 0.1804375 * c[2],
            0.2126729 * c[0] + 0.7151522 * c[1] + 0.0721750 * c[2],
            0.0193339 * c[0] + 0.1191920 * c[1] + 0.9503041 * c[2]};
}
Vec3 xyzToLinearRgb(const Vec3& c) {
    return {3.2404542 * c[0] - 1.5371385 * c[1] - 0.4985314 * c[2],
            -0.9692660 * c[0] + 1.8760108 * c[1] + 0.0415560 * c[2],
            0.0556434 * c[0] - 0.2040259 * c[1] + 1.0572252 * c[2]};
}
// The reference white is the XYZ of linear RGB (1,1,1), so white maps to L = 100, a = b = 0 exactly.
const Vec3& whiteXyz() {
    static const Vec3 white = linearRgbToXyz({1.0, 1.0, 1.0});
    return white;
}

// YCxCz (Edge & Zhang): CIELAB without the cube root, linear in XYZ, so it can be filtered.
Vec3 xyzToYcxcz(const Vec3& c) {
    const Vec3& w = whiteXyz();
    const double x = c[0] / w[0], y = c[1] / w[1], z = c[2] / w[2];
    return {116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)};
}
Vec3 ycxczToXyz(const Vec3& c) {
    const Vec3& w = whiteXyz();
    const double y = (c[0] + 16.0) / 116.0;
    return {(c[1] / 500.0 + y) * w[0], y * w[1], (y - c[2] / 200.0) * w[2]};
}

// CIE 1976 L*a*b* of linear RGB, then Hunt's adjustment a,b ← (L/100)·a,b (paper §4.1).
Vec3 huntLab(const Vec3& linearRgb) {
    const Vec3 xyz = linearRgbToXyz(linearRgb);
    const Vec3& w = whiteXyz();
    constexpr double kDelta = 6.0 / 29.0;
    auto f = [](double t) { return t > kDelta * kDelta * kDelta ? std::cbrt(t) : t / (3.0 * kDelta * kDelta) + 4.0 / 29.0; };
    const double fx = f(xyz[0] / w[0]), fy = f(xyz[1] / w[1]), fz = f(xyz[2] / w[2]);
    const double l = 116.0 * fy - 16.0;
    return {l, 0.01 * l * 500.0 * (fx - fy), 0.01 * l * 200.0 * (fy - fz)};
}

// HyAB (Abasi et al. 2020): city-block in L, Euclidean in (a, b).
double hyab(const Vec3& p, const Vec3& q) {
    return std::abs(p[0] - q[0]) + std::hypot(p[1] - q[1], p[2] - q[2]);
}

// Paper §4.1: errors below pc·cmax are scaled to [0, pt], the rest mapped linearly to [pt, 1].
double redistribute(double deltaE, double cmax) {
    if (deltaE < kPc * cmax) return (kPt / (kPc * cmax)) * deltaE;
    return std::min(1.0, kPt + ((deltaE - kPc * cmax) / (cmax - kPc * cmax)) * (1.0 - kPt));
}

// The CSF of one opponent channel as Σ a_i·√(π/b_i)·exp(−π²·d²/b_i), d in degrees (paper §4.1,
// Table 1 constants). Each term is a separable Gaussian: exp(−π²(x²+y²)/b) = g(x)·g(y).
struct CsfTerm {
    double a, b;
};
struct Csf {
    std::array<CsfTerm, 2> terms;
};
constexpr Csf kCsfAchromatic{{{{1.0, 0.0047}, {0.0, 1e-5}}}};
constexpr Csf kCsfRedGreen{{{{1.0, 0.0053}, {0.0, 1e-5}}}};
constexpr Csf kCsfBlueYellow{{{{34.1, 0.04}, {13.5, 0.025}}}};

// One radius for all three, from the widest Gaussian: r = ⌈3·√(b_max/(2π²))·ppd⌉ (3σ of b = 0.04).
int csfRadius(double ppd) {
    return static_cast<int>(std::ceil(3.0 * std::sqrt(0.04 / (2.0 * std::numbers::pi * std::numbers::pi)) * ppd));
}

// Filters a plane with one CSF, normalised so its 2-D weights sum to 1 (a flat image is unchanged).
Plane filterCsf(const Plane& in, const Csf& csf, double ppd) {
    const int r = csfRadius(ppd);
    const double dx = 1.0 / ppd, pi2 = std::numbers::pi * std::numbers::pi;
    std::vector<std::vector<double>> g;
    std::vector<double> scale;
    double total = 0.0;
    for (const CsfTerm& term : csf.terms) {
        if (term.a == 0.0) continue;
        std::vector<double> k(2 * r + 1);
        double s = 0.0;
        for (int t = -r; t <= r; ++t) s += k[t + r] = std::exp(-pi2 * (t * dx) * (t * dx) / term.b);
        const double c = term.a * std::sqrt(std::numbers::pi / term.b);
        total += c * s * s;  // this term's share of the 2-D kernel's sum
        g.push_back(std::move(k));
        scale.push_back(c);
    }
    Plane out{in.width, in.height, std::vector<double>(in.v.size(), 0.0)};
    for (std::size_t i = 0; i < g.size(); ++i) {
        const Plane term = separable(in, g[i], g[i]);
        for (std::size_t p = 0; p < out.v.size(); ++p) out.v[p] += scale[i] / total * term.v[p];
    }
    return out;
}

// The YCxCz planes of an sRGB image.
std::array<Plane, 3> toYcxcz(const std::vector<float>& rgb, int width, int height) {
    std::array<Plane, 3> planes;
    for (Plane& p : planes) p = Plane{width, height, std::vector<double>(static_cast<std::size_t>(width) * height)};
    for (std::size_t i = 0; i < planes[0].v.size(); ++i) {
        Vec3 lin;
        for (int c = 0; c < 3; ++c) lin[c] = srgbToLinear(std::clamp(static_cast<double>(rgb[3 * i + c]), 0.0, 1.0));
        const Vec3 o = xyzToYcxcz(linearRgbToXyz(lin));
        for (int c = 0; c < 3; ++c) planes[c].v[i] = o[c];
    }
    return planes;
}

// Hunt-adjusted Lab per pixel after the CSFs and the clamp to the RGB cube.
std::vector<Vec3> filteredLab(const std::array<Plane, 3>& ycxcz, double ppd) {
    const Plane y = filterCsf(ycxcz[0], kCsfAchromatic, ppd);
    const Plane cx = filterCsf(ycxcz[1], kCsfRedGreen, ppd);
    const Plane cz = filterCsf(ycxcz[2], kCsfBlueYellow, ppd);
    std::vector<Vec3> lab(y.v.size());
    for (std::size_t i = 0; i < lab.size(); ++i) {
        Vec3 lin = xyzToLinearRgb(ycxczToXyz({y.v[i], cx.v[i], cz.v[i]}));
        for (double& c : lin) c = std::clamp(c, 0.0, 1.0);
        lab[i] = huntLab(lin);
    }
    return lab;
}

// Edge (first derivative) and point (second derivative) kernels along one axis, with the
// Gaussian along the other: G(x,y) = h(x)·g(y). The paper normalises the 2-D kernel's positive
// weights to sum 1 and its negative ones to −1; both sums factor into Σh± · Σg, so the 1-D
// kernels are h/Σh± and g/Σg.
struct FeatureKernels {
    std::vector<double> gauss, edge, point;
};
FeatureKernels featureKernels(double ppd) {
    const double sd = 0.5 * kFeatureWidthDegrees * ppd;
    const int r = static_cast<int>(std::ceil(3.0 * sd));
    FeatureKernels k{std::vector<double>(2 * r + 1), std::vector<double>(2 * r + 1), std::vector<double>(2 * r + 1)};
    double gSum = 0.0;
    for (int t = -r; t <= r; ++t) {
        const double g = std::exp(-(t * t) / (2.0 * sd * sd));
        gSum += k.gauss[t + r] = g;
        k.edge[t + r] = -t * g;
        k.point[t + r] = (t * t / (sd * sd) - 1.0) * g;
    }
    for (double& v : k.gauss) v /= gSum;
    for (std::vector<double>* h : {&k.edge, &k.point}) {
        double pos = 0.0, neg = 0.0;
        for (double v : *h) (v > 0 ? pos : neg) += v;
        for (double& v : *h) v = v > 0 ? v / pos : v / -neg;
    }
    return k;
}

// ‖(∂x, ∂y)‖ of a feature filter on the normalised achromatic channel (Y + 16)/116.
Plane featureMagnitude(const Plane& luma, const std::vector<double>& h, const std::vector<double>& g) {
    const Plane fx = separable(luma, h, g);
    const Plane fy = separable(luma, g, h);
    Plane out{luma.width, luma.height, std::vector<double>(luma.v.size())};
    for (std::size_t i = 0; i < out.v.size(); ++i) out.v[i] = std::hypot(fx.v[i], fy.v[i]);
    return out;
}

}  // namespace

std::vector<float> flipErrorMap(const FlipParams& params, const std::vector<float>& testRgb,
                                const std::vector<float>& referenceRgb, int width, int height) {
    const std::size_t n = static_cast<std::size_t>(width) * height;
    OHREF_CHECK(testRgb.size() == 3 * n && referenceRgb.size() == 3 * n, "flip: images of the given size");
    OHREF_CHECK(params.ppd > 0.0, "flip: pixels per degree > 0");
    const std::array<Plane, 3> test = toYcxcz(testRgb, width, height);
    const std::array<Plane, 3> ref = toYcxcz(referenceRgb, width, height);

    // Colour pipeline: CSF, clamp, Hunt-adjusted Lab, HyAB^qc, redistributed against cmax.
    const std::vector<Vec3> labTest = filteredLab(test, params.ppd);
    const std::vector<Vec3> labRef = filteredLab(ref, params.ppd);
    const double cmax = std::pow(hyab(huntLab({0.0, 1.0, 0.0}), huntLab({0.0, 0.0, 1.0})), kQc);

    // Feature pipeline on the unfiltered achromatic channel, normalised to [0, 1].
    const FeatureKernels k = featureKernels(params.ppd);
    Plane lumaTest = test[0], lumaRef = ref[0];
    for (double& v : lumaTest.v) v = (v + 16.0) / 116.0;
    for (double& v : lumaRef.v) v = (v + 16.0) / 116.0;
    const Plane edgeTest = featureMagnitude(lumaTest, k.edge, k.gauss), edgeRef = featureMagnitude(lumaRef, k.edge, k.gauss);
    const Plane pointTest = featureMagnitude(lumaTest, k.point, k.gauss), pointRef = featureMagnitude(lumaRef, k.point, k.gauss);

    std::vector<float> map(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double deltaEc = redistribute(std::pow(hyab(labTest[i], labRef[i]), kQc), cmax);
        const double feature = std::max(std::abs(edgeTest.v[i] - edgeRef.v[i]), std::abs(pointTest.v[i] - pointRef.v[i]));
        const double deltaEf = std::pow(feature / std::numbers::sqrt2, kQf);
        map[i] = static_cast<float>(std::pow(deltaEc, 1.0 - deltaEf));
    }
    return map;
}

double flipMean(const std::vector<float>& map) {
    if (map.empty()) return 0.0;
    double sum = 0.0;
    for (float v : map) sum += v;
    return sum / static_cast<double>(map.size());
}

}  // namespace ohref::ref
