// ref/scene/builtin/builtin_human_bust.cpp: the bust mesh of builtin:human; see ref/scene/builtin/builtin_human_bust.h.
//
// Everything here is double arithmetic with +, -, *, /, sqrt and the polynomials of
// ref/scene/builtin/det_math.h, in a fixed order, then rounded once to float: the same bits with any libm and
// with g++ or clang++ (the project builds with -ffp-contract=off).
#include "ref/scene/builtin/builtin_human_bust.h"

#include "ref/scene/builtin/det_math.h"
#include "ref/scene/facs.h"

#include <array>
#include <cmath>
#include <stdexcept>

namespace ohref::ref::human {
namespace {

using det::bump;
using det::plateau;
using det::smoothstep;

constexpr double kDegree = det::kPi / 180.0;
constexpr double kHeadHalfWidth = 0.077;   // x semi-axis above the jaw
constexpr double kHeadHalfHeight = 0.112;  // y semi-axis
constexpr double kHeadEndTheta = 150.0 * kDegree;  // polar angle of the last head row
constexpr int kBlendRows = 6;                      // head → neck blend rows

// Elliptic body rings (neck, trapezius, shoulders): height, x and z semi-axes, z centre.
struct RingKey {
    double y, rx, rz, zc;
    int rowsToNext;
};
constexpr std::array<RingKey, 7> kRingKeys = {{
    {1.470, 0.056, 0.058, -0.012, 4},
    {1.420, 0.060, 0.060, -0.015, 3},
    {1.400, 0.100, 0.075, -0.018, 4},
    {1.370, 0.165, 0.095, -0.020, 3},
    {1.340, 0.190, 0.105, -0.020, 3},
    {1.300, 0.196, 0.110, -0.020, 3},
    {1.250, 0.192, 0.110, -0.020, 0},
}};
static_assert(kHeadRows + kBlendRows + 4 + 3 + 4 + 3 + 3 + 3 == kRows);

}  // namespace

// Azimuth of a column: φ = π/2 + ψ (φ = π/2 is the face, +Z), ψ(s) = π·s - 0.6·sin(π·s) with
// s = 2u - 1, so the columns are 4× denser at the face (dψ/ds = 0.4π) than at the back (1.6π).
void columnDirection(double column, double& cx, double& sz) {
    const double s = 2.0 * (column / kColumns) - 1.0;
    const double psi = det::kPi * s - 0.6 * det::sin(det::kPi * s);
    // cos(π/2 + ψ) = -sin ψ, sin(π/2 + ψ) = cos ψ
    double sp, cp;
    det::sinCos(psi, sp, cp);
    cx = -sp;
    sz = cp;
}

namespace {

// Polar angle of a head row: the crown and back get 30 rows for 65°, the face band 70 rows.
double rowTheta(double row) {
    const double s = row / kHeadRows;
    if (s < 0.3) return s / 0.3 * (65.0 * kDegree);
    return 65.0 * kDegree + (s - 0.3) / 0.7 * (kHeadEndTheta - 65.0 * kDegree);
}

// The egg-shaped head: deeper at the back (0.104) than at the face (0.097), narrowing at the jaw.
glm::dvec3 headPoint(double theta, double cx, double sz) {
    double st, ct;
    det::sinCos(theta, st, ct);
    const double ax = kHeadHalfWidth * (1.0 - 0.12 * smoothstep(0.0, 0.85, -ct));
    const double az = 0.1005 - 0.0035 * sz;
    glm::dvec3 p{ax * st * cx, kHeadCentreY + kHeadHalfHeight * ct, kHeadCentreZ + az * st * sz};
    // Below the ears the skull merges into the neck: fully at the back (the nape), a third
    // under the chin, so the head's underside is no shelf.
    const double m = smoothstep(95.0 * kDegree, kHeadEndTheta, theta) * (0.35 + 0.65 * smoothstep(0.3, -0.6, sz));
    if (m > 0.0) {
        const RingKey& neck = kRingKeys[0];
        p.x += (neck.rx * cx - p.x) * m;
        p.z += (neck.zc + neck.rz * sz - p.z) * m;
    }
    return p;
}

// Catmull-Rom through the ring keys; segment k, local t in [0, 1].
glm::dvec3 ringPoint(int k, double t, double cx, double sz) {
    const auto key = [](int i) { return kRingKeys[static_cast<std::size_t>(i < 0 ? 0 : (i > 6 ? 6 : i))]; };
    const RingKey p0 = key(k - 1), p1 = key(k), p2 = key(k + 1), p3 = key(k + 2);
    const double t2 = t * t, t3 = t2 * t;
    const auto cr = [&](double a, double b, double c, double d) {
        return 0.5 * ((2.0 * b) + (c - a) * t + (2.0 * a - 5.0 * b + 4.0 * c - d) * t2 + (3.0 * b - a - 3.0 * c + d) * t3);
    };
    const double y = cr(p0.y, p1.y, p2.y, p3.y);
    const double rx = cr(p0.rx, p1.rx, p2.rx, p3.rx);
    const double rz = cr(p0.rz, p1.rz, p2.rz, p3.rz);
    const double zc = cr(p0.zc, p1.zc, p2.zc, p3.zc);
    return {rx * cx, y, zc + rz * sz};
}

}  // namespace

glm::dvec3 basePointDir(double row, double cx, double sz) {
    if (row <= kHeadRows) return headPoint(rowTheta(row), cx, sz);
    if (row <= kHeadRows + kBlendRows) {
        // Linear, not a smoothstep: a smoothstep's flat ends would fold a shelf under the jaw.
        const double w = (row - kHeadRows) / kBlendRows;
        const glm::dvec3 a = headPoint(kHeadEndTheta, cx, sz), b = ringPoint(0, 0.0, cx, sz);
        return a + (b - a) * w;
    }
    double r = row - (kHeadRows + kBlendRows);
    for (int k = 0; k < 6; ++k) {
        const int n = kRingKeys[static_cast<std::size_t>(k)].rowsToNext;
        if (r <= n || k == 5) return ringPoint(k, r / n, cx, sz);
        r -= n;
    }
    return ringPoint(5, 1.0, cx, sz);
}

namespace {

// Outward direction of the head ellipsoid's level set through p (the displacement direction).
glm::dvec3 headOutward(const glm::dvec3& p) {
    const glm::dvec3 d{p.x / (kHeadHalfWidth * kHeadHalfWidth), (p.y - kHeadCentreY) / (kHeadHalfHeight * kHeadHalfHeight),
                       (p.z - kHeadCentreZ) / (0.1 * 0.1)};
    const double len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    return len > 0.0 ? d / len : glm::dvec3(0.0, 1.0, 0.0);
}

double mouthLine(double x) { return (kMouthY - kHeadCentreY) + 0.8 * x * x; }

double frontMask(double z) { return smoothstep(0.0, 0.05, z); }

// The nose: a ridge from the bridge (Y = +0.010) to the tip (Y = -0.030), 3 → 22 mm high,
// 8 → 15 mm half-wide, and a rounded tip; the underside falls off to Y = -0.044.
double nose(double x, double y) {
    if (y > 0.020 || y < -0.044) return 0.0;
    const double t = det::clamp01((0.010 - y) / 0.040);
    double h = 0.003 + 0.019 * t;
    h *= smoothstep(0.020, 0.010, y) * (1.0 - smoothstep(-0.030, -0.044, y));
    const double w = 0.008 + 0.007 * t;
    const double s = x / w;
    const double shape = (s * s < 1.0) ? (1.0 - s * s) * (1.0 - s * s) : 0.0;
    return h * shape + 0.004 * bump(x, y, 0.0, -0.030, 0.011, 0.010);
}

double socket(double ax, double y) { return plateau(ax, y, kEyeX, kEyeY - kHeadCentreY, 0.021, 0.008, 0.35); }

double mouthGroove(double x, double y) {
    return (1.0 - smoothstep(0.0, 0.0022, std::abs(y - mouthLine(x)))) * (1.0 - smoothstep(0.018, 0.026, std::abs(x)));
}

// Signed displacement (metres, along headOutward) of the face features at an undisplaced point.
double faceDisplacement(const glm::dvec3& p) {
    const double x = p.x, ax = std::abs(p.x), y = p.y - kHeadCentreY;
    const double fr = frontMask(p.z);
    double d = 0.0;
    if (fr > 0.0) {
        d += 0.006 * bump(ax, y, 0.030, 0.030, 0.030, 0.012);      // brow ridge
        d -= 0.004 * bump(ax, y, 0.032, 0.010, 0.026, 0.022);      // orbits
        d -= 0.015 * socket(ax, y);                               // eye openings
        d += nose(x, y);
        d += 0.007 * bump(ax, y, 0.014, -0.033, 0.009, 0.008);     // nose wings
        d += 0.006 * bump(ax, y, 0.046, -0.012, 0.024, 0.020);     // cheekbones
        d += 0.004 * bump(ax, y, 0.045, -0.045, 0.030, 0.030);     // cheeks
        d += 0.007 * bump(x, y, 0.0, -0.060, 0.040, 0.032);        // muzzle
        d -= 0.003 * bump(x, y, 0.0, -0.047, 0.005, 0.008);        // philtrum
        d += 0.0045 * bump(x, y, 0.0, -0.0555, 0.025, 0.0065);     // upper lip
        d += 0.005 * bump(x, y, 0.0, -0.0690, 0.022, 0.0075);      // lower lip
        d -= 0.0035 * mouthGroove(x, y);                          // mouth line
        d += 0.012 * bump(x, y, 0.0, -0.094, 0.024, 0.016);        // chin
        d *= fr;
    }
    // Ears: a raised oval on each side with a bowl, in (y, z) on the side of the head.
    const double side = smoothstep(0.05, 0.07, ax);
    if (side > 0.0)
        d += side * (0.013 * plateau(y, p.z, -0.012, -0.014, 0.030, 0.017, 0.3) -
                     0.006 * bump(y, p.z, -0.008, -0.012, 0.016, 0.008));
    return d;
}

// ---- Skin weights -------------------------------------------------------------------------

// The lower face that follows the jaw: below the mouth line, above the neck, inside the jaw line.
double jawMask(const glm::dvec3& p) {
    const double y = p.y - kHeadCentreY;
    const double ym = mouthLine(p.x);
    return smoothstep(ym - 0.001, ym - 0.009, y) * (1.0 - smoothstep(-0.115, -0.140, y)) *
           (1.0 - smoothstep(0.030, 0.062, std::abs(p.x))) * smoothstep(0.0, 0.035, p.z);
}

// spine → neck → head by height (smoothsteps), with the jaw taking 90 % of the lower face.
// Joints (spine, neck, head, jaw); normalised in float so the sum is 1 within an ulp or two.
void skinWeights(const glm::dvec3& p, glm::uvec4& joints, glm::vec4& weights) {
    const double a = smoothstep(1.36, 1.44, p.y);
    const double b = smoothstep(1.46, 1.54, p.y);
    const double jw = 0.9 * jawMask(p);
    const double spine = 1.0 - a, jaw = a * jw, head = a * (1.0 - jw) * b, neck = a * (1.0 - jw) * (1.0 - b);
    joints = glm::uvec4(kSpine, kNeck, kHead, kJaw);
    glm::vec4 w(static_cast<float>(spine), static_cast<float>(neck), static_cast<float>(head), static_cast<float>(jaw));
    const float sum = ((w.x + w.y) + w.z) + w.w;
    w /= sum;
    // Put the float rounding residue on the largest weight, so the sum is 1 to within an ulp.
    int big = 0;
    for (int i = 1; i < 4; ++i)
        if (w[i] > w[big]) big = i;
    float others = 0.0f;
    for (int i = 0; i < 4; ++i)
        if (i != big) others += w[i];
    w[big] = 1.0f - others;
    weights = w;
}

// ---- FACS targets -------------------------------------------------------------------------

enum class Region { Bump, Socket, SocketUpper, SocketLower, Jaw };

// One term of a shape: a mask, times a delta (dx, dy, dz) plus dn along the normal plus
// pull·X in x (towards the midline when negative). Written for the character's left (+X).
struct Term {
    Region region;
    double cx, cy, rx, ry;  // face coordinates (X, Y - kHeadCentreY), Bump only
    double dx, dy, dz, dn, pull;
};

struct Shape {
    const char* left;   // the shape's name (the Left one when sided)
    const char* right;  // its mirror, or nullptr for a symmetric shape
    std::array<Term, 2> terms;
    int termCount;
};

constexpr Term bumpTerm(double cx, double cy, double rx, double ry, double dx, double dy, double dz, double dn,
                        double pull = 0.0) {
    return {Region::Bump, cx, cy, rx, ry, dx, dy, dz, dn, pull};
}
constexpr Term regionTerm(Region r, double dx, double dy, double dz, double dn) {
    return {r, 0, 0, 1, 1, dx, dy, dz, dn, 0.0};
}
constexpr Term kNone{};

// Amplitudes in metres, each a few millimetres (ARKit shapes at weight 1). Every name ending in
// Left/Right is one-sided, jawLeft/jawRight and mouthLeft/mouthRight included: ARKit moves the
// whole jaw or mouth sideways there, but ohref's contract for the built-in is that a *Left shape
// moves no vertex with x < 0, so these shift only their own half (faded to 0 at the midline).
// tongueOut has no tongue to move (the bust has no mouth cavity): it pushes the lower lip and
// the area just below it forward and down.
const std::array<Shape, 32> kShapes = {{
    {"browDownLeft", "browDownRight", {bumpTerm(0.030, 0.030, 0.026, 0.015, -0.0015, -0.004, 0, -0.001), kNone}, 1},
    {"browInnerUp", nullptr, {bumpTerm(0.013, 0.030, 0.018, 0.016, 0, 0.005, 0, 0.0005), kNone}, 1},
    {"browOuterUpLeft", "browOuterUpRight", {bumpTerm(0.046, 0.028, 0.020, 0.016, 0, 0.005, 0, 0), kNone}, 1},
    {"cheekPuff", nullptr, {bumpTerm(0.042, -0.050, 0.030, 0.030, 0, 0, 0, 0.008), kNone}, 1},
    {"cheekSquintLeft", "cheekSquintRight", {bumpTerm(0.042, -0.016, 0.022, 0.016, 0, 0.003, 0, 0.0015), kNone}, 1},
    {"eyeBlinkLeft", "eyeBlinkRight",
     {regionTerm(Region::Socket, 0, 0, 0, 0.020), regionTerm(Region::SocketUpper, 0, -0.002, 0, 0)}, 2},
    {"eyeLookDownLeft", "eyeLookDownRight", {regionTerm(Region::Socket, 0, -0.0015, 0, 0), kNone}, 1},
    {"eyeLookInLeft", "eyeLookInRight", {regionTerm(Region::Socket, -0.0012, 0, 0, 0), kNone}, 1},
    {"eyeLookOutLeft", "eyeLookOutRight", {regionTerm(Region::Socket, 0.0012, 0, 0, 0), kNone}, 1},
    {"eyeLookUpLeft", "eyeLookUpRight", {regionTerm(Region::Socket, 0, 0.0015, 0, 0), kNone}, 1},
    {"eyeSquintLeft", "eyeSquintRight", {regionTerm(Region::SocketLower, 0, 0.0025, 0, 0.003), kNone}, 1},
    {"eyeWideLeft", "eyeWideRight", {regionTerm(Region::SocketUpper, 0, 0.002, 0, -0.002), kNone}, 1},
    {"jawForward", nullptr, {regionTerm(Region::Jaw, 0, 0, 0.006, 0), kNone}, 1},
    {"jawLeft", "jawRight", {regionTerm(Region::Jaw, 0.005, 0, 0, 0), kNone}, 1},
    {"jawOpen", nullptr, {regionTerm(Region::Jaw, 0, -0.011, -0.003, 0), kNone}, 1},
    {"mouthClose", nullptr,
     {bumpTerm(0, -0.069, 0.022, 0.008, 0, 0.002, 0, 0), bumpTerm(0, -0.0555, 0.024, 0.007, 0, -0.0015, 0, 0)}, 2},
    {"mouthDimpleLeft", "mouthDimpleRight", {bumpTerm(0.029, -0.064, 0.008, 0.010, 0.001, 0, 0, -0.003), kNone}, 1},
    {"mouthFrownLeft", "mouthFrownRight", {bumpTerm(0.024, -0.064, 0.012, 0.012, 0, -0.004, 0, 0), kNone}, 1},
    {"mouthFunnel", nullptr, {bumpTerm(0, -0.062, 0.026, 0.016, 0, 0, 0, 0.004, -0.15), kNone}, 1},
    {"mouthLeft", "mouthRight", {bumpTerm(0, -0.062, 0.036, 0.022, 0.004, 0, 0, 0), kNone}, 1},
    {"mouthLowerDownLeft", "mouthLowerDownRight", {bumpTerm(0.011, -0.069, 0.016, 0.0085, 0, -0.004, 0, 0), kNone}, 1},
    {"mouthPressLeft", "mouthPressRight", {bumpTerm(0.012, -0.062, 0.018, 0.010, 0, 0, 0, -0.0015), kNone}, 1},
    {"mouthPucker", nullptr, {bumpTerm(0, -0.062, 0.028, 0.016, 0, 0, 0, 0.005, -0.25), kNone}, 1},
    {"mouthRollLower", nullptr, {bumpTerm(0, -0.069, 0.022, 0.008, 0, 0.001, 0, -0.003), kNone}, 1},
    {"mouthRollUpper", nullptr, {bumpTerm(0, -0.0555, 0.024, 0.007, 0, -0.001, 0, -0.003), kNone}, 1},
    {"mouthShrugLower", nullptr, {bumpTerm(0, -0.078, 0.026, 0.020, 0, 0.003, 0, 0.002), kNone}, 1},
    {"mouthShrugUpper", nullptr, {bumpTerm(0, -0.054, 0.026, 0.011, 0, 0.002, 0, 0), kNone}, 1},
    {"mouthSmileLeft", "mouthSmileRight", {bumpTerm(0.024, -0.062, 0.016, 0.014, 0.003, 0.005, 0, -0.001), kNone}, 1},
    {"mouthStretchLeft", "mouthStretchRight", {bumpTerm(0.024, -0.063, 0.016, 0.012, 0.005, -0.001, 0, 0), kNone}, 1},
    {"mouthUpperUpLeft", "mouthUpperUpRight", {bumpTerm(0.010, -0.054, 0.014, 0.009, 0, 0.003, 0, 0), kNone}, 1},
    {"noseSneerLeft", "noseSneerRight", {bumpTerm(0.011, -0.022, 0.012, 0.014, 0, 0.003, 0, 0.001), kNone}, 1},
    {"tongueOut", nullptr, {bumpTerm(0, -0.068, 0.016, 0.010, 0, -0.002, 0, 0.008), kNone}, 1},
}};

double regionMask(const Term& t, double x, double y, const glm::dvec3& p) {
    const double eyeY = kEyeY - kHeadCentreY;
    switch (t.region) {
        case Region::Bump: return bump(x, y, t.cx, t.cy, t.rx, t.ry) * frontMask(p.z);
        case Region::Socket: return socket(x, y) * frontMask(p.z);
        case Region::SocketUpper: return socket(x, y) * smoothstep(eyeY - 0.002, eyeY + 0.004, y) * frontMask(p.z);
        case Region::SocketLower: return socket(x, y) * smoothstep(eyeY + 0.002, eyeY - 0.004, y) * frontMask(p.z);
        case Region::Jaw: return jawMask(p);
    }
    return 0.0;
}

// A shape's delta for the left-side definition at p (p may be mirrored by the caller). "Along
// the normal" is along the head ellipsoid's outward direction, the one the features were
// displaced along, so a blink refills the socket it came from (vertex normals inside a socket
// point sideways).
glm::dvec3 shapeDelta(const Shape& s, const glm::dvec3& p) {
    const double x = p.x, y = p.y - kHeadCentreY;
    const glm::dvec3 n = headOutward(p);
    glm::dvec3 d(0.0);
    for (int i = 0; i < s.termCount; ++i) {
        const Term& t = s.terms[static_cast<std::size_t>(i)];
        const double m = regionMask(t, x, y, p);
        if (m == 0.0) continue;
        d += m * (glm::dvec3(t.dx + t.pull * x, t.dy, t.dz) + t.dn * n);
    }
    return d;
}

// Left shapes move only x > 0 (exactly zero delta for x <= 0); their Right mirrors only x < 0;
// symmetric shapes are the left definition mirrored onto x < 0.
void buildTargets(Primitive& prim) {
    const std::size_t n = prim.positions.size();
    prim.targets.assign(kFacsCount, MorphTarget{});
    std::array<bool, kFacsCount> done{};
    for (const Shape& s : kShapes) {
        const int li = facsIndex(s.left);
        const int ri = s.right ? facsIndex(s.right) : -1;
        if (li < 0 || (s.right && ri < 0)) throw std::logic_error("builtin:human: unknown FACS shape name");
        std::vector<glm::vec3> left(n), right(s.right ? n : 0);
        for (std::size_t v = 0; v < n; ++v) {
            const glm::dvec3 p(prim.positions[v]);
            const glm::dvec3 mp(-p.x, p.y, p.z);
            const double sideL = smoothstep(0.0, 0.005, p.x), sideR = smoothstep(0.0, 0.005, -p.x);
            if (s.right) {
                // Left: the definition where x > 0; Right: the definition at the mirror image.
                if (sideL > 0.0) left[v] = glm::vec3(sideL * shapeDelta(s, p));
                if (sideR > 0.0) {
                    glm::dvec3 d = sideR * shapeDelta(s, mp);
                    d.x = -d.x;
                    right[v] = glm::vec3(d);
                }
            } else if (p.x >= 0.0) {
                left[v] = glm::vec3(shapeDelta(s, p));
            } else {
                glm::dvec3 d = shapeDelta(s, mp);
                d.x = -d.x;
                left[v] = glm::vec3(d);
            }
        }
        prim.targets[static_cast<std::size_t>(li)].positions = std::move(left);
        done[static_cast<std::size_t>(li)] = true;
        if (s.right) {
            prim.targets[static_cast<std::size_t>(ri)].positions = std::move(right);
            done[static_cast<std::size_t>(ri)] = true;
        }
    }
    for (bool d : done)
        if (!d) throw std::logic_error("builtin:human: a FACS target has no shape");
}

}  // namespace

double eyeCentreZ() {
    // The undisplaced head ellipsoid in front of the eye: z = zc + az·sqrt(1 - (x/ax)² - (y/ay)²),
    // with az ≈ 0.097 at the face (0.1005 - 0.0035·sin φ, sin φ ≈ 1 there).
    const double ex = kEyeX / kHeadHalfWidth, ey = (kEyeY - kHeadCentreY) / kHeadHalfHeight;
    return kHeadCentreZ + 0.097 * std::sqrt(1.0 - ex * ex - ey * ey) - 0.0035 - kEyeRadius;
}

glm::dvec3 basePoint(double row, double column) {
    double cx, sz;
    columnDirection(column, cx, sz);
    return basePointDir(row, cx, sz);
}

FaceMasks faceMasks(const glm::dvec3& p) {
    FaceMasks m;
    const double x = p.x, ax = std::abs(p.x), y = p.y - kHeadCentreY;
    const double fr = frontMask(p.z) * smoothstep(1.46, 1.50, p.y);
    m.face = fr;
    const double upper = bump(x, y, 0.0, -0.0555, 0.025, 0.0065), lower = bump(x, y, 0.0, -0.0690, 0.022, 0.0075);
    m.lips = fr * det::clamp01(1.6 * (upper + lower));
    const double socketCrease = socket(ax, y) * (1.0 - plateau(ax, y, kEyeX, kEyeY - kHeadCentreY, 0.013, 0.005, 0.5));
    const double noseWing = bump(ax, y, 0.019, -0.036, 0.006, 0.007);
    double crease = 0.6 * socket(ax, y) + 0.4 * socketCrease + 0.6 * noseWing + 0.8 * mouthGroove(x, y);
    crease *= fr;
    const double side = smoothstep(0.05, 0.07, ax);
    crease += 0.5 * side * bump(y, p.z, -0.008, -0.012, 0.016, 0.008);
    m.crease = det::clamp01(crease);
    m.brows = fr * bump(ax, y, 0.033, 0.027, 0.026, 0.006);
    m.forehead = fr * bump(x, y, 0.0, 0.062, 0.055, 0.022);
    return m;
}

std::vector<glm::vec3> computeNormals(const std::vector<glm::vec3>& positions, const std::vector<std::uint32_t>& indices,
                                      const std::vector<std::uint32_t>& weld) {
    std::vector<glm::dvec3> sum(positions.size(), glm::dvec3(0.0));
    const auto rep = [&](std::uint32_t i) { return weld.empty() ? i : weld[i]; };
    // The cross product of two edges is twice the area times the face normal: area weighting.
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const glm::dvec3 a(positions[indices[t]]), b(positions[indices[t + 1]]), c(positions[indices[t + 2]]);
        const glm::dvec3 fn = glm::cross(b - a, c - a);
        for (int k = 0; k < 3; ++k) sum[rep(indices[t + static_cast<std::size_t>(k)])] += fn;
    }
    std::vector<glm::vec3> out(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const glm::dvec3 s = sum[rep(static_cast<std::uint32_t>(i))];
        const double len = std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
        out[i] = len > 0.0 ? glm::vec3(s / len) : glm::vec3(0.0f, 1.0f, 0.0f);
    }
    return out;
}

