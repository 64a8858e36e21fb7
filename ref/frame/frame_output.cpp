#include "ref/frame/frame_output.h"

#include "post/tonemap.h"
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/image_library.h"
#include "ref/io/output.h"
#include "ref/io/png_writer.h"


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <utility>

namespace ohref::ref {

namespace {

using raster::Image;

// Owned conversions of buffers that are not stored as an EXR pixel type (codes, masks), by BufferId.
struct Converted {
    std::array<Image<float>, kBufferCount> asFloat;
    Image<std::uint32_t> triangleId;
};

struct Aov {
    std::string name;
    std::string part;
    ExrLayer layer;
};

// The EXR layer of buffer `id`, or null when the frame did not produce it: depths as window z
// (FLOAT), triangle IDs as UINT, masks as 0/1 FLOAT, every other image as stored. Either of depth
// and triangle_id may be absent (a pass run on a given triangle_id has no depth).
const Image<float>* asFloat(const Frame& frame, BufferId id, Converted& c) {
    Image<float>& out = c.asFloat[toIndex(id)];
    if (const CodePlane plane = codePlane(frame.buffers, id); plane.codes) {
        if (plane.codes->empty() || plane.width <= 0) return nullptr;
        out = Image<float>(plane.width, plane.height);
        for (std::size_t i = 0; i < out.pixels.size(); ++i) out.pixels[i] = raster::depthLayerValue((*plane.codes)[i]);
        return &out;
    }
    const ConstImageSlot slot = imageSlot(frame.buffers, id);
    const Image<std::uint8_t>* mask = *std::get_if<const Image<std::uint8_t>*>(&slot);
    if (mask->empty()) return nullptr;
    out = Image<float>(mask->width, mask->height);
    for (std::size_t i = 0; i < mask->pixels.size(); ++i) out.pixels[i] = static_cast<float>(mask->pixels[i]);
    return &out;
}

std::optional<ExrLayer> layerOf(const Frame& frame, BufferId id, Converted& c) {
    const std::string name(bufferName(id));
    switch (bufferRow(id).format) {
        case BufferFormat::Depth24:
        case BufferFormat::Mask8: {
            const Image<float>* image = asFloat(frame, id, c);
            if (!image) return std::nullopt;
            return ExrLayer{name, image};
        }
        case BufferFormat::R32ui: {
            const CodePlane plane = codePlane(frame.buffers, id);
            if (plane.codes->empty()) return std::nullopt;
            c.triangleId = Image<std::uint32_t>(plane.width, plane.height);
            for (std::size_t i = 0; i < c.triangleId.pixels.size(); ++i) c.triangleId.pixels[i] = (*plane.codes)[i];
            return ExrLayer{name, &c.triangleId};
        }
        case BufferFormat::Vertices: return std::nullopt;
        default: break;
    }
    return std::visit(
        [&](auto image) -> std::optional<ExrLayer> {
            using Slot = decltype(image);
            if constexpr (std::is_same_v<Slot, std::monostate> || std::is_same_v<Slot, const Image<std::uint8_t>*>) {
                return std::nullopt;  // masks are converted above
            } else {
                if (image->empty()) return std::nullopt;
                return ExrLayer{name, image};
            }
        },
        imageSlot(frame.buffers, id));
}

// The frame's layers in file order (ref/frame/pass_table.h's exrLayerOrder), each with its part.
std::vector<Aov> frameAovs(const Frame& frame, Converted& c) {
    const FrameBuffers& fb = frame.buffers;
    const bool canvasIsInternal = fb.finalImage.width == frame.internalWidth && fb.finalImage.height == frame.internalHeight;
    std::vector<Aov> aovs;
    for (BufferId id : exrLayerOrder())
        if (std::optional<ExrLayer> layer = layerOf(frame, id, c))
            aovs.push_back({std::string(bufferName(id)), std::string(bufferPart(id, frame.supersample > 1, canvasIsInternal)), *layer});
    return aovs;
}

}  // namespace

std::vector<std::string> frameAovNames(const Frame& frame) {
    Converted c;
    std::vector<std::string> names;
    for (const Aov& a : frameAovs(frame, c)) names.push_back(a.name);
    return names;
}

void writeFrameExr(const Frame& frame, const Job& job, const std::string& path, const std::vector<std::string>& wanted,
                   const StringMetadata& extra) {
    Converted c;
    const std::vector<Aov> aovs = frameAovs(frame, c);
    for (const std::string& name : wanted)
        if (std::none_of(aovs.begin(), aovs.end(), [&](const Aov& a) { return a.name == name; })) {
            std::string have;
            for (const Aov& a : aovs) have += (have.empty() ? "" : ", ") + a.name;
            throw InputError("--aov: " + name + " is not a buffer of this frame (it has: " + have + ")");
        }
    // Parts in first-appearance order, part kFramePart first.
    std::vector<ExrPart> parts;
    for (const Aov& a : aovs) {
        if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), a.name) == wanted.end()) continue;
        auto it = std::find_if(parts.begin(), parts.end(), [&](const ExrPart& p) { return p.name == a.part; });
        if (it == parts.end()) {
            parts.push_back({a.part, {}});
            it = parts.end() - 1;
        }
        it->layers.push_back(a.layer);
    }
    std::stable_partition(parts.begin(), parts.end(), [](const ExrPart& p) { return p.name == kFramePart; });
    StringMetadata metadata{{"ohref:version", OHREF_VERSION}, {"ohref:job", jobToJson(job)}};
    metadata.insert(metadata.end(), extra.begin(), extra.end());
    writeExrParts(path, parts, metadata);
}

