#include "ref/scene/texture_file.h"

#include "ref/io/bc_decode.h"
#include "ref/io/bc_encode.h"
#include "ref/io/error.h"
#include "ref/io/input_file.h"
#include "ref/io/ktx2.h"
#include "ref/scene/limits.h"
#include "shading/color.h"
#include "shading/texture.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <cstring>
#include <span>

namespace ohref::ref {

namespace {

// RGBA8 from a decoded tinygltf image: grey, grey+alpha and RGB expanded, 16 bits rounded.
raster::Image<raster::Rgba8> toRgba8(const tinygltf::Image& img, const std::string& place) {
    const int channels = img.component, bytesPer = img.bits / 8;
    if (img.width <= 0 || img.height <= 0 || channels < 1 || channels > 4 || (bytesPer != 1 && bytesPer != 2) ||
        img.image.size() < static_cast<std::size_t>(img.width) * img.height * channels * bytesPer)
        throw InputError(place + ": decoded to an unexpected layout");
    raster::Image<raster::Rgba8> out(img.width, img.height);
    const auto channel = [&](std::size_t pixel, int c) -> std::uint8_t {
        const std::size_t at = (pixel * channels + c) * bytesPer;
        if (bytesPer == 1) return img.image[at];
        std::uint16_t v;
        std::memcpy(&v, img.image.data() + at, 2);
        return static_cast<std::uint8_t>((static_cast<std::uint32_t>(v) * 255 + 32767) / 65535);
    };
    for (std::size_t i = 0; i < out.pixels.size(); ++i) {
        raster::Rgba8& p = out.pixels[i];
        if (channels <= 2) {
            p.r = p.g = p.b = channel(i, 0);
            p.a = channels == 2 ? channel(i, 1) : 255;
        } else {
            p.r = channel(i, 0), p.g = channel(i, 1), p.b = channel(i, 2);
            p.a = channels == 4 ? channel(i, 3) : 255;
        }
    }
    return out;
}

// The width and height a PNG (IHDR) or JPEG (its SOFn marker) declares, read before decoding;
// false when the header is neither (the decoder then says what is wrong).
bool encodedImageSize(const std::vector<unsigned char>& b, std::uint64_t& w, std::uint64_t& h) {
    const auto be16 = [&](std::size_t at) { return static_cast<std::uint64_t>(b[at]) << 8 | b[at + 1]; };
    const auto be32 = [&](std::size_t at) { return be16(at) << 16 | be16(at + 2); };
    static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (b.size() >= 24 && std::memcmp(b.data(), kPng, 8) == 0) {
        w = be32(16), h = be32(20);
        return true;
    }
    if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return false;
    for (std::size_t at = 2; at + 9 < b.size();) {
        if (b[at] != 0xFF) return false;
        const unsigned char marker = b[at + 1];
        if (marker == 0xFF) {  // fill byte
            ++at;
            continue;
        }
        if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
            h = be16(at + 5), w = be16(at + 7);
            return true;
        }
        at += 2 + be16(at + 2);
    }
    return false;
}

// A KTX2's levels decoded to linear float (see the header); `image` is level 0 in 8 bits.
Texture decodeKtx2(std::span<const std::uint8_t> bytes, const std::string& place, const std::string& name) {
    Ktx2Texture file = readKtx2(bytes, place, Ktx2Limits{kMaxTextureSide, kMaxTexturePixels});
    Texture t;
    t.name = name;
    t.format = std::string("KTX2 ") + ktx2FormatName(file.format);
    std::vector<raster::Image<raster::Rgba32f>> levels;
    for (std::size_t l = 0; l < file.levels.size(); ++l) {
        const Ktx2Level& level = file.levels[l];
        const std::string lplace = place + ": level " + std::to_string(l);
        if (file.format == Ktx2Format::Bc5Unorm) {
            levels.push_back(decodeBc5(level.blocks, level.width, level.height));
            if (l == 0) {
                t.image = raster::Image<raster::Rgba8>(level.width, level.height);
                const auto byte = [](float v) { return static_cast<std::uint8_t>(std::lround(v * 255.0f)); };
                for (std::size_t i = 0; i < t.image.pixels.size(); ++i)
                    t.image.pixels[i] = {byte(levels[0].pixels[i].r), byte(levels[0].pixels[i].g), 0, 255};
            }
        } else {
            raster::Image<raster::Rgba8> texels = decodeBc7(level.blocks, level.width, level.height, lplace);
            levels.push_back(shading::decodeTexels(texels, file.format == Ktx2Format::Bc7Srgb));
            if (l == 0) t.image = std::move(texels);
        }
    }
    t.levels = std::make_shared<const shading::Texture2D>(shading::makeTextureFromLevels(std::move(levels)));
    t.compressed = std::make_shared<const Ktx2Texture>(std::move(file));
    return t;
}

}  // namespace

