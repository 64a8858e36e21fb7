#include "backends/gles/probe.h"

#include "backends/gles/gl_util.h"
#include "backends/gles/shaders.h"
#include "ref/io/error.h"
#include "ref/io/json_reader.h"
#include "shading/color.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

namespace ohref::gles {

const float kProbeHalfValues[16] = {
    std::bit_cast<float>(0x3F801400u), std::bit_cast<float>(0x3F801000u), std::bit_cast<float>(0x3F803000u),
    std::bit_cast<float>(0xBF801400u), 65519.0f, 65520.0f, 65535.0f, 65536.0f, 1e6f,
    std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(), 0x1p-24f,
    std::bit_cast<float>(0x3727C5ACu), 0x3p-26f, -1e6f, std::bit_cast<float>(0x3F3A193Au)};
const float kProbeUnormValues[8] = {
    std::bit_cast<float>(0x3EC99663u), std::bit_cast<float>(0x3EC9FD30u), std::bit_cast<float>(0x3EC9C9CAu),
    std::bit_cast<float>(0x3CF0F0F1u), std::bit_cast<float>(0x3F494949u), std::bit_cast<float>(0x3B008081u),
    std::bit_cast<float>(0x3E4CCCCDu), 1.0f};

namespace {

using Json = ref::JsonReader::Json;

constexpr int kGrid = 8;  // the geometry tests' target, 8×8

// A colour target of its own (no LINEAR filtering needed), with an optional DEPTH_COMPONENT24.
struct ProbeTarget {
    Texture colour, depth;
    Framebuffer fbo;
    int width = 0, height = 0;
};

ProbeTarget makeProbeTarget(int w, int h, GLenum internalFormat, GLenum format, GLenum type, bool withDepth) {
    ProbeTarget t;
    t.width = w;
    t.height = h;
    t.colour = makeTexture();
    glBindTexture(GL_TEXTURE_2D, t.colour.id());
    glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internalFormat), w, h, 0, format, type, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    GLuint fbo = 0;
    glGenFramebuffers(1, &fbo);
    t.fbo = Framebuffer(fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.colour.id(), 0);
    if (withDepth) {
        t.depth = makeTexture();
        glBindTexture(GL_TEXTURE_2D, t.depth.id());
        glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, w, h, 0, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, t.depth.id(), 0);
    }
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw GlError("probe: an incomplete framebuffer");
    glViewport(0, 0, w, h);
    checkGl("probe target");
    return t;
}

std::vector<float> readFloats(const ProbeTarget& t) {  // RGBA, GL rows
    std::vector<float> v(static_cast<std::size_t>(t.width) * t.height * 4);
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo.id());
    glReadPixels(0, 0, t.width, t.height, GL_RGBA, GL_FLOAT, v.data());
    checkGl("probe read-back (float)");
    return v;
}

std::vector<std::uint8_t> readBytes(const ProbeTarget& t) {
    std::vector<std::uint8_t> v(static_cast<std::size_t>(t.width) * t.height * 4);
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo.id());
    glReadPixels(0, 0, t.width, t.height, GL_RGBA, GL_UNSIGNED_BYTE, v.data());
    checkGl("probe read-back (bytes)");
    return v;
}

std::vector<float> channelR(const std::vector<float>& rgba) {
    std::vector<float> r(rgba.size() / 4);
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = rgba[4 * i];
    return r;
}

void drawArrays(int count) {
    static GLuint vao = 0;  // attribute-less, as drawFullscreen
    if (!vao) glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glDrawArrays(GL_TRIANGLES, 0, count);
}

Texture makeTwoTexelTexture(GLenum internalFormat, GLenum format, GLenum type, const void* texels, GLenum filter, int width) {
    Texture t = makeTexture();
    glBindTexture(GL_TEXTURE_2D, t.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internalFormat), width, 1, 0, format, type, texels);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, static_cast<GLint>(filter));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, static_cast<GLint>(filter));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    checkGl("probe texture");
    return t;
}

