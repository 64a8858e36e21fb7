#include "ref/verify/diff.h"

#include "post/tonemap.h"
#include "raster/formats.h"
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/image_library.h"
#include "ref/io/input_file.h"
#include "ref/io/exr_header_check.h"
#include "ref/io/json_reader.h"
#include "ref/io/text.h"
#include "ref/verify/flip.h"
#include "ref/io/output.h"
#include "ref/frame/pass_table.h"
#include "raster/parallel.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputPart.h>
#include <OpenEXR/ImfMultiPartInputFile.h>
#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <tuple>

namespace ohref::ref {

namespace {

// R G B A Y first, then any other channel in name order.
int channelRank(const std::string& c) {
    static const std::array<const char*, 5> order{"R", "G", "B", "A", "Y"};
    for (std::size_t i = 0; i < order.size(); ++i)
        if (c == order[i]) return static_cast<int>(i);
    return 5;
}

// Reads every channel of one part into layers grouped by the prefix before the last '.'.
void readExrPart(const std::string& path, Imf::MultiPartInputFile& file, int partIndex, ImageFile& out) {
    Imf::InputPart part(file, partIndex);
    const Imath::Box2i window = part.header().dataWindow();
    const int width = window.max.x - window.min.x + 1, height = window.max.y - window.min.y + 1;
    // layer → (channel suffix, type, the channel's name in the file)
    std::map<std::string, std::vector<std::tuple<std::string, Imf::PixelType, std::string>>> groups;
    for (auto it = part.header().channels().begin(); it != part.header().channels().end(); ++it) {
        const std::string full = it.name();
        const std::size_t dot = full.rfind('.');
        const std::string layer = dot == std::string::npos ? full : full.substr(0, dot);
        const std::string channel = dot == std::string::npos ? "Y" : full.substr(dot + 1);
        groups[layer].emplace_back(channel, it.channel().type, full);
    }
    const std::size_t n = static_cast<std::size_t>(width) * height;
    for (auto& [name, chans] : groups) {
        std::stable_sort(chans.begin(), chans.end(), [](const auto& a, const auto& b) {
            const int ra = channelRank(std::get<0>(a)), rb = channelRank(std::get<0>(b));
            return ra != rb ? ra < rb : std::get<0>(a) < std::get<0>(b);
        });
        // Each channel into its own plane in its file type (exact), then interleaved as double.
        std::vector<std::vector<std::uint32_t>> planes(chans.size(), std::vector<std::uint32_t>(n));
        Imf::FrameBuffer frameBuffer;
        for (std::size_t c = 0; c < chans.size(); ++c) {
            const std::string full = std::get<2>(chans[c]);
            const std::size_t bytes = std::get<1>(chans[c]) == Imf::HALF ? 2 : 4;
            frameBuffer.insert(full, Imf::Slice::Make(std::get<1>(chans[c]), reinterpret_cast<char*>(planes[c].data()), window,
                                                      bytes, bytes * static_cast<std::size_t>(width)));
        }
        try {
            part.setFrameBuffer(frameBuffer);
            part.readPixels(window.min.y, window.max.y);
        } catch (const std::exception& e) {
            throw InputError(path + ": cannot read layer " + name + ": " + e.what());
        }
        ImageLayer layer{name, width, height, {}, {}, std::vector<double>(n * chans.size()),
                          std::vector<std::uint16_t>(n * chans.size(), 0)};
        for (std::size_t c = 0; c < chans.size(); ++c) {
            layer.channels.push_back(std::get<0>(chans[c]));
            layer.isHalf.push_back(std::get<1>(chans[c]) == Imf::HALF);
            const auto* half = reinterpret_cast<const std::uint16_t*>(planes[c].data());
            const auto* f32 = reinterpret_cast<const float*>(planes[c].data());
            for (std::size_t i = 0; i < n; ++i) {
                double& v = layer.values[i * chans.size() + c];
                switch (std::get<1>(chans[c])) {
                    case Imf::HALF:
                        layer.halfBits[i * chans.size() + c] = half[i];
                        v = raster::halfBitsToFloat(half[i]);
                        break;
                    case Imf::FLOAT: v = f32[i]; break;
                    default: v = planes[c][i]; break;  // UINT: exact in double
                }
            }
        }
        out.layers.push_back(std::move(layer));
    }
}

ImageFile loadExr(const std::string& path) {
    ImageFile image{path, true, {}};
    checkExrHeaders(path);
    try {
        Imf::MultiPartInputFile file(path.c_str());
        for (int p = 0; p < file.parts(); ++p) readExrPart(path, file, p, image);
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot read: " + e.what());
    }
    return image;
}

// PNG, JPEG, ...: one layer "image", values as OpenImageIO normalises them (code/max), read
// through the image plugin (ref/io/image_library.h).
ImageFile loadOther(const std::string& path) {
    const ImageReadResult read = imageLibrary().readImage(path, ImageReadRequest{});
    if (read.status != ImageReadStatus::Ok) throw InputError(path + ": cannot read: " + read.error);
    const ImageFileInfo& spec = read.info;
    const std::vector<float>& data = read.floats;
    ImageLayer layer{"image", spec.width, spec.height, {}, {}, std::vector<double>(data.begin(), data.end()),
                      std::vector<std::uint16_t>(data.size(), 0)};
    for (int c = 0; c < spec.channels; ++c) {
        layer.channels.push_back(spec.channels == 1 ? "Y" : spec.channelNames[c]);
        layer.isHalf.push_back(false);
    }
    layer.eightBit = spec.eightBit;
    return ImageFile{path, false, {std::move(layer)}};
}

}  // namespace

std::array<int, 3> rgbIndices(const ImageLayer& l) {
    std::array<int, 3> idx{-1, -1, -1};
    for (std::size_t c = 0; c < l.channels.size(); ++c)
        for (int k = 0; k < 3; ++k)
            if (l.channels[c] == std::array<const char*, 3>{"R", "G", "B"}[k]) idx[k] = static_cast<int>(c);
    return idx;
}

ImageFile loadImageFile(const std::string& path) {
    // A regular file (not a FIFO, device or folder) within its limit, before it is opened.
    checkInputFile(path, kMaxExrInputBytes, "an EXR input");
    if (isExrFile(path)) return loadExr(path);
    checkInputFile(path, kMaxImageInputBytes, "an image input");
    return loadOther(path);
}

namespace {

using Tolerance = LayerTolerance;

// Applies the keys of one tolerance object (at `pointer`) over `t`.
void applyTolerance(const JsonReader& r, const std::string& pointer, const JsonReader::Json& j, Tolerance& t) {
    r.object(j, pointer, {"fail", "warn", "ulp", "shift", "allowedFailShare", "raw", "allowMissing"});
    for (const auto& [key, v] : j.items()) {
        const std::string at = jsonChild(pointer, key);
        if (key == "fail") t.fail = r.numberAtLeast(v, at, 0.0);
        else if (key == "warn") t.warn = r.numberAtLeast(v, at, 0.0);
        else if (key == "allowedFailShare") t.allowedFailShare = r.numberAtLeast(v, at, 0.0);
        else if (key == "ulp") t.ulp = r.integerIn(v, at, 0, 1000000);
        else if (key == "shift") t.shift = r.integerIn(v, at, 0, 1000000);
        else if (key == "raw") t.raw = r.boolean(v, at);
        else t.allowMissing = r.boolean(v, at);
    }
}

// The tolerance of every layer: options, then the file's "default", then its "layers"/<name>.
class Tolerances {
  public:
    explicit Tolerances(const DiffOptions& o)
        : base_{o.fail, o.warn, o.allowedFailShare, o.ulp, o.shift, o.raw, o.allowMissing} {
        if (o.tolerancesFile.empty()) return;
        reader_.emplace(JsonReader::fromFile(o.tolerancesFile));
        const JsonReader& r = *reader_;
        if (!r.root().is_object()) r.fail("", "expected an object with \"default\" and/or \"layers\"");
        const JsonReader::Json& j = r.object(r.root(), "", {"default", "layers"});
        if (const JsonReader::Json* v = jsonFind(j, "default")) applyTolerance(r, "/default", *v, base_);
        if (const JsonReader::Json* v = jsonFind(j, "layers")) {
            if (!v->is_object()) r.fail("/layers", "expected an object of layer names, got " + jsonCompact(*v));
            layers_ = *v;
        }
        // Check every layer entry now, so a typo fails even when that layer is not compared.
        for (const auto& [name, v] : layers_.items()) {
            Tolerance scratch = base_;
            applyTolerance(r, jsonChild("/layers", name), v, scratch);
        }
    }
    Tolerance forLayer(const std::string& layer) const {
        Tolerance t = base_;
        if (const JsonReader::Json* v = jsonFind(layers_, layer)) applyTolerance(*reader_, jsonChild("/layers", layer), *v, t);
        return t;
    }
    // The layer names of the file's "layers", in the file's order.
    std::vector<std::string> layerNames() const {
        std::vector<std::string> names;
        for (const auto& [name, v] : layers_.items()) names.push_back(name);
        return names;
    }

