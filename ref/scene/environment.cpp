#include "ref/scene/environment.h"

#include "ref/io/output.h"
#include "ref/scene/builtin/builtin_studio.h"
#include "ref/io/error.h"
#include "ref/io/image_library.h"
#include "ref/io/input_file.h"
#include "ref/io/atomic_file.h"
#include "ref/io/radiance_hdr.h"
#include "ref/scene/limits.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <utility>

namespace ohref::ref {

EnvironmentImage loadEnvironment(const std::string& path) {
    if (path == "builtin:studio") return builtinStudio();
    if (path.rfind("builtin:", 0) == 0) throw InputError(path + ": unknown built-in environment (expected builtin:studio)");
    // A regular file within its limit (a FIFO or device is refused before OpenImageIO opens it).
    checkInputFile(path, kMaxImageInputBytes, "an environment image");
    const auto check = [&](const ImageFileInfo& spec) -> std::string {
        if (spec.width <= 0 || spec.height <= 0 || spec.channels <= 0) return "empty image";
        // The size the header claims, refused before a pixel is allocated (the textures' limits).
        const auto w = static_cast<std::uint64_t>(spec.width), h = static_cast<std::uint64_t>(spec.height);
        if (w > kMaxTextureSide || h > kMaxTextureSide || w * h > kMaxTexturePixels)
            return std::to_string(w) + "x" + std::to_string(h) + " texels, above the limit of " +
                   std::to_string(kMaxTextureSide) + " a side and " + std::to_string(kMaxTexturePixels) +
                   " in all (docs/scene.md \"Limits\")";
        return {};
    };
    ImageReadResult read;
    char magic[2] = {};
    std::ifstream(path, std::ios::binary).read(magic, 2);
    // Only a Radiance file ("#?") is read whole here; anything else is the plugin's.
    const std::string bytes = magic[0] == '#' && magic[1] == '?' ? readFile(path) : std::string();
    const std::span<const std::uint8_t> file(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    if (const std::optional<RadianceHeader> rgbe = radianceHeader(file)) {
        // Radiance RGBE, read here (ref/io/radiance_hdr.h): the values OpenImageIO gives, without its plugin.
        read.info = {rgbe->width, rgbe->height, 3, {"R", "G", "B"}, "float", false};
        if (std::string refused = check(read.info); !refused.empty()) throw InputError(path + ": " + refused);
        read.channelsRead = 3;
        read.floats = decodeRadiance(file, *rgbe, path);
    } else {
        // Anything else through OpenImageIO, in the image plugin (ref/io/image_library.h).
        ImageReadRequest request;
        request.maxChannels = 3;  // at most the first three are used (more are not read, whatever the header claims)
        request.check = check;
        read = imageLibrary().readImage(path, request);
        switch (read.status) {
            case ImageReadStatus::Ok: break;
            case ImageReadStatus::CannotOpen: throw InputError(path + ": cannot read as an image: " + read.error);
            case ImageReadStatus::Refused: throw InputError(path + ": " + read.error);
            case ImageReadStatus::CannotDecode: throw InputError(path + ": cannot decode: " + read.error);
        }
    }
    const ImageFileInfo& spec = read.info;
    const int channels = read.channelsRead;
    const std::vector<float>& data = read.floats;

    // Grey images are replicated to RGB; a fourth channel (alpha) is dropped.
    EnvironmentImage image(spec.width, spec.height);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        const float* px = data.data() + i * channels;
        raster::Rgb32f& out = image.pixels[i];
        out = channels >= 3 ? raster::Rgb32f{px[0], px[1], px[2]} : raster::Rgb32f{px[0], px[0], px[0]};
        if (!std::isfinite(out.r) || !std::isfinite(out.g) || !std::isfinite(out.b)) {
            const std::size_t x = i % spec.width, y = i / spec.width;
            throw InputError(path + ": pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                             ") is not finite (environments must hold finite radiance)");
        }
    }
    return image;
}

void writeEnvironmentExr(const EnvironmentImage& image, const std::string& path) {
    OHREF_CHECK(!image.empty(), "an environment to write");
    // OpenEXR directly, as ref/io/output.cpp does: OpenImageIO 2.4's EXR writer always adds the
    // current time (capDate), and the file must be the same bytes every time (docs/architecture.md §7).
    // Through ref/io/output.h's checked stream, atomically: a full disk is an error, never a
    // short file.
    writeExrAtomically(path, [&](Imf::OStream& stream) {
        Imf::Header header(image.width, image.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        header.zipCompressionLevel() = kExrZipLevel;
        header.lineOrder() = Imf::INCREASING_Y;
        Imf::FrameBuffer frameBuffer;
        const std::size_t pixel = sizeof(raster::Rgb32f), row = pixel * static_cast<std::size_t>(image.width);
        char* base = reinterpret_cast<char*>(const_cast<raster::Rgb32f*>(image.pixels.data()));
        for (const auto& [name, offset] : {std::pair<const char*, std::size_t>{"R", 0}, {"G", 4}, {"B", 8}}) {
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
            frameBuffer.insert(name, Imf::Slice(Imf::FLOAT, base + offset, pixel, row));
        }
        Imf::OutputFile file(stream, header);
        file.setFrameBuffer(frameBuffer);
        file.writePixels(image.height);
    });
}

}  // namespace ohref::ref