std::vector<float> sampleTest(const Program& program, GLuint texture, int test) {
    ProbeTarget t = makeProbeTarget(256, 1, GL_RGBA32F, GL_RGBA, GL_FLOAT, false);
    program.use();
    program.set("u_test", test);
    program.bindTexture("u_texture", 0, GL_TEXTURE_2D, texture);
    drawFullscreen();
    return channelR(readFloats(t));
}

bool hasExtension(const char* name) {
    GLint n = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint i = 0; i < n; ++i)
        if (std::string(reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)))) == name) return true;
    return false;
}

}  // namespace

ProbeReadback runProbe() {
    ProbeReadback p;
    p.renderer = std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + " / " +
                 reinterpret_cast<const char*>(glGetString(GL_VERSION));
    glGetIntegerv(GL_SUBPIXEL_BITS, &p.subPixelBitsQuery);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);

    const Program store("probe_store", shaders::kFullscreenVertex, shaders::kProbeStoreFragment);
    {
        ProbeTarget t = makeProbeTarget(16, 1, GL_RGBA16F, GL_RGBA, GL_HALF_FLOAT, false);
        store.use();
        store.set("u_test", 0);
        drawFullscreen();
        p.halfStore = channelR(readFloats(t));
    }
    {
        ProbeTarget t = makeProbeTarget(8, 1, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, false);
        store.use();
        store.set("u_test", 1);
        drawFullscreen();
        const std::vector<std::uint8_t> b = readBytes(t);
        for (int i = 0; i < 8; ++i) p.unorm8Store.push_back(b[4 * i]);
    }

    const Program geometry("probe_geometry", shaders::kProbeGeometryVertex, shaders::kProbeGeometryFragment);
    {
        ProbeTarget t = makeProbeTarget(kGrid, kGrid, GL_RGBA32F, GL_RGBA, GL_FLOAT, false);
        glClearColor(0, 0, 0, 0);
        glClear(GL_COLOR_BUFFER_BIT);
        geometry.use();
        geometry.set("u_test", 0);
        drawArrays(36);
        const std::vector<float> v = readFloats(t);
        for (int row = 0; row < 6; ++row) p.coverage.push_back(v[4 * (row * kGrid) + 3] == 1.0f ? 1 : 0);
    }
    {
        ProbeTarget t = makeProbeTarget(kGrid, kGrid, GL_RGBA32F, GL_RGBA, GL_FLOAT, false);
        glClearColor(0, 0, 0, 0);
        glClear(GL_COLOR_BUFFER_BIT);
        geometry.use();
        geometry.set("u_test", 1);
        drawArrays(3);
        const std::vector<float> v = readFloats(t);
        for (int i = 0; i < kGrid * kGrid; ++i) {
            const bool covered = v[4 * i + 3] == 1.0f;
            p.interpolation.push_back(covered ? v[4 * i] : std::numeric_limits<float>::quiet_NaN());
            p.interpolation.push_back(covered ? v[4 * i + 1] : std::numeric_limits<float>::quiet_NaN());
        }
    }
    {
        const Program depth("probe_depth", shaders::kProbeGeometryVertex, shaders::kProbeDepthFragment);
        ProbeTarget t = makeProbeTarget(8, 1, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, true);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glClearColor(0, 0, 0, 0);
        glClearDepthf(1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        depth.use();
        depth.set("u_test", 2);
        for (int pass = 0; pass < 2; ++pass) {
            depth.set("u_pass", pass);
            drawArrays(6);
        }
        glDisable(GL_DEPTH_TEST);
        const std::vector<std::uint8_t> b = readBytes(t);
        for (int i = 0; i < 8; ++i) p.depthColumns.push_back(b[4 * i] == 255 ? 1 : 0);
    }

    const Program sample("probe_sample", shaders::kFullscreenVertex, shaders::kProbeSampleFragment);
    {
        const std::uint8_t rgba8[8] = {0, 0, 0, 255, 255, 255, 255, 255};
        const Texture t8 = makeTwoTexelTexture(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, rgba8, GL_LINEAR, 2);
        p.filterRgba8 = sampleTest(sample, t8.id(), 0);
        const float rgba32[8] = {0, 0, 0, 1, 1, 1, 1, 1};
        const Texture t16 = makeTwoTexelTexture(GL_RGBA16F, GL_RGBA, GL_FLOAT, rgba32, GL_LINEAR, 2);
        p.filterRgba16f = sampleTest(sample, t16.id(), 0);
        if (hasExtension("GL_OES_texture_float_linear")) {
            const Texture t32 = makeTwoTexelTexture(GL_RGBA32F, GL_RGBA, GL_FLOAT, rgba32, GL_LINEAR, 2);
            p.filterRgba32f = sampleTest(sample, t32.id(), 0);
        }
        std::vector<std::uint8_t> codes(256 * 4);
        for (int i = 0; i < 256; ++i) {
            codes[4 * i] = codes[4 * i + 1] = codes[4 * i + 2] = static_cast<std::uint8_t>(i);
            codes[4 * i + 3] = 255;
        }
        const Texture srgb = makeTwoTexelTexture(GL_SRGB8_ALPHA8, GL_RGBA, GL_UNSIGNED_BYTE, codes.data(), GL_NEAREST, 256);
        p.srgbDecode = sampleTest(sample, srgb.id(), 1);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    checkGl("probe");
    return p;
}

// --- JSON ---------------------------------------------------------------------------------------

namespace {

Json numbers(const std::vector<float>& v) {
    Json a = Json::array();
    for (float f : v) {
        if (std::isnan(f)) a.push_back(nullptr);  // JSON has no NaN: null (not covered, or a NaN read back)
        else if (std::isinf(f)) a.push_back(f > 0 ? "inf" : "-inf");
        else a.push_back(f);
    }
    return a;
}

std::vector<float> readNumbers(const ref::JsonReader& r, const Json& obj, const std::string& key, std::size_t size, bool optional) {
    const Json* x = ref::jsonFind(obj, key);
    if (!x) {
        if (optional) return {};
        r.fail("", "missing required key \"" + key + "\"");
    }
    const std::string ptr = "/" + key;
    const Json& a = r.array(*x, ptr);
    if (a.size() != size && !(optional && a.empty()))
        r.fail(ptr, "expected " + std::to_string(size) + " values, got " + std::to_string(a.size()));
    std::vector<float> out;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Json& v = a[i];
        if (v.is_null()) out.push_back(std::numeric_limits<float>::quiet_NaN());
        else if (v.is_string() && (v == "inf" || v == "-inf"))
            out.push_back(v == "inf" ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity());
        else out.push_back(static_cast<float>(r.number(v, ref::jsonChild(ptr, i))));
    }
    return out;
}

std::vector<int> readInts(const ref::JsonReader& r, const Json& obj, const std::string& key, std::size_t size, int hi) {
    const std::string ptr = "/" + key;
    const Json& a = r.array(r.required(obj, "", key), ptr);
    if (a.size() != size) r.fail(ptr, "expected " + std::to_string(size) + " values, got " + std::to_string(a.size()));
    std::vector<int> out;
    for (std::size_t i = 0; i < a.size(); ++i) out.push_back(r.integerIn(a[i], ref::jsonChild(ptr, i), 0, hi));
    return out;
}

}  // namespace

