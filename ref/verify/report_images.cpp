#include "ref/verify/report_images.h"

#include "post/tonemap.h"
#include "raster/formats.h"
#include "ref/frame/pass_table.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>

namespace ohref::ref {

namespace {

using Rgb = std::array<double, 3>;

// Linear interpolation through five sRGB stops, t clamped to [0, 1].
raster::Rgba8 ramp(const std::array<Rgb, 5>& stops, double t) {
    t = std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0) * 4.0;
    const int i = std::min(3, static_cast<int>(t));
    const double f = t - i;
    std::array<std::uint8_t, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::lround(stops[i][k] + f * (stops[i + 1][k] - stops[i][k])));
    return {c[0], c[1], c[2], 255};
}

// Five colours of matplotlib's "viridis" (dark blue, blue, teal, green, yellow), by eye: near is dark.
raster::Rgba8 viridis(double t) {
    static constexpr std::array<Rgb, 5> kStops{{{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
    return ramp(kStops, t);
}

// Mask 0 dark grey, 1 orange; values between (never in a mask buffer) in between.
raster::Rgba8 maskColour(double v) {
    static constexpr std::array<Rgb, 5> kStops{{{40, 40, 48}, {94, 70, 46}, {148, 100, 44}, {201, 130, 42}, {255, 160, 40}}};
    return ramp(kStops, v);
}

// A colour per ID from a multiplicative hash (Knuth's 2654435761), kept away from black, which
// is "no triangle" (0xFFFFFFFF).
raster::Rgba8 idColour(double v) {
    if (!(v >= 0) || v >= 4294967295.0) return {0, 0, 0, 255};
    const std::uint32_t h = static_cast<std::uint32_t>(v) * 2654435761u;
    return {static_cast<std::uint8_t>(64 + ((h >> 24) & 0xbf)), static_cast<std::uint8_t>(64 + ((h >> 16) & 0xbf)),
            static_cast<std::uint8_t>(64 + ((h >> 8) & 0xbf)), 255};
}

bool hasRgb(const ImageLayer& l) {
    const std::array<int, 3> idx = rgbIndices(l);
    return idx[0] >= 0 && idx[1] >= 0 && idx[2] >= 0;
}

std::optional<LayerKind> tableKind(const std::string& name) {
    const std::optional<BufferId> id = findBufferId(name);
    if (!id) return std::nullopt;
    switch (bufferRow(*id).format) {
        case BufferFormat::Rgba16f:
        case BufferFormat::Rgb16f: return LayerKind::Hdr;
        case BufferFormat::Rgba8: return LayerKind::Ldr;
        case BufferFormat::Mask8: return LayerKind::Mask;
        case BufferFormat::R32ui: return LayerKind::Id;
        case BufferFormat::R32f:
        case BufferFormat::Depth24: return LayerKind::Depth;
        case BufferFormat::Vertices: break;
    }
    return std::nullopt;
}

// An LDR layer's unorm8 code: the EXR's halfs hold code/255 (ref/io/output.h), a PNG's values code/max.
std::uint8_t ldrCode(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(std::isnan(v) ? 0.0 : v, 0.0, 1.0) * 255.0)); }

}  // namespace

const char* layerKindName(LayerKind kind) {
    switch (kind) {
        case LayerKind::Hdr: return "hdr";
        case LayerKind::Ldr: return "ldr";
        case LayerKind::Depth: return "depth";
        case LayerKind::Mask: return "mask";
        case LayerKind::Id: return "id";
    }
    return "";
}

LayerKind layerKind(const ImageLayer& layer) {
    // A plain image (PNG, JPEG) is display-referred whatever the layer it stands for.
    if (layer.eightBit || layer.name == "image") return LayerKind::Ldr;
    if (const std::optional<LayerKind> kind = tableKind(layer.name); kind && (*kind != LayerKind::Hdr || hasRgb(layer)))
        return *kind;
    if (hasRgb(layer)) return layer.allHalf() ? LayerKind::Hdr : LayerKind::Ldr;
    for (double v : layer.values)
        if (v != 0.0 && v != 1.0) return LayerKind::Depth;
    return LayerKind::Mask;
}