  private:
    Tolerance base_;
    std::optional<JsonReader> reader_;  // the file's reader, for the file name in messages
    JsonReader::Json layers_ = JsonReader::Json::object();
};

void checkOptions(const DiffOptions& o) {
    if (o.ulp < 0) throw InputError("--ulp: expected an integer >= 0, got " + std::to_string(o.ulp));
    if (o.shift < 0) throw InputError("--shift: expected an integer >= 0, got " + std::to_string(o.shift));
    if (!(o.fail >= 0) && !std::isnan(o.fail)) throw InputError("--fail: expected a number >= 0");
    if (!(o.warn >= 0) && !std::isnan(o.warn)) throw InputError("--warn: expected a number >= 0");
    if (!(o.allowedFailShare >= 0 && o.allowedFailShare <= 1))
        throw InputError("--allowed-fail-share: expected a share in [0, 1]");
    if (!(o.flipPpd > 0)) throw InputError("--flip-ppd: expected a number > 0");
}

std::string listNames(const ImageFile& image) {
    std::vector<std::string> names;
    for (const ImageLayer& l : image.layers) names.push_back(l.name);
    return joinNames(names);
}

const ImageLayer* findLayer(const ImageFile& image, const std::string& name) {
    if (!image.isExr) return &image.layers.front();  // a PNG's one layer answers to any name
    for (const ImageLayer& l : image.layers)
        if (l.name == name) return &l;
    return nullptr;
}

// Which layers are compared and which are absent from one side (docs/diff.md "Which layers must
// be there").
struct LayerPlan {
    std::vector<std::string> compared;  // in the test file's order (chosen: in the order given)
    std::vector<std::string> missing;   // of the reference (or chosen), absent from the test
    std::vector<std::string> testOnly;  // in the test only
};

LayerPlan planLayers(const DiffOptions& o, const ImageFile& test, const ImageFile& ref) {
    if (ref.layers.empty()) throw InputError(ref.path + ": the reference has no layer to compare with");
    const bool all = o.layers.empty() || std::find(o.layers.begin(), o.layers.end(), "all") != o.layers.end();
    LayerPlan plan;
    if (!all) {
        // Asking the reference for a layer it lacks is a wrong command (trouble); the test
        // lacking a chosen layer is the test's failure.
        for (const std::string& name : o.layers) {
            if (!findLayer(ref, name))
                throw InputError(ref.path + ": the reference has no layer '" + name + "' (available: " + listNames(ref) + ")");
            (findLayer(test, name) ? plan.compared : plan.missing).push_back(name);
        }
        return plan;
    }
    if (!test.isExr && !ref.isExr) return {{"image"}, {}, {}};
    const ImageFile& exr = test.isExr ? test : ref;
    if (!test.isExr || !ref.isExr) {
        // One side is a plain image: it stands for the EXR's final image (or its only layer).
        const std::string final(bufferName(BufferId::Final));
        if (findLayer(exr, final)) return {{final}, {}, {}};
        if (exr.layers.size() == 1) return {{exr.layers.front().name}, {}, {}};
        if (test.isExr) return {{}, {final}, {}};  // the reference image is a final image the test lacks
        throw InputError(exr.path + ": has no layer '" + final + "'; name the layer to compare with --layer (available: " +
                         listNames(exr) + ")");
    }
    for (const ImageLayer& l : test.layers) (findLayer(ref, l.name) ? plan.compared : plan.testOnly).push_back(l.name);
    for (const ImageLayer& l : ref.layers)
        if (!findLayer(test, l.name)) plan.missing.push_back(l.name);
    return plan;
}

// The frame's RGBA8 buffers (ldr_tonemap, ldr_fxaa, final).
bool isLdrName(const std::string& name) {
    const std::optional<BufferId> id = findBufferId(name);
    return id && bufferRow(*id).format == BufferFormat::Rgba8;
}


// The values compared: HDR colour through post/tonemap's ACESFilm and gamma in float32, as the
// pipeline computes them before the unorm8 store (which is left out: it would hide small errors).
// LDR buffers of an EXR (HALF of code/255, ref/io/output.h) are compared as their codes, and a
// difference is |code − code'|/255, so one code is exactly 1.0/255 apart (the halfs' own rounding
// would add up to 2⁻¹¹, and code/255 − code'/255 in double is not exactly 1.0/255 either).
std::vector<double> comparedValues(const ImageLayer& l, bool tonemapped, bool ldrCodes) {
    if (ldrCodes) {
        std::vector<double> v = l.values;
        for (double& x : v)
            if (std::isfinite(x)) x = std::round(x * 255.0);
        return v;
    }
    if (!tonemapped) return l.values;
    std::vector<double> v = l.values;
    const std::array<int, 3> rgb = rgbIndices(l);
    const std::size_t nc = l.channels.size();
    for (std::size_t i = 0; i < v.size() / nc; ++i) {
        glm::vec3 c = post::ACESFilm(glm::vec3(static_cast<float>(v[i * nc + rgb[0]]), static_cast<float>(v[i * nc + rgb[1]]),
                                               static_cast<float>(v[i * nc + rgb[2]])));
        for (int k = 0; k < 3; ++k) v[i * nc + rgb[k]] = std::pow(c[k], post::kDisplayGammaExponent);
    }
    return v;
}

// Half bits as ordered integers: adjacent representable halfs differ by 1, −0 = +0 = 0.
int orderedHalf(std::uint16_t bits) { return (bits & 0x8000) ? -static_cast<int>(bits & 0x7fff) : static_cast<int>(bits); }
bool isHalfNan(std::uint16_t bits) { return (bits & 0x7c00) == 0x7c00 && (bits & 0x03ff) != 0; }

double absDiff(double a, double b) {
    if (a == b || (std::isnan(a) && std::isnan(b))) return 0.0;
    const double d = std::abs(a - b);
    return std::isnan(d) ? std::numeric_limits<double>::infinity() : d;
}

// One layer pair with its compared values and thresholds.
struct Comparison {
    const ImageLayer& test;
    const ImageLayer& ref;
    std::vector<double> tv, rv;
    Tolerance tol;
    double unit;  // 255 for LDR codes, else 1: a difference is |a − b|/unit

