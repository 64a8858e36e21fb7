// ref/io/image_library.h: the few image operations ohref needs OpenImageIO for, behind one small
// interface, in a plugin that is loaded on first use.
//
// OpenImageIO's Debian build brings in some 260 shared libraries (GDAL, OpenVDB, FFmpeg, ...);
// loading and relocating them took longer than most commands run. So no ohref library links it:
// the operations below live in libohref_oiio.so (ref/io/oiio/, the only target linking
// OpenImageIO), which the first call opens with dlopen. Everything ohref writes (EXR through
// OpenEXR, PNG through ref/io/png_writer.h) and the EXRs it reads need no plugin, so
// `ohref --version`, `ohref render` and `ohref golden check` never load it. It is needed for
// reading images other than EXR (`ohref diff` of PNGs, environments in HDR or PNG, `ohref pass
// --input` of a PNG), decoding BC7 textures (through OpenImageIO's DDS reader) and the labels of
// a passes sheet.
//
// The plugin is looked for, in this order: $OHREF_IMAGE_LIBRARY (a path to the file, for
// tests and unusual installs), beside the executable (the build tree: build/ohref and
// build/libohref_oiio.so), ../lib/ohref/ from the executable's folder (`cmake --install`), and
// the build tree it was built in (for programs in other build folders, such as ohref-gles).
// When none is there, the operation that needs it throws MissingLibraryError (exit 3) naming
// the file and the places tried; commands that need no plugin never notice.
//
// The plugin returns its errors as text and throws nothing; the wrappers below turn them into
// the callers' InputErrors.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace ohref::ref {

inline constexpr const char* kImageLibraryFile = "libohref_oiio.so";

// The plugin is missing or is not ohref's: ohref's installation is incomplete (exit 3).
class MissingLibraryError : public std::runtime_error {
  public:
    explicit MissingLibraryError(const std::string& message) : std::runtime_error(message) {}
};

// What an image file's header says.
struct ImageFileInfo {
    int width = 0;
    int height = 0;
    int channels = 0;
    std::vector<std::string> channelNames;  // as the reader names them ("R", "G", "B", "A", "Y")
    std::string format;                     // its sample type as OpenImageIO spells it ("uint8", "half", "float")
    bool eightBit = false;                  // samples are uint8
};

enum class ImageSamples { Float, Uint8 };

struct ImageReadRequest {
    int maxChannels = 0;  // read the first min(maxChannels, channels); 0: all
    ImageSamples samples = ImageSamples::Float;
    bool unassociatedAlpha = false;  // straight alpha left as stored (PNG, as ohref writes it)
    // Called with the header before any pixel is allocated; a non-empty result refuses the file.
    std::function<std::string(const ImageFileInfo&)> check;
};

enum class ImageReadStatus { Ok, CannotOpen, Refused, CannotDecode };

struct ImageReadResult {
    ImageReadStatus status = ImageReadStatus::Ok;
    std::string error;  // OpenImageIO's message, or the check's refusal
    ImageFileInfo info;
    int channelsRead = 0;
    std::vector<float> floats;         // ImageSamples::Float: row-major, top row first, channelsRead a pixel
    std::vector<std::uint8_t> bytes;   // ImageSamples::Uint8: the same layout
};

// One label of drawLabels: its text with its baseline's left end at (x, y), `size` pixels high.
struct TextLabel {
    int x = 0, y = 0, size = 16;
    std::string text;
};

// The plugin's table of functions (ohref_image_library_v1 returns it). The same compiler and
// standard library build both sides, so C++ types cross; the version guards against an old file.
inline constexpr int kImageLibraryVersion = 1;
struct ImageLibraryTable {
    int version;
    ImageReadResult (*readImage)(const std::string& path, const ImageReadRequest& request);
    // Decodes an in-memory DDS of width×height texels into `rgba` (4 bytes a texel, row-major);
    // "" or OpenImageIO's refusal.
    std::string (*decodeDds)(std::span<const std::uint8_t> dds, int width, int height, std::vector<std::uint8_t>& rgba);
    // Draws white labels over an RGB8 image (width×height, 3 bytes a pixel) with the font file.
    std::string (*drawLabels)(std::uint8_t* rgb, int width, int height, std::span<const TextLabel> labels,
                              const std::string& fontFile);
};

// The loaded plugin's table; loads it on the first call (thread-safe). Throws MissingLibraryError.
const ImageLibraryTable& imageLibrary();

// Where the plugin was loaded from ("" before it is loaded); for messages and tests.
std::string imageLibraryPath();

// The places searched, in order (see above).
std::vector<std::string> imageLibraryCandidates();

}  // namespace ohref::ref