std::vector<glm::vec4> computeTangents(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                                       const std::vector<glm::vec2>& uv, const std::vector<std::uint32_t>& indices) {
    std::vector<glm::dvec3> tan(positions.size(), glm::dvec3(0.0)), bit(positions.size(), glm::dvec3(0.0));
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const std::uint32_t i0 = indices[t], i1 = indices[t + 1], i2 = indices[t + 2];
        const glm::dvec3 p0(positions[i0]);
        const glm::dvec3 e1 = glm::dvec3(positions[i1]) - p0, e2 = glm::dvec3(positions[i2]) - p0;
        // t = 1 - v: the image's up direction (glTF normal maps are authored with +Y up).
        const double s1 = double(uv[i1].x) - uv[i0].x, t1 = -(double(uv[i1].y) - uv[i0].y);
        const double s2 = double(uv[i2].x) - uv[i0].x, t2 = -(double(uv[i2].y) - uv[i0].y);
        const double r = s1 * t2 - s2 * t1;
        if (r == 0.0) continue;
        const glm::dvec3 tt = (e1 * t2 - e2 * t1) / r, bb = (e2 * s1 - e1 * s2) / r;
        for (std::uint32_t i : {i0, i1, i2}) {
            tan[i] += tt;
            bit[i] += bb;
        }
    }
    std::vector<glm::vec4> out(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const glm::dvec3 n(normals[i]);
        glm::dvec3 t = tan[i] - n * glm::dot(n, tan[i]);
        double len = std::sqrt(glm::dot(t, t));
        double w = 1.0;
        if (len < 1e-12) {
            t = std::abs(n.x) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
            t -= n * glm::dot(n, t);
            len = std::sqrt(glm::dot(t, t));
        } else if (glm::dot(glm::cross(n, t), bit[i]) < 0.0) {
            w = -1.0;
        }
        out[i] = glm::vec4(glm::vec3(t / len), static_cast<float>(w));
    }
    return out;
}