Texture decodeTexture(const std::vector<unsigned char>& bytes, const std::string& place, const std::string& name) {
    // Refused before decoding: an encoded image or a declared size above the limits.
    if (bytes.size() > kMaxEncodedImageBytes)
        throw InputError(place + ": " + std::to_string(bytes.size()) + " bytes, above the limit of " +
                         std::to_string(kMaxEncodedImageBytes) + " (docs/scene.md \"Limits\")");
    if (isKtx2(bytes)) return decodeKtx2(bytes, place, name);
    std::uint64_t w = 0, h = 0;
    if (encodedImageSize(bytes, w, h) && (w > kMaxTextureSide || h > kMaxTextureSide || w * h > kMaxTexturePixels))
        throw InputError(place + ": " + std::to_string(w) + "x" + std::to_string(h) + " texels, above the limit of " +
                         std::to_string(kMaxTextureSide) + " a side and " + std::to_string(kMaxTexturePixels) +
                         " in all (docs/scene.md \"Limits\")");
    tinygltf::Image decoded;
    std::string err, warn;
    if (bytes.empty() || !tinygltf::LoadImageData(&decoded, 0, &err, &warn, 0, 0, bytes.data(),
                                                  static_cast<int>(bytes.size()), nullptr))
        throw InputError(place + ": does not decode as PNG, JPEG or KTX2 (" + std::to_string(bytes.size()) + " bytes)");
    Texture t;
    t.name = name;
    t.format = bytes.size() >= 2 && bytes[0] == 0xFF && bytes[1] == 0xD8 ? "JPEG" : "PNG";
    t.image = toRgba8(decoded, place);
    return t;
}

std::vector<std::uint8_t> encodeKtx2Texture(const raster::Image<raster::Rgba8>& image, Ktx2Format format) {
    const bool srgb = format == Ktx2Format::Bc7Srgb;
    const auto byte = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
    std::vector<Ktx2Level> levels;
    raster::Image<raster::Rgba32f> linear = shading::decodeTexels(image, srgb);
    raster::Image<raster::Rgba8> texels = image;
    for (;;) {
        Ktx2Level level;
        level.width = texels.width;
        level.height = texels.height;
        level.blocks = format == Ktx2Format::Bc5Unorm ? encodeBc5(texels) : encodeBc7(texels);
        levels.push_back(std::move(level));
        if (texels.width == 1 && texels.height == 1) break;
        linear = shading::downsampleBox(linear);
        texels = raster::Image<raster::Rgba8>(linear.width, linear.height);
        for (std::size_t i = 0; i < linear.pixels.size(); ++i) {
            const raster::Rgba32f& v = linear.pixels[i];
            texels.pixels[i] = srgb ? raster::Rgba8{byte(shading::linearToSrgb(v.r)), byte(shading::linearToSrgb(v.g)),
                                                    byte(shading::linearToSrgb(v.b)), byte(v.a)}
                                    : raster::Rgba8{byte(v.r), byte(v.g), byte(v.b), byte(v.a)};
        }
    }
    return writeKtx2(format, levels);
}

void compressSceneTextures(Scene& scene) {
    const auto slots = [](Material& m) {
        return std::array<std::pair<TextureRef*, Ktx2Format>, 5>{{{&m.baseColorTexture, Ktx2Format::Bc7Srgb},
                                                                   {&m.emissiveTexture, Ktx2Format::Bc7Srgb},
                                                                   {&m.metallicRoughnessTexture, Ktx2Format::Bc7Unorm},
                                                                   {&m.occlusionTexture, Ktx2Format::Bc7Unorm},
                                                                   {&m.normalTexture, Ktx2Format::Bc5Unorm}}};
    };
    std::vector<std::array<bool, 3>> used(scene.textures.size(), {false, false, false});
    for (Material& m : scene.materials)
        for (const auto& [ref, format] : slots(m))
            if (ref->valid()) used.at(ref->texture)[static_cast<int>(format)] = true;
    std::vector<Texture> textures;
    std::map<std::pair<int, Ktx2Format>, int> index;
    const Ktx2Format order[3] = {Ktx2Format::Bc7Srgb, Ktx2Format::Bc7Unorm, Ktx2Format::Bc5Unorm};
    for (std::size_t i = 0; i < scene.textures.size(); ++i) {
        const Texture& t = scene.textures[i];
        bool any = false;
        for (Ktx2Format f : order) {
            if (!used[i][static_cast<int>(f)]) continue;
            any = true;
            index[{static_cast<int>(i), f}] = static_cast<int>(textures.size());
            if (!t.undecodable.empty() || (t.compressed && t.compressed->format == f)) {
                textures.push_back(t);
            } else {
                const std::vector<std::uint8_t> file = encodeKtx2Texture(t.image, f);
                textures.push_back(decodeTexture(std::vector<unsigned char>(file.begin(), file.end()),
                                                 "texture " + std::to_string(i) + " as " + ktx2FormatName(f), t.name));
            }
        }
        if (!any) textures.push_back(t);
    }
    for (Material& m : scene.materials)
        for (const auto& [ref, format] : slots(m))
            if (ref->valid()) ref->texture = index.at({ref->texture, format});
    scene.textures = std::move(textures);
}

Texture readTextureFile(const std::string& path) {
    const std::string bytes = readInputFile(path, kMaxEncodedImageBytes, "a texture file");
    return decodeTexture(std::vector<unsigned char>(bytes.begin(), bytes.end()), path, path);
}

shading::Texture2D referenceLevels(const Texture& texture, bool srgb) {
    requireDecoded(texture);
    return texture.levels ? *texture.levels : shading::makeTexture(texture.image, srgb);
}

}  // namespace ohref::ref
