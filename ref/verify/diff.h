// ref/verify/diff.h: `ohref diff TEST REF`, the oracle a GPU backend's CI runs (docs/diff.md).
//
// Loads layers from two images (EXR: every part, a layer = the channels "<layer>.<C>"; PNG, JPEG
// and whatever else OpenImageIO reads: one layer "image", values code/max), compares each chosen
// layer channel by channel and reports max and mean absolute error, RMSE, PSNR (peak 1), the share
// of pixels over the fail and warn thresholds, the worst pixel and, for display-referred colour
// layers, the mean ꟻLIP (ref/verify/flip.h). HDR layers (HALF colour layers other than ldr_tonemap,
// ldr_fxaa, final) are compared after post/tonemap's ACESFilm and 1/2.2 gamma (exposure 1, as the
// pipeline), or raw with `raw`; LDR, FLOAT and UINT layers as stored.
//
// A pixel fails when some channel differs by more than `fail` and, for a HALF channel, also by
// more than `ulp` half-float steps (measured on the raw bits mapped to ordered integers, so the
// steps count representable halfs between the two values; −0 and +0 are 0 steps apart). With `shift` N, a
// pixel of either image passes when some pixel within Chebyshev distance N in the other image
// matches it; both directions are checked, as dEQP's position-deviation compare does. A layer
// passes when its sizes agree and its share of failing pixels is at most `allowedFailShare`.
//
// Never a silent pass (docs/diff.md "Which layers must be there"): a layer of the reference that
// the test lacks fails the diff unless it is allowed to be missing (`allowMissing`, or the
// tolerance file's "allowMissing"), and then it is reported as skipped; with `layers` chosen,
// only those must be in both. A diff that compares no layer fails. Layers only in the test, and
// tolerance entries that name a layer of neither file, are reported and do not fail.
//
// Not here: the command line (ref/app/main.cpp maps InputError to exit 2), rendering.
#pragma once

#include "ref/verify/flip.h"

#include "raster/formats.h"
#include "raster/image.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace ohref::ref {

// One layer of an image file as the diff reads it: `channels.size()` values per pixel,
// interleaved, row 0 on top. HALF channels also keep their bits (0 elsewhere) for the ulp test.
struct ImageLayer {
    std::string name;
    int width = 0, height = 0;
    std::vector<std::string> channels;
    std::vector<bool> isHalf;
    std::vector<double> values;
    std::vector<std::uint16_t> halfBits;
    bool eightBit = false;  // read from an 8-bit file (PNG, JPEG): values are code/255
    bool allHalf() const { return std::all_of(isHalf.begin(), isHalf.end(), [](bool h) { return h; }); }
};

struct ImageFile {
    std::string path;
    bool isExr = false;
    std::vector<ImageLayer> layers;  // EXR: part order, then channel-name order
};

// Reads every layer of an EXR (every part), or the one layer "image" of a PNG, JPEG or any
// other file the image plugin reads. Throws InputError naming the file.
ImageFile loadImageFile(const std::string& path);
// The indices of the layer's R, G and B channels, −1 for each it lacks.
std::array<int, 3> rgbIndices(const ImageLayer& layer);

struct DiffOptions {
    std::string test, reference;      // the two files
    std::vector<std::string> layers;  // empty or {"all"}: every layer of the reference
    bool allowMissing = false;        // reference layers absent from the test are skipped, not failed
    bool raw = false;                 // compare HDR layers without tonemapping
    int ulp = 0;                      // HALF channels: differences of up to this many half steps pass
    int shift = 0;                    // Chebyshev radius of the position-deviation search, pixels
    double fail = std::numeric_limits<double>::quiet_NaN();  // per-channel threshold; NaN: 0 (exact)
    double warn = std::numeric_limits<double>::quiet_NaN();  // reported share only; NaN: not reported
    double allowedFailShare = 0.0;    // a layer passes when at most this share of pixels fails
    std::string tolerancesFile;       // JSON, per layer; its keys override the values above
    std::string heatmapPng, jsonOut;  // optional outputs of runDiff
    std::string htmlDir;              // optional output of runDiff: the web page report (ref/verify/html_report.h)
    double flipPpd = FlipParams{}.ppd;  // ꟻLIP pixels per degree (NVIDIA's default, ref/verify/flip.h)
};

struct ChannelMetrics {
    std::string name;  // "R", "G", "B", "A" or "Y"
    double maxAbs = 0, meanAbs = 0, rmse = 0, psnr = 0;  // psnr: +inf when identical
};

// What one layer is compared with: the options, then the tolerance file's "default", then its entry.
struct LayerTolerance {
    double fail = 0, warn = std::numeric_limits<double>::quiet_NaN(), allowedFailShare = 0;
    int ulp = 0, shift = 0;
    bool raw = false;
    bool allowMissing = false;  // the test may lack the layer: then it is skipped, not failed
};

struct LayerReport {
    std::string layer;
    int width = 0, height = 0;  // the test image's size
    bool sizeMismatch = false;  // then only the sizes are reported (and pass is false)
    std::vector<ChannelMetrics> channels;
    double failShare = 0, warnShare = 0;  // warnShare: NaN when no warn threshold is set
    int worstX = -1, worstY = -1;         // largest max-over-channels error; −1 when identical
    double flipMean = std::numeric_limits<double>::quiet_NaN();  // NaN when not computed
    bool pass = false;
    std::string summary;  // one line for stdout
    LayerTolerance tolerance;  // what decided `pass`
    std::vector<float> errorMap;  // per pixel: ꟻLIP if computed, else max abs error (for the heatmap)
};

struct DiffReport {
    std::vector<LayerReport> layers;          // the compared layers, in the test file's order
    std::vector<std::string> missingLayers;   // the reference's (or chosen) layers the test lacks
    std::vector<std::string> skippedLayers;   // those of missingLayers allowed to be missing
    std::vector<std::string> testOnlyLayers;  // layers only the test has (informational)
    std::vector<std::string> unusedTolerances;  // tolerance entries naming a layer of neither file
    bool pass = false;  // some layer compared, every compared layer passes, none missing unskipped
    std::string summary;  // the verdict line, "diff: PASS: ..." or "diff: FAIL: ..."
};

// Compares the chosen layers. Throws InputError for trouble: an unreadable file, a reference
// without layers, a chosen layer the reference lacks, a bad tolerance file (unknown keys are
// named) or a bad option value. A layer the test lacks is a failure, not trouble.
DiffReport diffImages(const DiffOptions& options);

// diffImages, then the one-line summaries on stdout (a line per compared and per missing layer,
// then the verdict), the heatmap(s) and the JSON; returns 0 when the report passes, 1 otherwise.
// InputError propagates (the caller exits with 2).
int runDiff(const DiffOptions& options);

// The heatmap of one layer's error map: magma-like colours for error/scale (scale: 1 for ꟻLIP,
// the worst error otherwise) and a 12-pixel legend bar below, 0 on the left to the scale on the right.
void writeHeatmap(const std::string& pngPath, const LayerReport& layer);
// The heatmap's pixels, with the legend bar or without it (the web page's overlay); `scale`, when
// given, receives the error that maps to the ramp's top.
raster::Image<raster::Rgba8> heatmapImage(const LayerReport& layer, bool legend, double* scale = nullptr);

}  // namespace ohref::ref
