#include "ref/frame/pass_inputs.h"

#include "raster/formats.h"
#include "ref/io/error.h"
#include "ref/io/image_library.h"
#include "ref/io/input_file.h"
#include "ref/io/exr_header_check.h"
#include "ref/pose/posed_vertices.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputPart.h>
#include <OpenEXR/ImfMultiPartInputFile.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

namespace ohref::ref {

namespace {

bool isSnakeCase(const std::string& s) {
    if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
    return std::all_of(s.begin(), s.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

const char* typeName(Imf::PixelType t) { return t == Imf::HALF ? "HALF" : t == Imf::FLOAT ? "FLOAT" : "UINT"; }

// One layer of one part, each channel read as stored (exact).
struct RawLayer {
    std::string name;
    int width = 0, height = 0;
    std::vector<std::string> channels;  // the suffixes after the layer's name: "R", "Y"
    std::vector<Imf::PixelType> types;
    std::vector<std::vector<std::uint32_t>> planes;  // one slot a pixel; HALF planes packed 2 bytes a pixel
};

// The channel suffix and layer of a channel name: `hdr_color.R` → (`hdr_color`, `R`), `R` → (empty, `R`).
std::pair<std::string, std::string> splitChannel(const std::string& full) {
    const std::size_t dot = full.rfind('.');
    if (dot == std::string::npos) return {"", full};
    return {full.substr(0, dot), full.substr(dot + 1)};
}

std::string shownLayer(const std::string& name) { return name.empty() ? "(unnamed)" : name; }

// The expected channels and type of a buffer in an EXR.
struct ExrShape {
    std::vector<std::string> channels;
    Imf::PixelType type;
};

ExrShape exrShape(BufferFormat f) {
    switch (f) {
        case BufferFormat::Rgba16f:
        case BufferFormat::Rgba8: return {{"R", "G", "B", "A"}, Imf::HALF};
        case BufferFormat::Rgb16f: return {{"R", "G", "B"}, Imf::HALF};
        case BufferFormat::R32ui: return {{"Y"}, Imf::UINT};
        default: return {{"Y"}, Imf::FLOAT};
    }
}

std::string describeShape(const ExrShape& s) {
    std::string out;
    for (const std::string& c : s.channels) out += (out.empty() ? "" : " ") + c;
    return out + " " + typeName(s.type);
}

// Reads `wanted` (a layer name; "" the unnamed layer) from whichever part holds it. Its one
// caller, loadGivenBuffer, has listed the layers first (exrLayerNames), which checked the headers.
RawLayer readLayer(const std::string& path, const std::string& wanted) {
    try {
        Imf::MultiPartInputFile file(path.c_str());
        for (int p = 0; p < file.parts(); ++p) {
            Imf::InputPart part(file, p);
            const Imath::Box2i window = part.header().dataWindow();
            RawLayer layer{wanted, window.max.x - window.min.x + 1, window.max.y - window.min.y + 1, {}, {}, {}};
            std::vector<std::string> fullNames;
            for (auto it = part.header().channels().begin(); it != part.header().channels().end(); ++it) {
                const auto [name, suffix] = splitChannel(it.name());
                if (name != wanted) continue;
                layer.channels.push_back(suffix);
                layer.types.push_back(it.channel().type);
                fullNames.push_back(it.name());
            }
            if (layer.channels.empty()) continue;
            const std::size_t n = static_cast<std::size_t>(layer.width) * layer.height;
            Imf::FrameBuffer fb;
            layer.planes.assign(layer.channels.size(), std::vector<std::uint32_t>(n));
            for (std::size_t c = 0; c < layer.channels.size(); ++c) {
                const std::size_t bytes = layer.types[c] == Imf::HALF ? 2 : 4;
                fb.insert(fullNames[c], Imf::Slice::Make(layer.types[c], reinterpret_cast<char*>(layer.planes[c].data()), window, bytes,
                                                         bytes * static_cast<std::size_t>(layer.width)));
            }
            part.setFrameBuffer(fb);
            part.readPixels(window.min.y, window.max.y);
            return layer;
        }
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot read: " + e.what());
    }
    return {};
}

template <class T>
raster::Image<T> sized(const RawLayer& l) {
    return raster::Image<T>(l.width, l.height);
}

std::uint16_t halfAt(const RawLayer& l, std::size_t channel, std::size_t i) {
    std::uint16_t h;
    std::memcpy(&h, reinterpret_cast<const char*>(l.planes[channel].data()) + 2 * i, 2);
    return h;
}

float floatAt(const RawLayer& l, std::size_t channel, std::size_t i) {
    float f;
    std::memcpy(&f, &l.planes[channel][i], 4);
    return f;
}

// A value outside what the format holds: "<source>: <buffer> at pixel (x, y) is v; <rule>".
[[noreturn]] void badValue(const std::string& source, const BufferDesc& d, std::size_t i, int width, double v, const char* rule) {
    throw InputError(source + ": " + d.name + " at pixel (" + std::to_string(i % width) + ", " + std::to_string(i / width) + ") is " +
                     std::to_string(v) + "; " + rule);
}

// The layer's channels, in R G B A / Y order, as the buffer's pixel type.
BufferData convert(const RawLayer& l, const BufferDesc& d, const std::string& source) {
    const ExrShape shape = exrShape(d.format);
    std::vector<std::size_t> at;
    for (const std::string& c : shape.channels)
        at.push_back(static_cast<std::size_t>(std::find(l.channels.begin(), l.channels.end(), c) - l.channels.begin()));
    const std::size_t n = static_cast<std::size_t>(l.width) * l.height;
    switch (d.format) {
        case BufferFormat::Rgba16f: {
            auto img = sized<raster::Rgba16f>(l);
            for (std::size_t i = 0; i < n; ++i)
                img.pixels[i] = {{halfAt(l, at[0], i)}, {halfAt(l, at[1], i)}, {halfAt(l, at[2], i)}, {halfAt(l, at[3], i)}};
            return img;
        }
        case BufferFormat::Rgb16f: {
            auto img = sized<raster::Rgb16f>(l);
            for (std::size_t i = 0; i < n; ++i) img.pixels[i] = {{halfAt(l, at[0], i)}, {halfAt(l, at[1], i)}, {halfAt(l, at[2], i)}};
            return img;
        }
        case BufferFormat::Rgba8: {
            auto img = sized<raster::Rgba8>(l);
            for (std::size_t i = 0; i < n; ++i) {
                std::array<std::uint8_t, 4> code{};
                for (std::size_t c = 0; c < 4; ++c) {
                    const float v = raster::halfBitsToFloat(halfAt(l, at[c], i));
                    if (!(v >= 0.0f && v <= 1.0f)) badValue(source, d, i, l.width, v, "an RGBA8 buffer holds values in [0, 1]");
                    code[c] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
                }
                img.pixels[i] = {code[0], code[1], code[2], code[3]};
            }
            return img;
        }
        case BufferFormat::R32f: {
            auto img = sized<float>(l);
            for (std::size_t i = 0; i < n; ++i) img.pixels[i] = floatAt(l, at[0], i);
            return img;
        }
        case BufferFormat::Mask8: {
            auto img = sized<std::uint8_t>(l);
            for (std::size_t i = 0; i < n; ++i) {
                const float v = floatAt(l, at[0], i);
                if (v != 0.0f && v != 1.0f) badValue(source, d, i, l.width, v, "a mask holds 0 or 1");
                img.pixels[i] = v == 1.0f ? 1 : 0;
            }
            return img;
        }
        case BufferFormat::Depth24: {
            auto img = sized<std::uint32_t>(l);
            for (std::size_t i = 0; i < n; ++i) {
                const float v = floatAt(l, at[0], i);
                if (!(v >= 0.0f && v <= 1.0f)) badValue(source, d, i, l.width, v, "a depth buffer holds window z in [0, 1]");
                img.pixels[i] = raster::toDepthCode(v);
            }
            return img;
        }
        case BufferFormat::R32ui: {
            auto img = sized<std::uint32_t>(l);
            for (std::size_t i = 0; i < n; ++i) img.pixels[i] = l.planes[at[0]][i];
            return img;
        }
        case BufferFormat::Vertices: break;
    }
    OHREF_CHECK(false, "convert: a buffer with an EXR shape");
    return {};
}

GivenBuffer loadPng(const InputSpec& spec, const BufferDesc& d) {
    const std::string source = spec.file;
    if (d.format != BufferFormat::Rgba8)
        throw InputError(source + ": " + d.name + " is " + std::string(formatName(d.format)) + "; only RGBA8 buffers can be read from a PNG");
    // Straight alpha, as ohref writes it: the LDR alpha is the FXAA luma, not a coverage.
    // Through OpenImageIO, in the image plugin (ref/io/image_library.h).
    ImageReadRequest request;
    request.samples = ImageSamples::Uint8;
    request.unassociatedAlpha = true;
    request.check = [&](const ImageFileInfo& s) -> std::string {
        if (s.channels != 4 || !s.eightBit)
            return "has " + std::to_string(s.channels) + " channels of " + s.format + "; " + d.name +
                   " is RGBA8: 4 channels of uint8";
        if (s.width != d.width || s.height != d.height)
            return "is " + std::to_string(s.width) + "x" + std::to_string(s.height) + "; " + d.name + " is " +
                   std::to_string(d.width) + "x" + std::to_string(d.height) + " for this job";
        return {};
    };
    const ImageReadResult read = imageLibrary().readImage(spec.file, request);
    if (read.status == ImageReadStatus::Refused) throw InputError(source + ": " + read.error);
    if (read.status != ImageReadStatus::Ok) throw InputError(source + ": cannot read: " + read.error);
    raster::Image<raster::Rgba8> img(read.info.width, read.info.height);
    std::memcpy(img.pixels.data(), read.bytes.data(), read.bytes.size());
    return {source, std::move(img)};
}

}  // namespace

InputSpec parseInputSpec(const std::string& text) {
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
        throw InputError("--input " + text + ": expected BUFFER=FILE[:LAYER]");
    InputSpec spec{text.substr(0, eq), text.substr(eq + 1), ""};
    const std::size_t colon = spec.file.rfind(':');
    std::error_code ec;
    if (colon != std::string::npos && colon > 0 && isSnakeCase(spec.file.substr(colon + 1)) &&
        !std::filesystem::exists(spec.file, ec)) {
        spec.layer = spec.file.substr(colon + 1);
        spec.file.resize(colon);
    }
    return spec;
}

std::vector<std::string> exrLayerNames(const std::string& path) {
    std::vector<std::string> names;
    checkExrHeaders(path);
    try {
        Imf::MultiPartInputFile file(path.c_str());
        for (int p = 0; p < file.parts(); ++p)
            for (auto it = file.header(p).channels().begin(); it != file.header(p).channels().end(); ++it) {
                const std::string layer = splitChannel(it.name()).first;
                if (std::find(names.begin(), names.end(), layer) == names.end()) names.push_back(layer);
            }
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot read: " + e.what());
    }
    return names;
}

GivenBuffer loadGivenBuffer(const InputSpec& spec, const BufferDesc& d) {
    // A regular file within its limit (not a FIFO, device or folder), before it is opened.
    try {
        checkInputFile(spec.file, d.format == BufferFormat::Vertices ? kMaxInputFileBytes : kMaxExrInputBytes, "an --input file");
        if (d.format != BufferFormat::Vertices && !isExrFile(spec.file)) checkInputFile(spec.file, kMaxImageInputBytes, "an image input");
    } catch (const InputError& e) {
        throw InputError(std::string(e.what()) + " (--input " + d.name + ")");
    }
    if (d.format == BufferFormat::Vertices) return {spec.file, readPosedVertices(spec.file)};
    if (!isExrFile(spec.file)) return loadPng(spec, d);

    const std::vector<std::string> layers = exrLayerNames(spec.file);
    std::string layer = spec.layer;
    if (layer.empty()) {
        const bool named = std::find(layers.begin(), layers.end(), d.name) != layers.end();
        layer = named || layers.size() != 1 ? d.name : layers[0];
    }
    const std::string source = spec.file + ":" + shownLayer(layer);
    if (std::find(layers.begin(), layers.end(), layer) == layers.end()) {
        std::string have;
        for (const std::string& l : layers) have += (have.empty() ? "" : ", ") + shownLayer(l);
        throw InputError(spec.file + ": no layer " + shownLayer(layer) + " (for " + d.name + "; the file has: " + have + ")");
    }
    const RawLayer raw = readLayer(spec.file, layer);
    const ExrShape shape = exrShape(d.format);
    bool fits = raw.channels.size() == shape.channels.size();
    for (const std::string& c : shape.channels) {
        const auto it = std::find(raw.channels.begin(), raw.channels.end(), c);
        fits = fits && it != raw.channels.end() && raw.types[it - raw.channels.begin()] == shape.type;
    }
    if (!fits) {
        // Listed R G B A first, as the buffer formats name them (EXR sorts channels by name).
        std::vector<std::size_t> order(raw.channels.size());
        for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
        const auto rank = [&](std::size_t c) {
            const std::size_t r = std::string("RGBAY").find(raw.channels[c]);
            return raw.channels[c].size() == 1 && r != std::string::npos ? r : 5;
        };
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
        std::string have;
        for (std::size_t c : order) have += (have.empty() ? "" : ", ") + raw.channels[c] + " " + typeName(raw.types[c]);
        throw InputError(source + ": has channels " + have + "; " + d.name + " is " + std::string(formatName(d.format)) +
                         ", read as channels " + describeShape(shape));
    }
    if (raw.width != d.width || raw.height != d.height)
        throw InputError(source + ": is " + std::to_string(raw.width) + "x" + std::to_string(raw.height) + "; " + d.name + " is " +
                         std::to_string(d.width) + "x" + std::to_string(d.height) + " for this job");
    return {source, convert(raw, d, source)};
}

}  // namespace ohref::ref