std::string probeToJson(const ProbeReadback& p) {
    Json j = Json::object();
    j["renderer"] = p.renderer;
    j["subPixelBitsQuery"] = p.subPixelBitsQuery;
    j["halfStore"] = numbers(p.halfStore);
    j["unorm8Store"] = p.unorm8Store;
    j["coverage"] = p.coverage;
    j["interpolation"] = numbers(p.interpolation);
    j["depthColumns"] = p.depthColumns;
    j["filterRgba8"] = numbers(p.filterRgba8);
    j["filterRgba16f"] = numbers(p.filterRgba16f);
    j["filterRgba32f"] = numbers(p.filterRgba32f);
    j["srgbDecode"] = numbers(p.srgbDecode);
    return j.dump() + "\n";
}

ProbeReadback parseProbe(const std::string& text, const std::string& file) {
    const ref::JsonReader r(file, text);
    const Json& root = r.topObject({"renderer", "subPixelBitsQuery", "halfStore", "unorm8Store", "coverage", "interpolation",
                                    "depthColumns", "filterRgba8", "filterRgba16f", "filterRgba32f", "srgbDecode"});
    ProbeReadback p;
    p.renderer = r.string(r.required(root, "", "renderer"), "/renderer");
    p.subPixelBitsQuery = r.integerIn(r.required(root, "", "subPixelBitsQuery"), "/subPixelBitsQuery", -1, 64);
    p.halfStore = readNumbers(r, root, "halfStore", 16, false);
    p.unorm8Store = readInts(r, root, "unorm8Store", 8, 255);
    p.coverage = readInts(r, root, "coverage", 6, 1);
    p.interpolation = readNumbers(r, root, "interpolation", kGrid * kGrid * 2, false);
    p.depthColumns = readInts(r, root, "depthColumns", 8, 1);
    p.filterRgba8 = readNumbers(r, root, "filterRgba8", 256, true);
    p.filterRgba16f = readNumbers(r, root, "filterRgba16f", 256, true);
    p.filterRgba32f = readNumbers(r, root, "filterRgba32f", 256, true);
    p.srgbDecode = readNumbers(r, root, "srgbDecode", 256, true);
    return p;
}