DisplayRange displayRange(const ImageLayer& a, const ImageLayer* b) {
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (const ImageLayer* l : {&a, b}) {
        if (!l) continue;
        for (double v : l->values)
            if (std::isfinite(v)) low = std::min(low, v), high = std::max(high, v);
    }
    if (!(low <= high)) return {};
    return {low, high > low ? high : low + 1.0};
}

raster::Image<raster::Rgba8> displayImage(const ImageLayer& layer, LayerKind kind, DisplayRange range) {
    raster::Image<raster::Rgba8> image(layer.width, layer.height);
    const std::size_t nc = layer.channels.size();
    const std::array<int, 3> rgb = rgbIndices(layer);
    for (std::size_t p = 0; p < image.pixels.size(); ++p) {
        const double* v = &layer.values[p * nc];
        raster::Rgba8& out = image.pixels[p];
        switch (kind) {
            case LayerKind::Hdr: {
                // post/tonemap: ACESFilm, then pow(·, 1/2.2) in float, stored as unorm8.
                const glm::vec3 aces = post::ACESFilm(glm::vec3(static_cast<float>(v[rgb[0]]), static_cast<float>(v[rgb[1]]),
                                                                static_cast<float>(v[rgb[2]])));
                std::array<std::uint8_t, 3> c{};
                for (int k = 0; k < 3; ++k) {
                    const float g = std::pow(aces[k], post::kDisplayGammaExponent);
                    c[k] = std::isnan(g) ? 0 : raster::toUnorm8(g);
                }
                out = {c[0], c[1], c[2], 255};
                break;
            }
            case LayerKind::Ldr:
                out = rgb[0] >= 0 && rgb[1] >= 0 && rgb[2] >= 0
                          ? raster::Rgba8{ldrCode(v[rgb[0]]), ldrCode(v[rgb[1]]), ldrCode(v[rgb[2]]), 255}
                          : raster::Rgba8{ldrCode(v[0]), ldrCode(v[0]), ldrCode(v[0]), 255};
                break;
            case LayerKind::Depth: out = viridis((v[0] - range.low) / (range.high - range.low)); break;
            case LayerKind::Mask: out = maskColour(v[0]); break;
            case LayerKind::Id: out = idColour(v[0]); break;
        }
    }
    return image;
}

LayerValues layerValues(const ImageLayer& layer, LayerKind kind) {
    std::string bytes;
    const auto append = [&bytes](const auto& value) {
        char b[sizeof value];
        std::memcpy(b, &value, sizeof value);
        bytes.append(b, sizeof value);
    };
    if (layer.allHalf() && kind != LayerKind::Ldr) {
        for (std::uint16_t bits : layer.halfBits) append(bits);
        return {"f16", base64Encode(bytes.data(), bytes.size())};
    }
    if (kind == LayerKind::Ldr) {
        for (double v : layer.values) bytes.push_back(static_cast<char>(ldrCode(v)));
        return {"u8", base64Encode(bytes.data(), bytes.size())};
    }
    if (kind == LayerKind::Id) {
        for (double v : layer.values) append(static_cast<std::uint32_t>(v));
        return {"u32", base64Encode(bytes.data(), bytes.size())};
    }
    for (double v : layer.values) append(static_cast<float>(v));
    return {"f32", base64Encode(bytes.data(), bytes.size())};
}

std::string base64Encode(const void* data, std::size_t size) {
    static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto* in = static_cast<const unsigned char*>(data);
    std::string out;
    out.reserve((size + 2) / 3 * 4);
    for (std::size_t i = 0; i < size; i += 3) {
        const std::uint32_t n = (std::uint32_t{in[i]} << 16) | (i + 1 < size ? std::uint32_t{in[i + 1]} << 8 : 0u) |
                                (i + 2 < size ? std::uint32_t{in[i + 2]} : 0u);
        out += kAlphabet[(n >> 18) & 63];
        out += kAlphabet[(n >> 12) & 63];
        out += i + 1 < size ? kAlphabet[(n >> 6) & 63] : '=';
        out += i + 2 < size ? kAlphabet[n & 63] : '=';
    }
    return out;
}

}  // namespace ohref::ref