    // Does test pixel p match reference pixel q within `threshold` (and the ulp allowance)?
    bool matches(std::size_t p, std::size_t q, double threshold, bool testIsA) const {
        const std::size_t nc = test.channels.size();
        const std::vector<double>& a = testIsA ? tv : rv;
        const std::vector<double>& b = testIsA ? rv : tv;
        const ImageLayer& la = testIsA ? test : ref;
        const ImageLayer& lb = testIsA ? ref : test;
        for (std::size_t c = 0; c < nc; ++c) {
            if (!(absDiff(a[p * nc + c], b[q * nc + c]) / unit > threshold)) continue;
            if (la.isHalf[c] && lb.isHalf[c]) {
                const std::uint16_t ha = la.halfBits[p * nc + c], hb = lb.halfBits[q * nc + c];
                const bool nan = isHalfNan(ha) || isHalfNan(hb);
                if (!nan && std::abs(orderedHalf(ha) - orderedHalf(hb)) <= tol.ulp) continue;
            }
            return false;
        }
        return true;
    }

    // Pixels failing at `threshold`: with shift N, p fails unless some pixel within N in the
    // other image matches it, checked from the test side and from the reference side.
    std::vector<std::uint8_t> failMask(double threshold) const {
        const int w = test.width, h = test.height, n = tol.shift;
        std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h, 0);
        ohref::parallelFor(tbb::blocked_range<int>(0, h, 8), [&](const tbb::blocked_range<int>& rows) {
            for (int y = rows.begin(); y < rows.end(); ++y)
                for (int x = 0; x < w; ++x) {
                    const std::size_t p = static_cast<std::size_t>(y) * w + x;
                    for (bool testIsA : {true, false}) {
                        bool found = false;
                        for (int dy = -n; dy <= n && !found; ++dy)
                            for (int dx = -n; dx <= n && !found; ++dx) {
                                const int qx = x + dx, qy = y + dy;
                                if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                                found = matches(p, static_cast<std::size_t>(qy) * w + qx, threshold, testIsA);
                            }
                        if (!found) mask[p] = 1;
                    }
                }
        });
        return mask;
    }
};

double share(const std::vector<std::uint8_t>& mask) {
    std::size_t count = 0;
    for (std::uint8_t m : mask) count += m;
    return mask.empty() ? 0.0 : static_cast<double>(count) / static_cast<double>(mask.size());
}

// Per-channel metrics in scan order (double sums, fixed order), the worst pixel and the error map.
void measure(const Comparison& cmp, LayerReport& report) {
    const std::size_t nc = cmp.test.channels.size();
    const std::size_t n = static_cast<std::size_t>(cmp.test.width) * cmp.test.height;
    std::vector<double> sumAbs(nc, 0.0), sumSq(nc, 0.0), maxAbs(nc, 0.0);
    report.errorMap.assign(n, 0.0f);
    double worst = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
        double pixelMax = 0.0;
        for (std::size_t c = 0; c < nc; ++c) {
            const double d = absDiff(cmp.tv[p * nc + c], cmp.rv[p * nc + c]) / cmp.unit;
            sumAbs[c] += d;
            sumSq[c] += d * d;
            maxAbs[c] = std::max(maxAbs[c], d);
            pixelMax = std::max(pixelMax, d);
        }
        report.errorMap[p] = static_cast<float>(pixelMax);
        if (pixelMax > worst) {
            worst = pixelMax;
            report.worstX = static_cast<int>(p % cmp.test.width);
            report.worstY = static_cast<int>(p / cmp.test.width);
        }
    }
    for (std::size_t c = 0; c < nc; ++c) {
        const double mse = sumSq[c] / static_cast<double>(n);
        // PSNR with peak 1: display values and raw HDR alike (docs/diff.md).
        report.channels.push_back({cmp.test.channels[c], maxAbs[c], sumAbs[c] / static_cast<double>(n), std::sqrt(mse),
                                   mse == 0.0 ? std::numeric_limits<double>::infinity() : -10.0 * std::log10(mse)});
    }
}

