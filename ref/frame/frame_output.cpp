#include "ref/frame/frame_output.h"

#include "post/tonemap.h"
#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/output.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

namespace ohref::ref {

namespace {

using raster::Image;

// Owned conversions of buffers that are not stored as an EXR pixel type (codes, masks).
struct Converted {
    Image<float> depth, skinMask, backgroundMask, shadowDepth;
    Image<std::uint32_t> triangleId;
};

struct Aov {
    std::string name;
    std::string part;
    ExrLayer layer;
};

template <class T>
Image<float> toFloat(const Image<T>& in, const std::function<float(T)>& f) {
    Image<float> out(in.width, in.height);
    for (std::size_t i = 0; i < in.pixels.size(); ++i) out.pixels[i] = f(in.pixels[i]);
    return out;
}

std::vector<Aov> frameAovs(const Frame& frame, Converted& c) {
    const FrameBuffers& fb = frame.buffers;
    const int w = frame.internalWidth, h = frame.internalHeight;
    // depth and triangle_id: either may be absent (a pass run on a given triangle_id has no depth).
    const raster::VisibilityBuffer& vis = fb.visibility;
    if (!vis.depth.empty()) {
        c.depth = Image<float>(vis.width, vis.height);
        for (std::size_t i = 0; i < c.depth.pixels.size(); ++i) c.depth.pixels[i] = raster::fromDepth24(vis.depth[i]);
    }
    if (!vis.triangle.empty()) {
        c.triangleId = Image<std::uint32_t>(vis.width, vis.height);
        for (std::size_t i = 0; i < c.triangleId.pixels.size(); ++i) c.triangleId.pixels[i] = vis.triangle[i];
    }
    const std::function<float(std::uint8_t)> byte = [](std::uint8_t v) { return static_cast<float>(v); };
    if (!fb.skinMask.empty()) c.skinMask = toFloat(fb.skinMask, byte);
    std::vector<Aov> aovs;
    const auto add = [&](const std::string& name, const std::string& part, auto* image) {
        if (image && !image->empty()) aovs.push_back({name, part, ExrLayer{name, image}});
    };
    // Supersampled, the raster, forward and SSS buffers are K× the internal size: a part of their own.
    const std::string shaded = frame.supersample > 1 ? "supersampled" : "frame";
    add("hdr_color", shaded, &fb.hdrColor);
    add("sss_accum", shaded, &fb.sssAccum);
    add("skin_mask", shaded, &c.skinMask);
    add("view_depth", shaded, &fb.viewDepth);
    add("depth", shaded, &c.depth);
    add("triangle_id", shaded, &c.triangleId);
    add("sss_horizontal", shaded, &fb.sssHorizontal);
    add("sss_blurred", shaded, &fb.sssBlurred);
    add("hdr_sss", shaded, &fb.hdrSss);
    add("hdr_resolved", "frame", &fb.hdrResolved);
    add("view_depth_resolved", "frame", &fb.viewDepthResolved);
    add("hdr_bloom", "frame", &fb.hdrBloom);
    if (!fb.backgroundMask.empty()) {
        c.backgroundMask = toFloat(fb.backgroundMask, byte);
        add("background_mask", "frame", &c.backgroundMask);
    }
    add("hdr_dof", "frame", &fb.hdrDof);
    add("ldr_tonemap", "frame", &fb.ldrTonemap);
    add("ldr_fxaa", "frame", &fb.ldrFxaa);
    const bool sameSize = fb.finalImage.width == w && fb.finalImage.height == h;
    add("final", sameSize ? "frame" : "canvas", &fb.finalImage);
    if (fb.shadowMap.size > 0) {
        c.shadowDepth = Image<float>(fb.shadowMap.size, fb.shadowMap.size);
        for (std::size_t i = 0; i < c.shadowDepth.pixels.size(); ++i) c.shadowDepth.pixels[i] = raster::fromDepth24(fb.shadowMap.depth[i]);
        add("shadow_depth", "shadow", &c.shadowDepth);
    }
    add("bloom_bright", "frame", &fb.bloom.bright);
    for (int k = 0; k < 4; ++k) {
        const std::string level = std::to_string(k + 1);
        add("bloom_down_" + level, "bloom_" + level, &fb.bloom.down[k]);
        add("bloom_up_" + level, "bloom_" + level, &fb.bloom.up[k]);
    }
    add("bloom", "frame", &fb.bloom.bloom);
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
    // Parts in first-appearance order, part "frame" first.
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
    std::stable_partition(parts.begin(), parts.end(), [](const ExrPart& p) { return p.name == "frame"; });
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
    OIIO::ImageBuf sheet(OIIO::ImageSpec(cols * tileW, rows * (tileH + label), 3, OIIO::TypeDesc::UINT8));
    OIIO::ImageBufAlgo::zero(sheet);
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
                sheet.setpixel(ox + tx, oy + label + ty, rgb);
            }
        if (haveFont) OIIO::ImageBufAlgo::render_text(sheet, ox + 6, oy + 18, shown[i]->name, 16, font);
    }
    writeAtomically(path, [&](const std::string& tmp) {
        if (!sheet.write(tmp, OIIO::TypeDesc::UINT8, "png")) throw InputError(path + ": cannot write: " + sheet.geterror());
    });
}

}  // namespace ohref::ref
