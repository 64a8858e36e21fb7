#include "ref/io/output.h"

#include "ref/io/atomic_file.h"
#include "ref/io/error.h"
#include "ref/io/exr_header_check.h"
#include "ref/io/png_writer.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfInputPart.h>
#include <OpenEXR/ImfMultiPartInputFile.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <set>
#include <string_view>
#include <type_traits>

namespace ohref::ref {

using raster::Image;
using raster::Rgb16f;
using raster::Rgba16f;
using raster::Rgba8;

namespace {

constexpr std::string_view kMetadataPrefix = "ohref:";

// An RGBA8 code as the half nearest to code/255. A half has 11 significant bits, so on [0.5, 1]
// the nearest half is within half an ulp, 2⁻¹², of code/255 (less below 0.5); times 255 that is
// under 0.07, far from 0.5, and round(h·255) recovers the code (tested for all 256 codes).
// Nearest, not the render-target rounding (toward zero): this is a file encoding, not a GPU store.
const std::array<std::uint16_t, 256>& unorm8HalfTable() {
    static const std::array<std::uint16_t, 256> table = [] {
        std::array<std::uint16_t, 256> t{};
        for (int code = 0; code < 256; ++code)
            t[code] = raster::floatToHalfBits(raster::fromUnorm8(static_cast<std::uint8_t>(code)),
                                              raster::HalfRounding::NearestEven);
        return t;
    }();
    return table;
}

[[noreturn]] void cannotWrite(const std::string& path, const std::string& reason) {
    throw InputError(path + ": cannot write: " + reason);
}

// OpenEXR's output stream over the temporary's checked descriptor (ref/io/atomic_file.h): a
// failed write(2) throws from write() and is remembered by the file, so a failure inside a
// destructor OpenEXR guards with catch (...) still fails the write.
class ExrStream final : public Imf::OStream {
  public:
    explicit ExrStream(OutputFile& file) : Imf::OStream(file.path().c_str()), file_(file) {}
    void write(const char c[], int n) override { file_.write(c, static_cast<std::size_t>(n)); }
    std::uint64_t tellp() override { return file_.position(); }
    void seekp(std::uint64_t pos) override { file_.seek(pos); }