std::string format(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

std::string summaryLine(const LayerReport& r, const Tolerance& tol) {
    std::string s = r.layer + ": " + (r.pass ? "PASS" : "FAIL");
    if (r.sizeMismatch) return s + " " + r.summary;
    double maxAbs = 0, rmse = 0, psnr = std::numeric_limits<double>::infinity();
    for (const ChannelMetrics& c : r.channels) {
        maxAbs = std::max(maxAbs, c.maxAbs);
        rmse = std::max(rmse, c.rmse);
        psnr = std::min(psnr, c.psnr);
    }
    s += " " + std::to_string(r.width) + "x" + std::to_string(r.height) + " max " + format("%.6g", maxAbs);
    if (r.worstX >= 0) s += " at (" + std::to_string(r.worstX) + ", " + std::to_string(r.worstY) + ")";
    s += " rmse " + format("%.6g", rmse) + " psnr " + (std::isinf(psnr) ? std::string("inf") : format("%.2f", psnr)) + " dB";
    s += " failing " + format("%.4g", 100.0 * r.failShare) + "% (allowed " + format("%.4g", 100.0 * tol.allowedFailShare) + "%)";
    if (!std::isnan(r.warnShare)) s += " warn " + format("%.4g", 100.0 * r.warnShare) + "%";
    if (!std::isnan(r.flipMean)) s += " flip " + format("%.6f", r.flipMean);
    return s;
}

LayerReport compareLayer(const std::string& name, const ImageLayer& t, const ImageLayer& r, const Tolerance& tol,
                         double ppd) {
    LayerReport report;
    report.layer = name;
    report.width = t.width;
    report.height = t.height;
    report.warnShare = std::numeric_limits<double>::quiet_NaN();
    report.tolerance = tol;
    if (t.width != r.width || t.height != r.height) {
        report.sizeMismatch = true;
        report.summary = "size differs: test " + std::to_string(t.width) + "x" + std::to_string(t.height) + ", reference " +
                         std::to_string(r.width) + "x" + std::to_string(r.height);
        report.summary = summaryLine(report, tol);
        return report;
    }
    if (t.channels != r.channels) {
        report.summary = name + ": FAIL channels differ: test " + joinNames(t.channels, "") + ", reference " +
                         joinNames(r.channels, "");
        return report;
    }
    // HDR: HALF colour layers of an EXR that are not one of the LDR buffers.
    const std::array<int, 3> rgb = rgbIndices(t);
    const bool colour = rgb[0] >= 0 && rgb[1] >= 0 && rgb[2] >= 0;
    const bool hdr = colour && t.allHalf() && r.allHalf() && !isLdrName(name) && t.name != "image";
    const bool tonemapped = hdr && !tol.raw;
    // 8-bit data on both sides (an EXR's LDR buffer or an 8-bit file) compares as codes.
    const auto eightBitData = [&](const ImageLayer& l) { return l.eightBit || (isLdrName(name) && l.allHalf()); };
    const bool ldrCodes = eightBitData(t) && eightBitData(r);
    Comparison cmp{t, r, comparedValues(t, tonemapped, ldrCodes), comparedValues(r, tonemapped, ldrCodes), tol,
                   ldrCodes ? 255.0 : 1.0};
    measure(cmp, report);
    report.failShare = share(cmp.failMask(std::isnan(tol.fail) ? 0.0 : tol.fail));
    if (!std::isnan(tol.warn)) report.warnShare = share(cmp.failMask(tol.warn));

    // ꟻLIP for display-referred colour: LDR layers, and HDR layers after the tonemap.
    if (colour && (!hdr || tonemapped)) {
        const std::size_t n = static_cast<std::size_t>(t.width) * t.height, nc = t.channels.size();
        std::vector<float> a(3 * n), b(3 * n);
        for (std::size_t p = 0; p < n; ++p)
            for (int k = 0; k < 3; ++k) {
                a[3 * p + k] = static_cast<float>(cmp.tv[p * nc + rgb[k]] / cmp.unit);
                b[3 * p + k] = static_cast<float>(cmp.rv[p * nc + rgb[k]] / cmp.unit);
            }
        report.errorMap = flipErrorMap(FlipParams{ppd}, a, b, t.width, t.height);
        report.flipMean = flipMean(report.errorMap);
    }
    report.pass = report.failShare <= tol.allowedFailShare;
    report.summary = summaryLine(report, tol);
    return report;
}

std::string countOf(std::size_t n, const char* noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

// "diff: PASS: 3 layers compared, all within tolerance; 1 skipped (...): triangle_id", naming
// every failing, missing, skipped and test-only layer.
std::string verdictLine(const DiffReport& r) {
    std::vector<std::string> failing, unskipped;
    for (const LayerReport& l : r.layers)
        if (!l.pass) failing.push_back(l.layer);
    for (const std::string& name : r.missingLayers)
        if (std::find(r.skippedLayers.begin(), r.skippedLayers.end(), name) == r.skippedLayers.end()) unskipped.push_back(name);
    std::string s = std::string("diff: ") + (r.pass ? "PASS" : "FAIL") + ": ";
    if (r.layers.empty()) s += "no layer compared";
    else
        s += countOf(r.layers.size(), "layer") + " compared, " +
             (failing.empty() ? std::string("all within tolerance") : std::to_string(failing.size()) + " failing (" + joinNames(failing) + ")");
    if (!unskipped.empty()) s += "; " + countOf(unskipped.size(), "layer") + " missing from the test: " + joinNames(unskipped);
    if (!r.skippedLayers.empty())
        s += "; " + std::to_string(r.skippedLayers.size()) + " skipped (missing from the test, allowed): " + joinNames(r.skippedLayers);
    if (!r.testOnlyLayers.empty())
        s += "; " + std::to_string(r.testOnlyLayers.size()) + " only in the test (not compared): " + joinNames(r.testOnlyLayers);
    return s;
}

// The tolerance file's layer entries that name a layer of neither file (a typo, or a layer this
// job does not write): reported, not failed, since one file serves many jobs and presets.
std::vector<std::string> unusedTolerances(const Tolerances& t, const ImageFile& test, const ImageFile& ref) {
    std::vector<std::string> unused;
    const auto has = [](const ImageFile& image, const std::string& name) {
        return std::any_of(image.layers.begin(), image.layers.end(), [&](const ImageLayer& l) { return l.name == name; });
    };
    for (const std::string& name : t.layerNames())
        if (!has(test, name) && !has(ref, name)) unused.push_back(name);
    return unused;
}

}  // namespace

DiffReport diffImages(const DiffOptions& options) {
    checkOptions(options);
    const Tolerances tolerances(options);
    const ImageFile test = loadImageFile(options.test);
    const ImageFile ref = loadImageFile(options.reference);
    const LayerPlan plan = planLayers(options, test, ref);
    DiffReport report;
    report.missingLayers = plan.missing;
    report.testOnlyLayers = plan.testOnly;
    report.unusedTolerances = unusedTolerances(tolerances, test, ref);
    bool pass = !plan.compared.empty();  // a diff that compares nothing proves nothing
    for (const std::string& name : plan.compared) {
        LayerReport layer = compareLayer(name, *findLayer(test, name), *findLayer(ref, name), tolerances.forLayer(name),
                                         options.flipPpd);
        pass = pass && layer.pass;
        report.layers.push_back(std::move(layer));
    }
    for (const std::string& name : plan.missing) {
        if (tolerances.forLayer(name).allowMissing) report.skippedLayers.push_back(name);
        else pass = false;
    }
    report.pass = pass;
    report.summary = verdictLine(report);
    return report;
}

}  // namespace ohref::ref
