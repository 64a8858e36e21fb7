#include "ref/io/ktx2.h"

#include "ref/io/bc_decode.h"
#include "ref/io/error.h"
#include "raster/check.h"

#include <zstd.h>

#include <algorithm>
#include <cstring>

namespace ohref::ref {

namespace {

constexpr std::uint8_t kIdentifier[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
constexpr std::size_t kHeaderEnd = 80;  // identifier 12, header 36, index 32
constexpr std::size_t kLevelEntryBytes = 24;
constexpr std::uint32_t kVkBc5Unorm = 141, kVkBc7Unorm = 145, kVkBc7Srgb = 146;
constexpr int kModelBc5 = 132, kModelBc7 = 134, kModelEtc1s = 163, kModelUastc = 166;
constexpr int kTransferLinear = 1, kTransferSrgb = 2;
constexpr std::uint32_t kSchemeNone = 0, kSchemeBasisLz = 1, kSchemeZstd = 2, kSchemeZlib = 3;

const char* const kBasisWayOut =
    "ohref has no Basis Universal transcoder: transcode it to BC7/BC5 KTX2 offline, e.g. with `basisu -unpack` "
    "or KTX-Software's `ktx transcode`";

std::uint32_t u32(std::span<const std::uint8_t> b, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

std::uint64_t u64(std::span<const std::uint8_t> b, std::size_t at) {
    std::uint64_t v;
    std::memcpy(&v, b.data() + at, 8);
    return v;
}

std::string num(std::uint64_t v) {
    return std::to_string(v);
}

// [offset, offset + length) lies within a file of `size` bytes (no overflow).
bool within(std::uint64_t offset, std::uint64_t length, std::uint64_t size) {
    return offset <= size && length <= size - offset;
}

struct Dfd {
    int model = -1, primaries = -1, transfer = -1;
    int blockDims[4] = {0, 0, 0, 0};
    int bytesPlane0 = 0;
};

// The basic descriptor block of the DFD (Khronos Data Format Specification §5). `model`
// stays −1 when the DFD is too short to hold it (checked by the caller).
Dfd readDfd(std::span<const std::uint8_t> b, std::uint64_t offset, std::uint64_t length, const std::string& place) {
    if (!within(offset, length, b.size()))
        throw InputError(place + ": dfdByteOffset " + num(offset) + " + dfdByteLength " + num(length) +
                         " lies past the end of the file (" + num(b.size()) + " bytes)");
    if (length < 4 + 24)
        throw InputError(place + ": dfdByteLength " + num(length) +
                         ": too short for a basic descriptor block (at least 28 bytes)");
    const std::uint32_t total = u32(b, offset);
    if (total != length)
        throw InputError(place + ": DFD: dfdTotalSize " + num(total) + " differs from dfdByteLength " + num(length));
    const std::uint32_t word0 = u32(b, offset + 4), word1 = u32(b, offset + 8);
    const std::uint32_t vendor = word0 & 0x1FFFF, type = word0 >> 17, version = word1 & 0xFFFF,
                        blockSize = word1 >> 16;
    if (vendor != 0 || type != 0)
        throw InputError(place + ": DFD: the first descriptor block is vendor " + num(vendor) + " type " + num(type) +
                         ", expected the Khronos basic block (vendor 0, type 0)");
    if (version != 2)
        throw InputError(place + ": DFD: versionNumber " + num(version) + ", expected 2 (KDF 1.3)");
    if (blockSize < 24 || blockSize > length - 4)
        throw InputError(place + ": DFD: descriptorBlockSize " + num(blockSize) + " does not fit dfdByteLength " +
                         num(length));
    Dfd d;
    const std::size_t at = offset + 12;
    d.model = b[at];
    d.primaries = b[at + 1];
    d.transfer = b[at + 2];
    for (int i = 0; i < 4; ++i) d.blockDims[i] = b[at + 4 + i];
    d.bytesPlane0 = b[at + 8];
    return d;
}

Ktx2Format formatOf(std::uint32_t vkFormat, std::span<const std::uint8_t> b, std::uint64_t dfdOffset,
                    std::uint64_t dfdLength, const std::string& place) {
    if (vkFormat == kVkBc7Unorm) return Ktx2Format::Bc7Unorm;
    if (vkFormat == kVkBc7Srgb) return Ktx2Format::Bc7Srgb;
    if (vkFormat == kVkBc5Unorm) return Ktx2Format::Bc5Unorm;
    if (vkFormat == 0 && within(dfdOffset, dfdLength, b.size()) && dfdLength >= 16) {
        const int model = b[dfdOffset + 12];
        if (model == kModelEtc1s || model == kModelUastc)
            throw Ktx2Unsupported(place + ": vkFormat 0 with colour model " + std::string(model == kModelEtc1s ? "ETC1S" : "UASTC") +
                             ": Basis Universal data; " + kBasisWayOut);
    }
    throw Ktx2Unsupported(place + ": vkFormat " + num(vkFormat) +
                     " is not supported (ohref reads 145 BC7_UNORM_BLOCK, 146 BC7_SRGB_BLOCK, 141 BC5_UNORM_BLOCK)");
}

void checkDfd(const Dfd& d, Ktx2Format format, std::uint32_t vkFormat, std::uint32_t scheme, const std::string& place) {
    const std::string fmt = "vkFormat " + num(vkFormat) + " (" + ktx2FormatName(format) + ")";
    const int model = format == Ktx2Format::Bc5Unorm ? kModelBc5 : kModelBc7;
    if (d.model != model)
        throw InputError(place + ": DFD: colorModel " + num(d.model) + " does not match " + fmt + ", expected " +
                         num(model) + (model == kModelBc7 ? " (KHR_DF_MODEL_BC7)" : " (KHR_DF_MODEL_BC5)"));
    const int transfer = format == Ktx2Format::Bc7Srgb ? kTransferSrgb : kTransferLinear;
    if (d.transfer != transfer)
        throw InputError(place + ": DFD: transferFunction " + num(d.transfer) + " does not match " + fmt +
                         ", expected " + num(transfer) + (transfer == kTransferSrgb ? " (sRGB)" : " (linear)"));
    if (d.blockDims[0] != 3 || d.blockDims[1] != 3 || d.blockDims[2] != 0 || d.blockDims[3] != 0)
        throw InputError(place + ": DFD: texelBlockDimension " + num(d.blockDims[0] + 1) + "x" + num(d.blockDims[1] + 1) +
                         "x" + num(d.blockDims[2] + 1) + "x" + num(d.blockDims[3] + 1) + ", expected 4x4x1x1 for " + fmt);
    // A supercompressed file may leave bytesPlane0 0 (its planes are not byte-addressable).
    if (d.bytesPlane0 != 16 && !(scheme != kSchemeNone && d.bytesPlane0 == 0))
        throw InputError(place + ": DFD: bytesPlane0 " + num(d.bytesPlane0) + ", expected 16 for " + fmt);
}

}  // namespace

const char* ktx2FormatName(Ktx2Format format) {
    switch (format) {
        case Ktx2Format::Bc7Unorm: return "BC7_UNORM";
        case Ktx2Format::Bc7Srgb: return "BC7_SRGB";
        case Ktx2Format::Bc5Unorm: return "BC5_UNORM";
    }
    return "?";
}

bool isKtx2(std::span<const std::uint8_t> bytes) {
    return bytes.size() >= sizeof kIdentifier && std::memcmp(bytes.data(), kIdentifier, sizeof kIdentifier) == 0;
}

bool ktx2Decodable(std::span<const std::uint8_t> b) {
    if (!isKtx2(b) || b.size() < kHeaderEnd) return false;
    const std::uint32_t vk = u32(b, 12), scheme = u32(b, 44);
    return (vk == kVkBc7Unorm || vk == kVkBc7Srgb || vk == kVkBc5Unorm) && (scheme == kSchemeNone || scheme == kSchemeZstd) &&
           u32(b, 24) > 0 && u32(b, 28) == 0 && u32(b, 32) == 0 && u32(b, 36) == 1;
}

std::vector<std::uint8_t> writeKtx2(Ktx2Format format, const std::vector<Ktx2Level>& levels) {
    OHREF_CHECK(!levels.empty() && levels[0].width > 0 && levels[0].height > 0, "a KTX2 of at least one level");
    const auto put32 = [](std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); };
    const auto put64 = [](std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) { std::memcpy(b.data() + at, &v, 8); };
    const std::uint32_t width = static_cast<std::uint32_t>(levels[0].width),
                        height = static_cast<std::uint32_t>(levels[0].height);
    for (std::size_t l = 0; l < levels.size(); ++l)
        OHREF_CHECK(levels[l].width == static_cast<int>(std::max(1u, width >> l)) &&
                        levels[l].height == static_cast<int>(std::max(1u, height >> l)) &&
                        levels[l].blocks.size() == bcLevelBytes(levels[l].width, levels[l].height),
                    "KTX2 level l is max(1, W >> l) x max(1, H >> l) of whole blocks");
    const bool bc5 = format == Ktx2Format::Bc5Unorm;
    const std::uint32_t vkFormat = bc5 ? kVkBc5Unorm : format == Ktx2Format::Bc7Srgb ? kVkBc7Srgb : kVkBc7Unorm;
    const std::size_t samples = bc5 ? 2 : 1, blockBytes = 24 + 16 * samples, dfdBytes = 4 + blockBytes;
    const std::size_t dfdAt = kHeaderEnd + kLevelEntryBytes * levels.size();
    std::vector<std::uint8_t> b(dfdAt + dfdBytes, 0);
    std::memcpy(b.data(), kIdentifier, sizeof kIdentifier);
    const std::uint32_t header[9] = {vkFormat, 1, width, height, 0, 0, 1, static_cast<std::uint32_t>(levels.size()),
                                     kSchemeNone};
    for (int i = 0; i < 9; ++i) put32(b, 12 + 4 * i, header[i]);
    put32(b, 48, static_cast<std::uint32_t>(dfdAt));
    put32(b, 52, static_cast<std::uint32_t>(dfdBytes));
    // The DFD: dfdTotalSize, then the basic block: vendor 0 / type 0, versionNumber 2 (KDF 1.3)
    // / descriptorBlockSize, colorModel, colorPrimaries (1, BT.709), transferFunction, flags 0,
    // texelBlockDimension 4×4×1×1 (stored minus one), bytesPlane0 16, then the samples.
    put32(b, dfdAt, static_cast<std::uint32_t>(dfdBytes));
    put32(b, dfdAt + 8, 2u | static_cast<std::uint32_t>(blockBytes) << 16);
    b[dfdAt + 12] = static_cast<std::uint8_t>(bc5 ? kModelBc5 : kModelBc7);
    b[dfdAt + 13] = 1;
    b[dfdAt + 14] = static_cast<std::uint8_t>(format == Ktx2Format::Bc7Srgb ? kTransferSrgb : kTransferLinear);
    b[dfdAt + 16] = 3;
    b[dfdAt + 17] = 3;
    b[dfdAt + 20] = 16;
    for (std::size_t s = 0; s < samples; ++s) {
        // bitOffset (16 bits), bitLength − 1 (8), channelType (8: red 0, green 1; BC7's data 0);
        // samplePosition 0; sampleLower 0, sampleUpper all ones.
        const std::size_t at = dfdAt + 28 + 16 * s;
        const std::uint32_t bitOffset = bc5 ? 64 * static_cast<std::uint32_t>(s) : 0, bitLength = bc5 ? 64 : 128;
        put32(b, at, bitOffset | (bitLength - 1) << 16 | static_cast<std::uint32_t>(s) << 24);
        put32(b, at + 12, 0xFFFFFFFFu);
    }
    for (std::size_t l = levels.size(); l-- > 0;) {  // smallest first in the file
        while (b.size() % 16 != 0) b.push_back(0);
        const std::size_t at = b.size();
        b.insert(b.end(), levels[l].blocks.begin(), levels[l].blocks.end());
        put64(b, kHeaderEnd + kLevelEntryBytes * l, at);
        put64(b, kHeaderEnd + kLevelEntryBytes * l + 8, levels[l].blocks.size());
        put64(b, kHeaderEnd + kLevelEntryBytes * l + 16, levels[l].blocks.size());
    }
    return b;
}

Ktx2Texture readKtx2(std::span<const std::uint8_t> b, const std::string& place, const Ktx2Limits& limits) {
    if (!isKtx2(b)) throw InputError(place + ": not a KTX2 file (its first 12 bytes are not the KTX 2.0 identifier)");
    if (b.size() < kHeaderEnd)
        throw InputError(place + ": truncated: " + num(b.size()) + " bytes, a KTX2 header and index need " +
                         num(kHeaderEnd));
    const std::uint32_t vkFormat = u32(b, 12), typeSize = u32(b, 16), width = u32(b, 20), height = u32(b, 24),
                        depth = u32(b, 28), layers = u32(b, 32), faces = u32(b, 36), levelCount = u32(b, 40),
                        scheme = u32(b, 44);
    const std::uint32_t dfdOffset = u32(b, 48), dfdLength = u32(b, 52);
    if (scheme == kSchemeBasisLz)
        throw Ktx2Unsupported(place + ": supercompressionScheme 1 (BasisLZ): Basis Universal data; " + kBasisWayOut);
    const Ktx2Format format = formatOf(vkFormat, b, dfdOffset, dfdLength, place);
    if (scheme != kSchemeNone && scheme != kSchemeZstd)
        throw Ktx2Unsupported(place + ": supercompressionScheme " + num(scheme) + (scheme == kSchemeZlib ? " (ZLIB)" : "") +
                         " is not supported (ohref reads 0, none, and 2, Zstandard)");
    if (typeSize != 1) throw InputError(place + ": typeSize " + num(typeSize) + ", expected 1 for a block format");
    const std::string only = "; ohref reads 2D textures only (pixelDepth 0, layerCount 0, faceCount 1)";
    if (depth != 0) throw Ktx2Unsupported(place + ": pixelDepth " + num(depth) + ": a 3D texture" + only);
    if (layers != 0) throw Ktx2Unsupported(place + ": layerCount " + num(layers) + ": an array texture" + only);
    if (faces != 1)
        throw Ktx2Unsupported(place + ": faceCount " + num(faces) + (faces == 6 ? ": a cube map" : "") + only);
    if (width == 0) throw InputError(place + ": pixelWidth 0, expected at least 1");
    if (height == 0) throw Ktx2Unsupported(place + ": pixelHeight 0: a 1D texture" + only);
    if (width > limits.maxSide || height > limits.maxSide ||
        static_cast<std::uint64_t>(width) * height > limits.maxPixels)
        throw InputError(place + ": " + num(width) + "x" + num(height) + " texels, above the limit of " +
                         num(limits.maxSide) + " a side and " + num(limits.maxPixels) +
                         " in all (docs/scene.md \"Limits\")");
    int fullChain = 1;
    while ((std::max(width, height) >> fullChain) > 0) ++fullChain;
    if (levelCount > static_cast<std::uint32_t>(fullChain))
        throw InputError(place + ": levelCount " + num(levelCount) + " exceeds the full mip chain of " + num(width) +
                         "x" + num(height) + " (" + num(fullChain) + " levels)");
    const std::uint32_t stored = std::max<std::uint32_t>(1, levelCount);
    if (b.size() < kHeaderEnd + kLevelEntryBytes * stored)
        throw InputError(place + ": truncated: the level index of " + num(stored) + " levels needs " +
                         num(kHeaderEnd + kLevelEntryBytes * stored) + " bytes, the file has " + num(b.size()));
    checkDfd(readDfd(b, dfdOffset, dfdLength, place), format, vkFormat, scheme, place);

    // Every level's range and length before anything is allocated.
    struct Entry {
        std::uint64_t offset, length, expected;
        int width, height;
    };
    std::vector<Entry> entries;
    for (std::uint32_t l = 0; l < stored; ++l) {
        const std::size_t at = kHeaderEnd + kLevelEntryBytes * l;
        Entry e{u64(b, at), u64(b, at + 8), 0, static_cast<int>(std::max(1u, width >> l)),
                static_cast<int>(std::max(1u, height >> l))};
        e.expected = bcLevelBytes(e.width, e.height);
        const std::uint64_t uncompressed = u64(b, at + 16);
        const std::string lplace = place + ": level " + num(l) + " (" + num(e.width) + "x" + num(e.height) + ")";
        if (!within(e.offset, e.length, b.size()))
            throw InputError(lplace + ": byteOffset " + num(e.offset) + " + byteLength " + num(e.length) +
                             " lies past the end of the file (" + num(b.size()) + " bytes)");
        if (uncompressed != e.expected)
            throw InputError(lplace + ": uncompressedByteLength " + num(uncompressed) + ", expected " + num(e.expected) +
                             " (" + ktx2FormatName(format) + " blocks of 16 bytes)");
        if (scheme == kSchemeNone && e.length != e.expected)
            throw InputError(lplace + ": byteLength " + num(e.length) + ", expected " + num(e.expected) + " (" +
                             ktx2FormatName(format) + " blocks of 16 bytes)");
        if (scheme == kSchemeZstd) {
            if (e.length == 0) throw InputError(lplace + ": byteLength 0: no Zstandard frame");
            const unsigned long long declared = ZSTD_getFrameContentSize(b.data() + e.offset, e.length);
            if (declared == ZSTD_CONTENTSIZE_ERROR)
                throw InputError(lplace + ": not a Zstandard frame");
            if (declared == ZSTD_CONTENTSIZE_UNKNOWN)
                throw InputError(lplace + ": the Zstandard frame does not declare its content size");
            if (declared != e.expected)
                throw InputError(lplace + ": the Zstandard frame declares " + num(declared) + " bytes, expected " +
                                 num(e.expected));
        }
        entries.push_back(e);
    }

    Ktx2Texture out;
    out.format = format;
    out.vkFormat = vkFormat;
    out.supercompression = scheme;
    out.levelCountField = levelCount;
    for (std::uint32_t l = 0; l < stored; ++l) {
        const Entry& e = entries[l];
        Ktx2Level level;
        level.width = e.width;
        level.height = e.height;
        if (scheme == kSchemeNone) {
            level.blocks.assign(b.begin() + static_cast<std::ptrdiff_t>(e.offset),
                                b.begin() + static_cast<std::ptrdiff_t>(e.offset + e.length));
        } else {
            level.blocks.resize(e.expected);
            const std::size_t got = ZSTD_decompress(level.blocks.data(), e.expected, b.data() + e.offset, e.length);
            if (ZSTD_isError(got) || got != e.expected)
                throw InputError(place + ": level " + num(l) + ": Zstandard: " +
                                 (ZSTD_isError(got) ? std::string(ZSTD_getErrorName(got))
                                                    : "decompressed " + num(got) + " bytes, expected " + num(e.expected)));
        }
        out.levels.push_back(std::move(level));
    }
    return out;
}

}  // namespace ohref::ref