void writePassesSheet(const Frame& frame, const std::string& path) {
    Converted c;
    const std::vector<Aov> aovs = frameAovs(frame, c);
    const int w = frame.internalWidth, h = frame.internalHeight;
    // Tiles of at most 480 pixels wide, 3 per row, nearest-neighbour downscaled, with a label band.
    const int tileW = std::min(w, 480), tileH = std::max(1, h * tileW / std::max(1, w)), label = 24, cols = 3;
    std::vector<const Aov*> shown;
    for (const Aov& a : aovs)
        if (std::visit([&](const auto* img) { return img->width == w && img->height == h; }, a.layer.image)) shown.push_back(&a);
    const int rows = static_cast<int>((shown.size() + cols - 1) / cols);
    const int sheetW = cols * tileW, sheetH = rows * (tileH + label);
    if (shown.empty()) throw InputError(path + ": cannot write: the frame has no buffer of its internal size to show");
    std::vector<std::uint8_t> sheet(static_cast<std::size_t>(sheetW) * static_cast<std::size_t>(sheetH) * 3, 0);
    std::vector<TextLabel> labels;
    const std::string font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    const bool haveFont = std::filesystem::exists(font);
    if (!haveFont) std::fprintf(stderr, "ohref: warning: %s: no font at %s: the sheet has no labels\n", path.c_str(), font.c_str());
    for (std::size_t i = 0; i < shown.size(); ++i) {
        const int ox = static_cast<int>(i % cols) * tileW, oy = static_cast<int>(i / cols) * (tileH + label);
        for (int ty = 0; ty < tileH; ++ty)
            for (int tx = 0; tx < tileW; ++tx) {
                const int x = tx * w / tileW, y = ty * h / tileH;
                // Display: HDR buffers through the frame's own tonemap, LDR as stored, scalars as grey
                // (depths over their range of 0..far: a quick look, not a measurement).
                float rgb[3] = {0, 0, 0};
                std::visit(
                    [&](const auto* img) {
                        using P = std::decay_t<decltype((*img)(0, 0))>;
                        const P& p = (*img)(x, y);
                        if constexpr (std::is_same_v<P, raster::Rgba16f>) {
                            const raster::Rgba8 d = post::tonemapPixel({p.r.toFloat(), p.g.toFloat(), p.b.toFloat()});
                            rgb[0] = d.r / 255.0f, rgb[1] = d.g / 255.0f, rgb[2] = d.b / 255.0f;
                        } else if constexpr (std::is_same_v<P, raster::Rgb16f>) {
                            const raster::Rgba8 d = post::tonemapPixel({p.r.toFloat(), p.g.toFloat(), p.b.toFloat()});
                            rgb[0] = d.r / 255.0f, rgb[1] = d.g / 255.0f, rgb[2] = d.b / 255.0f;
                        } else if constexpr (std::is_same_v<P, raster::Rgba8>) {
                            rgb[0] = p.r / 255.0f, rgb[1] = p.g / 255.0f, rgb[2] = p.b / 255.0f;
                        } else if constexpr (std::is_same_v<P, raster::Rgba32f>) {
                            rgb[0] = std::clamp(p.r, 0.0f, 1.0f), rgb[1] = std::clamp(p.g, 0.0f, 1.0f),
                            rgb[2] = std::clamp(p.b, 0.0f, 1.0f);
                        } else if constexpr (std::is_same_v<P, std::uint32_t>) {
                            const std::uint32_t hsh = (p == raster::kNoTriangle ? 0u : (p + 1u) * 2654435761u);
                            rgb[0] = ((hsh >> 8) & 255) / 255.0f, rgb[1] = ((hsh >> 16) & 255) / 255.0f,
                            rgb[2] = ((hsh >> 24) & 255) / 255.0f;
                        } else {
                            const float v = std::clamp(static_cast<float>(p), 0.0f, 1.0f);
                            rgb[0] = rgb[1] = rgb[2] = v;
                        }
                    },
                    shown[i]->layer.image);
                // As OpenImageIO stores a float in 8 bits: clamped, times 255, rounded half up.
                std::uint8_t* out = sheet.data() + (static_cast<std::size_t>(oy + label + ty) * sheetW + ox + tx) * 3;
                for (int k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>((rgb[k] > 0.0f ? std::min(rgb[k], 1.0f) : 0.0f) * 255.0f + 0.5f);
            }
        labels.push_back({ox + 6, oy + 18, 16, shown[i]->name});
    }
    // The labels through OpenImageIO's text rendering, in the image plugin (ref/io/image_library.h).
    if (haveFont && !labels.empty())
        if (const std::string error = imageLibrary().drawLabels(sheet.data(), sheetW, sheetH, labels, font); !error.empty())
            throw InputError(path + ": cannot write: " + error);
    const std::vector<unsigned char> png = encodePng(sheet.data(), sheetW, sheetH, 3, kPngZlibLevel);
    writeAtomically(path, [&](OutputFile& file) { file.write(png.data(), png.size()); });
}

}  // namespace ohref::ref