Primitive buildBust() {
    constexpr int kStride = kColumns + 1;
    const std::size_t count = static_cast<std::size_t>(kStride) * (kRows + 1);
    Primitive prim;
    prim.positions.resize(count);
    prim.uv0.resize(count);
    prim.joints.resize(count);
    prim.weights.resize(count);
    std::vector<std::uint32_t> weld(count);

    // Column directions once; the seam column repeats column 0 exactly (no crack).
    std::vector<double> cx(kStride), sz(kStride);
    for (int c = 0; c < kColumns; ++c) columnDirection(c, cx[static_cast<std::size_t>(c)], sz[static_cast<std::size_t>(c)]);
    cx[kColumns] = cx[0];
    sz[kColumns] = sz[0];

    // Displaced positions, UVs, skin weights.
    for (int r = 0; r <= kRows; ++r) {
        for (int c = 0; c <= kColumns; ++c) {
            const std::size_t i = static_cast<std::size_t>(r) * kStride + static_cast<std::size_t>(c);
            const glm::dvec3 base = basePointDir(r, cx[static_cast<std::size_t>(c)], sz[static_cast<std::size_t>(c)]);
            const glm::dvec3 p = base + headOutward(base) * faceDisplacement(base);
            prim.positions[i] = glm::vec3(p);
            prim.uv0[i] = glm::vec2(static_cast<float>(double(c) / kColumns), static_cast<float>(double(r) / kRows));
            skinWeights(p, prim.joints[i], prim.weights[i]);
            weld[i] = r == 0 ? 0u : static_cast<std::uint32_t>(c == kColumns ? i - kColumns : i);
        }
    }

    // Two counter-clockwise (outward) triangles per quad; row 0's quads are triangles at the pole.
    prim.indices.reserve(static_cast<std::size_t>(6) * kColumns * kRows);
    for (int r = 0; r < kRows; ++r) {
        for (int c = 0; c < kColumns; ++c) {
            const auto idx = [&](int rr, int cc) { return static_cast<std::uint32_t>(rr * kStride + cc); };
            const std::uint32_t v00 = idx(r, c), v01 = idx(r, c + 1), v10 = idx(r + 1, c), v11 = idx(r + 1, c + 1);
            if (r > 0) prim.indices.insert(prim.indices.end(), {v00, v01, v11});
            prim.indices.insert(prim.indices.end(), {v00, v11, v10});
        }
    }

    prim.normals = computeNormals(prim.positions, prim.indices, weld);
    prim.tangents = computeTangents(prim.positions, prim.normals, prim.uv0, prim.indices);
    buildTargets(prim);
    return prim;
}

}  // namespace ohref::ref::human