// --- Classification -----------------------------------------------------------------------------

namespace {

bool sameHalf(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

raster::HalfOverflow overflowOf(float v, const char* what) {
    if (std::isnan(v)) return raster::HalfOverflow::NaN;
    if (std::isinf(v)) return raster::HalfOverflow::Infinity;
    if (std::fabs(v) == 65504.0f) return raster::HalfOverflow::Saturate;
    throw InputError(std::string("probe: ") + what + " stored as " + std::to_string(v) +
                          ", none of ±65504, ±INF or NaN: no store rule ohref can emulate");
}

// The probe's triangle in window coordinates, as the GPU computes them from the vertex shader's
// ndc = window·0.25 − 1 and the viewport transform (ndc + 1)·4, in float.
struct Corner {
    double x, y, z;
};

double snapTo(double w, int bits) { return std::nearbyint(w * (1 << bits)) / (1 << bits); }

// The weight of corner 1 and the window depth at pixel centre (px, py) (GL rows), with the
// corners snapped to `bits` sub-pixel bits (0: not snapped).
void interpolate(const Corner (&c)[3], int bits, double px, double py, double& weight, double& depth) {
    double x[3], y[3];
    for (int i = 0; i < 3; ++i) {
        x[i] = bits ? snapTo(c[i].x, bits) : c[i].x;
        y[i] = bits ? snapTo(c[i].y, bits) : c[i].y;
    }
    const auto edge = [](double ax, double ay, double bx, double by, double qx, double qy) {
        return (bx - ax) * (qy - ay) - (by - ay) * (qx - ax);
    };
    const double area = edge(x[0], y[0], x[1], y[1], x[2], y[2]);
    const double l0 = edge(x[1], y[1], x[2], y[2], px, py) / area;
    const double l1 = edge(x[2], y[2], x[0], y[0], px, py) / area;
    const double l2 = 1.0 - l0 - l1;
    weight = l1;
    depth = l0 * c[0].z + l1 * c[1].z + l2 * c[2].z;
}

struct InterpolationFit {
    double weightError = 0, depthError = 0;
};

InterpolationFit fit(const ProbeReadback& p, int bits) {
    const float cx[3] = {0.2f, 7.7f, 0.45f}, cy[3] = {0.1f, 0.35f, 7.8f}, cz[3] = {-0.8f, 0.8f, 0.0f};
    Corner c[3];
    for (int i = 0; i < 3; ++i) {
        const float nx = cx[i] * 0.25f - 1.0f, ny = cy[i] * 0.25f - 1.0f;
        c[i] = {(nx + 1.0f) * 4.0f, (ny + 1.0f) * 4.0f, cz[i] * 0.5f + 0.5f};
    }
    InterpolationFit f;
    for (int py = 0; py < kGrid; ++py)
        for (int px = 0; px < kGrid; ++px) {
            const float w = p.interpolation[2 * (py * kGrid + px)], z = p.interpolation[2 * (py * kGrid + px) + 1];
            if (std::isnan(w)) continue;
            double mw, mz;
            interpolate(c, bits, px + 0.5, py + 0.5, mw, mz);
            f.weightError = std::max(f.weightError, std::fabs(w - mw));
            f.depthError = std::max(f.depthError, std::fabs(z - mz));
        }
    return f;
}

std::string whichFits(double snapped, double unsnapped) {
    if (snapped < unsnapped / 4) return "snapped";
    if (unsnapped < snapped / 4) return "unsnapped";
    return "either";
}

// Effective bits of a bilinear filter: 256 weights over 1/16 give about 2^b/16 distinct results.
Json filterPrecision(const std::vector<float>& results) {
    if (results.empty()) return "not probed";
    std::set<float> distinct(results.begin(), results.end());
    double maxError = 0;
    for (std::size_t i = 0; i < results.size(); ++i)
        maxError = std::max(maxError, std::fabs(results[i] - (0.25 + static_cast<double>(i) / 4096.0)));
    Json j = Json::object();
    j["distinctOf256"] = distinct.size();
    j["weightBits"] = distinct.size() >= 256 ? Json(">= 12") : Json(std::lround(std::log2(distinct.size() * 16.0)));
    j["maxError"] = maxError;
    return j;
}

}  // namespace

ref::Profile classifyProbe(const ProbeReadback& p, const std::string& name, const std::string& probeName) {
    ref::Profile profile;
    profile.name = name;
    profile.implementation = Json::object();
    profile.implementation["renderer"] = p.renderer;
    profile.implementation["probe"] = probeName;

    // fp16 store: rounding from the first three values, then overflow, INF and subnormals.
    const float one = 1.0f, next = 1.0f + 0x1p-10f, second = 1.0f + 0x1p-9f;
    raster::HalfStore& s = profile.halfStore;
    if (p.halfStore[0] == one && p.halfStore[2] == next) s.rounding = raster::HalfRounding::TowardZero;
    else if (p.halfStore[0] == next && p.halfStore[1] == one && p.halfStore[2] == second) s.rounding = raster::HalfRounding::NearestEven;
    else
        throw InputError("probe: fp16 stores of 1+2^-11+2^-13, 1+2^-11 and 1+2^-10+2^-11 read back as " +
                              std::to_string(p.halfStore[0]) + ", " + std::to_string(p.halfStore[1]) + ", " +
                              std::to_string(p.halfStore[2]) + ": neither toward zero nor to nearest even");
    s.overflow = std::isinf(p.halfStore[7]) && std::isnan(p.halfStore[8]) ? raster::HalfOverflow::InfinityOrNaN
                                                                           : overflowOf(p.halfStore[8], "1e6");
    s.infinity = overflowOf(p.halfStore[9], "+INF");
    s.flushSubnormals = p.halfStore[11] == 0.0f;
    int agree = 0;
    Json disagree = Json::array();
    for (int i = 0; i < 16; ++i) {
        const float emulated = raster::halfBitsToFloat(raster::floatToHalfBits(kProbeHalfValues[i], s));
        if (sameHalf(emulated, p.halfStore[i])) ++agree;
        else disagree.push_back({{"value", kProbeHalfValues[i]}, {"stored", p.halfStore[i]}, {"emulated", emulated}});
    }
    Json& rec = profile.recorded;
    rec["fp16StoreValuesAsEmulated"] = std::to_string(agree) + " of 16";
    if (!disagree.empty()) rec["fp16StoreDifferences"] = disagree;

    // unorm8: x·255 rounded to nearest (exactly, or as the float product x·255 rounds, ties up or
    // to even), or truncated.
    bool nearest = true, productHalfUp = true, productHalfEven = true, truncate = true;
    for (int i = 0; i < 8; ++i) {
        const double x = static_cast<double>(kProbeUnormValues[i]) * 255.0;
        const float product = kProbeUnormValues[i] * 255.0f;
        nearest &= p.unorm8Store[i] == static_cast<int>(std::floor(x + 0.5));
        productHalfUp &= p.unorm8Store[i] == static_cast<int>(std::floor(static_cast<double>(product) + 0.5));
        productHalfEven &= p.unorm8Store[i] == static_cast<int>(std::nearbyint(static_cast<double>(product)));
        truncate &= p.unorm8Store[i] == static_cast<int>(std::floor(x));
    }
    if (productHalfEven && !productHalfUp) profile.unorm8 = raster::Unorm8Rounding::NearestTiesEven;
    rec["unorm8Store"] = {{"rounding", productHalfUp     ? "nearest of the float product x*255, ties up (the reference's)"
                                       : productHalfEven ? "nearest of the float product x*255, ties to even"
                                       : nearest         ? "nearest of the exact x*255"
                                       : truncate        ? "truncate"
                                                         : "other"},
                          {"codes", p.unorm8Store}};

    // Sub-pixel bits: row r is covered when 0.75·2^−(r+4) snaps to 0, i.e. with fewer than r + 4 bits.
    int firstCovered = -1;
    for (int r = 0; r < 6; ++r)
        if (p.coverage[r] && firstCovered < 0) firstCovered = r;
    const int bits = firstCovered < 0 ? 9 : firstCovered + 3;  // rows 0…5 are j = 4…9; bits = j − 1
    rec["subPixelBits"] = {{"measured", firstCovered < 0 ? Json(">= 9") : Json(bits)}, {"queried", p.subPixelBitsQuery}};
    profile.subPixelBits = std::clamp(bits, 4, 8);

    // Interpolation from snapped or unsnapped corners.
    const InterpolationFit snapped = fit(p, profile.subPixelBits), unsnapped = fit(p, 0);
    rec["attributeInterpolation"] = {{"from", whichFits(snapped.weightError, unsnapped.weightError)},
                                     {"maxErrorSnapped", snapped.weightError},
                                     {"maxErrorUnsnapped", unsnapped.weightError}};
    rec["depthInterpolation"] = {{"from", whichFits(snapped.depthError, unsnapped.depthError)},
                                 {"maxErrorSnapped", snapped.depthError},
                                 {"maxErrorUnsnapped", unsnapped.depthError}};

    // Depth storage: two depths 2⁻²⁷ apart near 2⁻⁵ are one code of 24 bits in most columns.
    const int apart = static_cast<int>(std::count(p.depthColumns.begin(), p.depthColumns.end(), 1));
    if (apart == 8) profile.depth = raster::DepthStorage::Float32;
    rec["depth24Storage"] = {{"storedAs", apart == 8 ? "float32" : apart <= 2 ? "unorm24" : "unknown"},
                             {"columnsApartOf8", apart}};

    rec["filterRgba8"] = filterPrecision(p.filterRgba8);
    rec["filterRgba16f"] = filterPrecision(p.filterRgba16f);
    rec["filterRgba32f"] = filterPrecision(p.filterRgba32f);

    // sRGB decode against the exact table ohref uses.
    if (p.srgbDecode.empty()) {
        rec["srgbDecode"] = "not probed";
    } else {
        int exact = 0;
        double maxError = 0;
        for (int i = 0; i < 256; ++i) {
            const float reference = shading::srgb8ToLinear(static_cast<std::uint8_t>(i));
            exact += p.srgbDecode[i] == reference ? 1 : 0;
            maxError = std::max(maxError, std::fabs(static_cast<double>(p.srgbDecode[i]) - reference));
        }
        rec["srgbDecode"] = {{"exactOf256", exact}, {"maxError", maxError}};
    }
    rec["notProbed"] = "texture LOD selection (derivatives, LOD precision), BC5 decode precision";
    return profile;
}

std::string describeProbe(const ProbeReadback& p, const ref::Profile& profile) {
    std::string out = "probe of " + p.renderer + ":\n";
    out += ref::profileToJson(profile);
    return out;
}

}  // namespace ohref::gles