  private:
    OutputFile& file_;
};

std::string sizeText(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

// docs/pipeline.md's buffer names in snake_case: a lower-case letter, then lower-case letters, digits, '_'.
bool isSnakeCase(const std::string& name) {
    if (name.empty() || name[0] < 'a' || name[0] > 'z') return false;
    return std::all_of(name.begin(), name.end(),
                       [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

// Checks the layers and metadata before anything touches the disk.
void validateExr(const std::string& path, std::span<const ExrLayer> layers, const StringMetadata& metadata) {
    if (layers.empty()) cannotWrite(path, "no layers");
    std::set<std::string> names;
    int width = 0, height = 0;
    for (const ExrLayer& layer : layers) {
        if (!isSnakeCase(layer.name))
            cannotWrite(path, "layer name '" + layer.name + "' is not snake_case (expected e.g. hdr_color)");
        if (!names.insert(layer.name).second) cannotWrite(path, "layer '" + layer.name + "' appears twice");
        std::visit(
            [&](const auto* image) {
                if (!image) cannotWrite(path, "layer '" + layer.name + "' has no image");
                if (image->empty()) cannotWrite(path, "layer '" + layer.name + "' is empty");
                if (&layer == &layers.front()) {
                    width = image->width;
                    height = image->height;
                } else if (image->width != width || image->height != height) {
                    cannotWrite(path, "layer '" + layer.name + "' is " + sizeText(image->width, image->height) +
                                          ", expected " + sizeText(width, height) + " as layer '" +
                                          layers.front().name + "'");
                }
            },
            layer.image);
    }
    std::set<std::string> keys;
    for (const auto& [key, value] : metadata) {
        if (key.size() <= kMetadataPrefix.size() || !key.starts_with(kMetadataPrefix))
            cannotWrite(path, "metadata name '" + key + "' does not start with \"ohref:\"");
        if (!keys.insert(key).second) cannotWrite(path, "metadata '" + key + "' appears twice");
    }
}

// One channel of the file: its name, its EXR pixel type and where its samples lie in memory.
struct ExrChannel {
    std::string name;
    Imf::PixelType type;
    const char* base;
    std::size_t xStride;
};

// The channels of all layers. HALF, FLOAT and UINT images are written from their own memory;
// RGBA8 images are converted into `converted` first (a vector of vectors: growing it moves the
// inner vectors, which keeps their buffers, so the channels' pointers stay valid).
struct ExrChannels {
    int width = 0, height = 0;
    std::vector<ExrChannel> channels;
    std::vector<std::vector<std::uint16_t>> converted;
};

template <class Pixel>
void addChannels(const std::string& layer, const Image<Pixel>& image, Imf::PixelType type,
                 std::initializer_list<const char*> suffixes, ExrChannels& out) {
    static_assert(std::is_trivially_copyable_v<Pixel>);
    const char* base = reinterpret_cast<const char*>(image.pixels.data());
    const std::size_t sampleBytes = type == Imf::HALF ? 2 : 4;
    std::size_t offset = 0;
    for (const char* suffix : suffixes) {
        out.channels.push_back({layer + "." + suffix, type, base + offset, sizeof(Pixel)});
        offset += sampleBytes;
    }
}

void addLayer(const std::string& layer, const Image<Rgba16f>& image, ExrChannels& out) {
    addChannels(layer, image, Imf::HALF, {"R", "G", "B", "A"}, out);
}
void addLayer(const std::string& layer, const Image<Rgb16f>& image, ExrChannels& out) {
    addChannels(layer, image, Imf::HALF, {"R", "G", "B"}, out);
}
void addLayer(const std::string& layer, const Image<raster::Rgba32f>& image, ExrChannels& out) {
    addChannels(layer, image, Imf::FLOAT, {"R", "G", "B", "A"}, out);
}
void addLayer(const std::string& layer, const Image<float>& image, ExrChannels& out) {
    addChannels(layer, image, Imf::FLOAT, {"Y"}, out);
}
void addLayer(const std::string& layer, const Image<std::uint32_t>& image, ExrChannels& out) {
    addChannels(layer, image, Imf::UINT, {"Y"}, out);
}
void addLayer(const std::string& layer, const Image<Rgba8>& image, ExrChannels& out) {
    const auto& table = unorm8HalfTable();
    std::vector<std::uint16_t>& halves = out.converted.emplace_back(image.pixels.size() * 4);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        const Rgba8& p = image.pixels[i];
        halves[i * 4 + 0] = table[p.r];
        halves[i * 4 + 1] = table[p.g];
        halves[i * 4 + 2] = table[p.b];
        halves[i * 4 + 3] = table[p.a];
    }
    const char* base = reinterpret_cast<const char*>(halves.data());
    const char* suffixes[] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c) out.channels.push_back({layer + "." + suffixes[c], Imf::HALF, base + 2 * c, 8});
}

ExrChannels gatherChannels(std::span<const ExrLayer> layers) {
    ExrChannels out;
    for (const ExrLayer& layer : layers)
        std::visit(
            [&](const auto* image) {
                out.width = image->width;
                out.height = image->height;
                addLayer(layer.name, *image, out);
            },
            layer.image);
    return out;
}

// Opens an EXR for reading; throws InputError naming the file when it is missing or not an EXR.
std::unique_ptr<Imf::InputFile> openExr(const std::string& path) {
    checkExrHeaders(path);  // a regular file within its limit (ref/io/input_file.h), then its headers
    try {
        return std::make_unique<Imf::InputFile>(path.c_str());
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot read: " + e.what());
    }
}

// Reads the named channels of the whole data window into `data` as `type`, `channels.size()`
// samples per pixel, row-major from the top row.
void readChannels(const std::string& path, Imf::InputFile& file, const std::vector<std::string>& names,
                  Imf::PixelType type, char* data) {
    const Imath::Box2i window = file.header().dataWindow();
    const std::size_t sampleBytes = type == Imf::HALF ? 2 : 4;
    const std::size_t xStride = sampleBytes * names.size();
    const std::size_t width = static_cast<std::size_t>(window.max.x - window.min.x + 1);
    Imf::FrameBuffer frameBuffer;
    for (std::size_t c = 0; c < names.size(); ++c) {
        if (!file.header().channels().findChannel(names[c]))
            throw InputError(path + ": cannot read: no channel " + names[c]);
        frameBuffer.insert(names[c], Imf::Slice::Make(type, data + c * sampleBytes, window, xStride, xStride * width));
    }
    try {
        file.setFrameBuffer(frameBuffer);
        file.readPixels(window.min.y, window.max.y);
    } catch (const std::exception& e) {
        throw InputError(path + ": cannot read: " + e.what());
    }
}

}  // namespace

void writeExr(const std::string& path, std::span<const ExrLayer> layers, const StringMetadata& metadata) {
    const ExrPart part{"", std::vector<ExrLayer>(layers.begin(), layers.end())};
    writeExrParts(path, std::span<const ExrPart>(&part, 1), metadata);
}

void writeExrParts(const std::string& path, std::span<const ExrPart> parts, const StringMetadata& metadata) {
    if (parts.empty()) cannotWrite(path, "no parts");
    std::set<std::string> partNames;
    for (const ExrPart& part : parts) {
        validateExr(path, part.layers, metadata);
        if (parts.size() > 1 && !(isSnakeCase(part.name) && partNames.insert(part.name).second))
            cannotWrite(path, "part name '" + part.name + "' is not a unique snake_case name");
    }
    std::vector<ExrChannels> data;
    for (const ExrPart& part : parts) data.push_back(gatherChannels(part.layers));
    // OpenEXR directly, not OpenImageIO: OIIO 2.4's EXR writer always adds a capDate attribute
    // (the current time), which would make the bytes depend on when the frame was rendered.
    // Imf::Header holds only the required attributes; zip compression (at kExrZipLevel) and
    // increasing-Y order.
    // Buffers of another size (the shadow map) go in parts of their own (OpenEXR 2 multi-part);
    // a single part is written as a plain scanline file.
    std::vector<Imf::Header> headers;
    std::vector<Imf::FrameBuffer> frameBuffers(parts.size());
    for (std::size_t p = 0; p < parts.size(); ++p) {
        Imf::Header header(data[p].width, data[p].height);
        // Multi-part files share one display window (OpenEXR's rule): part 0's; each part keeps
        // its own data window.
        if (p > 0) header.displayWindow() = headers[0].displayWindow();
        header.compression() = Imf::ZIP_COMPRESSION;
        header.zipCompressionLevel() = kExrZipLevel;
        header.lineOrder() = Imf::INCREASING_Y;
        if (parts.size() > 1) {
            header.setName(parts[p].name);
            header.setType(Imf::SCANLINEIMAGE);
        }
        if (p == 0)
            for (const auto& [key, value] : metadata) header.insert(key, Imf::StringAttribute(value));
        for (const ExrChannel& channel : data[p].channels) {
            header.channels().insert(channel.name, Imf::Channel(channel.type));
            frameBuffers[p].insert(channel.name,
                                   Imf::Slice(channel.type, const_cast<char*>(channel.base), channel.xStride,
                                              channel.xStride * static_cast<std::size_t>(data[p].width)));
        }
        headers.push_back(header);
    }
    writeExrAtomically(path, [&](Imf::OStream& stream) {
        if (parts.size() == 1) {
            Imf::OutputFile file(stream, headers[0]);
            file.setFrameBuffer(frameBuffers[0]);
            file.writePixels(data[0].height);
            return;
        }
        Imf::MultiPartOutputFile file(stream, headers.data(), static_cast<int>(headers.size()));
        for (std::size_t p = 0; p < parts.size(); ++p) {
            Imf::OutputPart part(file, static_cast<int>(p));
            part.setFrameBuffer(frameBuffers[p]);
            part.writePixels(data[p].height);
        }
    });
}

void writeExrAtomically(const std::string& path, const std::function<void(Imf::OStream&)>& write) {
    writeAtomically(path, [&](OutputFile& file) {
        ExrStream stream(file);
        try {
            write(stream);
        } catch (const InputError&) {
            throw;  // a failed write(2): already names the path
        } catch (const std::exception& e) {
            // OpenEXR's messages name the stream, which has the caller's path already
            cannotWrite(path, e.what());
        }
    });
}

void writePng(const std::string& path, const Image<Rgba8>& image) {
    static_assert(sizeof(Rgba8) == 4, "Rgba8 pixels are packed bytes");
    if (image.empty()) cannotWrite(path, "the image is empty");
    outputTarget(path);  // a device or FIFO is refused before the image is encoded
    // Encoded into memory (ref/io/png_writer.h), straight alpha as the framebuffer holds it, then
    // written with checked writes.
    const std::vector<unsigned char> bytes = encodePng(image);
    writeAtomically(path, [&](OutputFile& file) { file.write(bytes.data(), bytes.size()); });
}

ExrContents readExrHeader(const std::string& path) {
    const auto file = openExr(path);
    const Imf::Header& header = file->header();
    const Imath::Box2i window = header.dataWindow();
    ExrContents contents;
    contents.width = window.max.x - window.min.x + 1;
    contents.height = window.max.y - window.min.y + 1;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
        contents.channelNames.emplace_back(it.name());
    for (auto it = header.begin(); it != header.end(); ++it)
        if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
            contents.stringMetadata.emplace_back(it.name(), text->value());
    return contents;
}

std::vector<float> readExrChannels(const std::string& path, const std::string& layer, int channels) {
    if (channels != 1 && channels != 3 && channels != 4)
        throw InputError(path + ": cannot read layer " + layer + ": " + std::to_string(channels) +
                         " channels asked for (expected 1, 3 or 4)");
    const char* suffixes[] = {"R", "G", "B", "A"};
    std::vector<std::string> names;
    for (int c = 0; c < channels; ++c) names.push_back(layer + "." + (channels == 1 ? "Y" : suffixes[c]));
    const auto file = openExr(path);
    const Imath::Box2i window = file->header().dataWindow();
    const std::size_t pixelCount = static_cast<std::size_t>(window.max.x - window.min.x + 1) *
                                   static_cast<std::size_t>(window.max.y - window.min.y + 1);
    // HALF and FLOAT samples convert to float exactly
    std::vector<float> result(pixelCount * channels);
    readChannels(path, *file, names, Imf::FLOAT, reinterpret_cast<char*>(result.data()));
    return result;
}

std::vector<std::uint32_t> readExrUintChannel(const std::string& path, const std::string& layer) {
    const auto file = openExr(path);
    const std::string name = layer + ".Y";
    const Imf::Channel* channel = file->header().channels().findChannel(name);
    if (!channel) throw InputError(path + ": cannot read: no channel " + name);
    if (channel->type != Imf::UINT) throw InputError(path + ": cannot read: channel " + name + " is not uint");
    const Imath::Box2i window = file->header().dataWindow();
    std::vector<std::uint32_t> result(static_cast<std::size_t>(window.max.x - window.min.x + 1) *
                                      static_cast<std::size_t>(window.max.y - window.min.y + 1));
    readChannels(path, *file, {name}, Imf::UINT, reinterpret_cast<char*>(result.data()));
    return result;
}

namespace {

// Whether the EXR's line blocks are all there: every part complete by its offset table, and the
// last part's last line block (the end of the file as ohref writes it) decodes.
std::string exrDefect(const std::string& path) {
    try {
        checkExrHeaders(path);
        Imf::MultiPartInputFile file(path.c_str());
        for (int p = 0; p < file.parts(); ++p)
            if (!Imf::InputPart(file, p).isComplete()) return "part " + std::to_string(p) + " lacks line blocks";
        Imf::InputPart last(file, file.parts() - 1);
        const Imath::Box2i window = last.header().dataWindow();
        const std::size_t width = static_cast<std::size_t>(window.max.x - window.min.x + 1);
        std::vector<char> row;
        Imf::FrameBuffer frameBuffer;
        std::size_t channels = 0;
        for (auto it = last.header().channels().begin(); it != last.header().channels().end(); ++it) ++channels;
        row.resize(width * 4 * channels);
        std::size_t c = 0;
        for (auto it = last.header().channels().begin(); it != last.header().channels().end(); ++it, ++c) {
            const Imf::PixelType type = it.channel().type;
            const std::size_t sample = type == Imf::HALF ? 2 : 4;
            // yStride 0: every line lands in the one row; x from the data window's left edge
            char* base = row.data() + c * width * 4 - static_cast<std::ptrdiff_t>(window.min.x) * static_cast<std::ptrdiff_t>(sample);
            frameBuffer.insert(it.name(), Imf::Slice(type, base, sample, 0));
        }
        last.setFrameBuffer(frameBuffer);
        last.readPixels(window.max.y, window.max.y);
        return {};
    } catch (const std::exception& e) {
        return e.what();
    }
}

}  // namespace

std::string outputDefect(const std::string& path) {
    char magic[8] = {};
    std::ifstream in(path, std::ios::binary);
    if (!in.read(magic, sizeof magic)) return "shorter than any image file";
    static const unsigned char kPng[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    static const unsigned char kExr[4] = {0x76, 0x2f, 0x31, 0x01};
    if (std::memcmp(magic, kPng, 8) == 0) return pngDefect(path);
    if (std::memcmp(magic, kExr, 4) == 0) return exrDefect(path);
    return {};
}

}  // namespace ohref::ref
