// ref/io/output.h: the image files `ohref render` writes, and reading them back (tests, diff tool).
//
// One multi-layer EXR holds the buffers docs/pipeline.md ("Buffers the reference keeps and can write
// out") lists, one layer per buffer, named in snake_case after the buffer (hdr_color, sss_accum,
// ldr_tonemap, final). Channels are "<layer>.<C>":
//   Image<Rgba16f>   → <layer>.R .G .B .A   HALF, the stored bits as they are (bit-exact)
//   Image<Rgb16f>    → <layer>.R .G .B      HALF, bit-exact
//   Image<Rgba8>     → <layer>.R .G .B .A   HALF holding code/255 rounded to nearest;
//                                           round(h·255) gives the code back exactly (tested for all 256)
//   Image<Rgba32f>   → <layer>.R .G .B .A   FLOAT, exact (decoded textures: `ohref texture`)
//   Image<float>     → <layer>.Y            FLOAT (single-channel data, e.g. depth as float)
//   Image<uint32_t>  → <layer>.Y            UINT  (triangle IDs, depth24 codes), exact
// Row 0 of every image is the top row of the file and is written first; framebuffers kept in
// GL's window order are flipped by their owner before they get here. Compression is zip
// (16-line blocks) at zlib level kExrZipLevel, and the header holds only the attributes EXR requires (channels, compression, dataWindow,
// displayWindow, lineOrder, pixelAspectRatio, screenWindowCenter, screenWindowWidth) plus the
// caller's string metadata ("ohref:job", "ohref:version", ...): no date, software or host, so
// the same inputs give the same bytes (docs/architecture.md §7). The file is written with OpenEXR itself,
// because OpenImageIO 2.4's EXR writer always adds the current time as capDate. Writes are
// atomic (ref/io/atomic_file.h): a failed write leaves any old file at the path untouched.
// OpenEXR writes through a stream over the temporary's descriptor (writeExrAtomically) whose
// every write(2) is checked: its own file stream loses the last buffered bytes silently when the
// disk is full. PNG output is RGBA8 with straight alpha, encoded into memory by
// ref/io/png_writer.h (chunks IHDR, IDAT, IEND: no time or text chunk) and then written with
// checked writes, also atomic.
//
// Not here: choosing which buffers to write, flipping GL-order framebuffers, tonemapping.
#pragma once

#include "raster/formats.h"
#include "raster/image.h"

#include <OpenEXR/ImfIO.h>

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace ohref::ref {

// A layer of an EXR: a snake_case buffer name and a non-owning pointer to its image.
struct ExrLayer {
    std::string name;
    std::variant<const raster::Image<raster::Rgba16f>*, const raster::Image<raster::Rgb16f>*,
                 const raster::Image<raster::Rgba8>*, const raster::Image<raster::Rgba32f>*, const raster::Image<float>*,
                 const raster::Image<std::uint32_t>*>
        image;
};

using StringMetadata = std::vector<std::pair<std::string, std::string>>;

// The zlib level of every EXR ohref writes (OpenEXR's default is 4). Level 1 was chosen on the
// default 1920x1080 frame (docs/cli.md "The EXR's layers"): about two thirds of level 4's
// compression time for a file 15 % larger; the pixels are the same at every level.
inline constexpr int kExrZipLevel = 1;

// Writes all layers into one EXR at `path`, with each metadata pair as a string header
// attribute. Metadata names must start with "ohref:" (e.g. "ohref:job", "ohref:version"), so
// they can never collide with EXR's own attributes or those OpenImageIO interprets. Throws
// InputError "<path>: cannot write: <reason>" when the folder is missing or unwritable, when
// there are no layers, when a layer is null, empty, not named in snake_case ([a-z][a-z0-9_]*)
// or named twice, when the layers
// differ in size, or when a metadata name lacks the prefix or repeats. The old file at `path`,
// if any, survives every failure.
void writeExr(const std::string& path, std::span<const ExrLayer> layers, const StringMetadata& metadata);

// Writes an RGBA8 PNG (row 0 on top). Throws InputError as writeExr does.
// Several parts of possibly different sizes in one OpenEXR 2 multi-part file: part 0 (the
// frame's buffers, with the metadata) first, then e.g. the shadow map. Part names are snake_case
// and unique. Readers that see only part 0 (readExrHeader, readExrChannels) read the first part.
struct ExrPart {
    std::string name;
    std::vector<ExrLayer> layers;
};
void writeExrParts(const std::string& path, std::span<const ExrPart> parts, const StringMetadata& metadata);

void writePng(const std::string& path, const raster::Image<raster::Rgba8>& image);

// Writes an EXR atomically (ref/io/atomic_file.h) through a checked stream: `write` builds the
// OpenEXR writer (Imf::OutputFile, Imf::MultiPartOutputFile) on the stream it is given and
// writes the pixels. A failed write(2), also one OpenEXR's destructors swallow (they write the
// line offset table), fails the whole write; OpenEXR's exceptions become InputError
// "<path>: cannot write: <reason>". The bytes are those OpenEXR writes to a file by name.
void writeExrAtomically(const std::string& path, const std::function<void(Imf::OStream& stream)>& write);

// "" when the file at `path` is complete as far as a cheap check can tell, else why not: a PNG
// must be whole (pngDefect: chunks up to IEND at the end of the file); an EXR must open, every
// part must have all its line blocks, and the last part's last block (the end of the file ohref
// writes) must read. Other formats are not checked (""). For `render --resume`.
std::string outputDefect(const std::string& path);

// What readExrHeader reports: the data window's size, the channel names in the file's order
// (EXR keeps them sorted by name: "final.A" before "final.B"), and every string attribute of the
// header with its name as stored, in the file's order (sorted by name).
struct ExrContents {
    int width = 0;
    int height = 0;
    std::vector<std::string> channelNames;
    StringMetadata stringMetadata;
};

// Throws InputError "<path>: cannot read: <reason>" when the file is missing or not an EXR.
ExrContents readExrHeader(const std::string& path);

// Reads layer `layer` as float, row-major, top row first, `channels` floats per pixel:
// 4 → R G B A, 3 → R G B, 1 → Y. HALF and FLOAT channels convert exactly. Throws InputError
// naming the file and the channel when a channel is missing.
std::vector<float> readExrChannels(const std::string& path, const std::string& layer, int channels);

// Reads the single UINT channel "<layer>.Y" exactly. Throws InputError when it is missing or
// is not UINT.
std::vector<std::uint32_t> readExrUintChannel(const std::string& path, const std::string& layer);

}  // namespace ohref::ref
