// ref/verify/diff_output.cpp: what `ohref diff` writes (docs/diff.md "Metrics"): the summary
// lines on stdout, the heatmap PNGs and the JSON report of a DiffReport.
#include "ref/verify/diff.h"

#include "raster/check.h"
#include "raster/image.h"
#include "ref/io/atomic_file.h"
#include "ref/io/output.h"
#include "ref/io/text.h"
#include "ref/verify/html_report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>

namespace ohref::ref {

namespace {

// A magma-like ramp: five colours sampled by eye from matplotlib's "magma" (black, purple,
// magenta-red, orange, pale yellow), interpolated linearly in sRGB.
std::array<std::uint8_t, 3> rampColour(double t) {
    static constexpr std::array<std::array<double, 3>, 5> kStops{
        {{0, 0, 4}, {81, 18, 124}, {183, 55, 121}, {252, 137, 97}, {252, 253, 191}}};
    t = std::clamp(std::isnan(t) ? 1.0 : t, 0.0, 1.0) * 4.0;
    const int i = std::min(3, static_cast<int>(t));
    const double f = t - i;
    std::array<std::uint8_t, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::lround(kStops[i][k] + f * (kStops[i + 1][k] - kStops[i][k])));
    return c;
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json toJson(const DiffOptions& o, const DiffReport& report) {
    nlohmann::json layers = nlohmann::json::array();
    for (const LayerReport& l : report.layers) {
        nlohmann::json channels = nlohmann::json::array();
        for (const ChannelMetrics& c : l.channels)
            channels.push_back({{"name", c.name}, {"maxAbs", c.maxAbs}, {"meanAbs", c.meanAbs}, {"rmse", c.rmse},
                                {"psnr", number(c.psnr)}});
        layers.push_back({{"layer", l.layer}, {"width", l.width}, {"height", l.height}, {"sizeMismatch", l.sizeMismatch},
                          {"channels", channels}, {"failShare", l.failShare}, {"warnShare", number(l.warnShare)},
                          {"worst", {l.worstX, l.worstY}}, {"flipMean", number(l.flipMean)}, {"pass", l.pass},
                          {"summary", l.summary}});
    }
    return {{"test", o.test}, {"reference", o.reference}, {"pass", report.pass}, {"summary", report.summary},
            {"layers", layers}, {"missingLayers", report.missingLayers}, {"skippedLayers", report.skippedLayers},
            {"testOnlyLayers", report.testOnlyLayers}, {"unusedTolerances", report.unusedTolerances},
            {"note", "psnr null: identical; flipMean null: not computed (not a display-referred colour layer); "
                     "missingLayers: of the reference, absent from the test; skippedLayers: those allowed to be missing"}};
}

}  // namespace

raster::Image<raster::Rgba8> heatmapImage(const LayerReport& layer, bool legend, double* scaleOut) {
    const int legendRows = legend ? 12 : 0;
    const int w = layer.width, h = layer.height;
    OHREF_CHECK(layer.errorMap.size() == static_cast<std::size_t>(w) * h, "heatmap: an error map of the layer's size");
    double scale = 1.0;  // ꟻLIP is in [0, 1]; an abs error map is scaled by its worst finite value
    if (std::isnan(layer.flipMean)) {
        scale = 0.0;
        for (float e : layer.errorMap)
            if (std::isfinite(e)) scale = std::max(scale, static_cast<double>(e));
        if (scale == 0.0) scale = 1.0;
    }
    if (scaleOut) *scaleOut = scale;
    raster::Image<raster::Rgba8> image(w, h + legendRows);
    for (int y = 0; y < h + legendRows; ++y)
        for (int x = 0; x < w; ++x) {
            const double t = y < h ? layer.errorMap[static_cast<std::size_t>(y) * w + x] / scale
                                   : (w > 1 ? static_cast<double>(x) / (w - 1) : 0.0);
            const auto c = y == h ? std::array<std::uint8_t, 3>{255, 255, 255} : rampColour(t);  // a white rule above the bar
            image(x, y) = raster::Rgba8{c[0], c[1], c[2], 255};
        }
    return image;
}

void writeHeatmap(const std::string& pngPath, const LayerReport& layer) { writePng(pngPath, heatmapImage(layer, true)); }

int runDiff(const DiffOptions& options) {
    const DiffReport report = diffImages(options);
    for (const LayerReport& l : report.layers) std::printf("%s\n", l.summary.c_str());
    for (const std::string& name : report.missingLayers) {
        const bool skipped = std::find(report.skippedLayers.begin(), report.skippedLayers.end(), name) != report.skippedLayers.end();
        std::printf("%s: %s\n", name.c_str(), skipped ? "SKIPPED: missing from the test (allowed)" : "FAIL: missing from the test");
    }
    for (const std::string& name : report.testOnlyLayers) std::printf("%s: only in the test, not compared\n", name.c_str());
    if (!report.unusedTolerances.empty())
        std::printf("note: %s: entries that match no layer of either file (not used): %s\n", options.tolerancesFile.c_str(),
                    joinNames(report.unusedTolerances).c_str());
    std::printf("%s\n", report.summary.c_str());
    if (!options.heatmapPng.empty()) {
        const std::filesystem::path path(options.heatmapPng);
        for (const LayerReport& l : report.layers) {
            if (l.errorMap.empty()) continue;
            // One layer: the path as given; several: "<stem>.<layer><ext>" beside it.
            const std::string out = report.layers.size() == 1
                                        ? options.heatmapPng
                                        : (path.parent_path() / (path.stem().string() + "." + l.layer + path.extension().string())).string();
            writeHeatmap(out, l);
        }
    }
    if (!options.jsonOut.empty()) writeFileAtomic(options.jsonOut, toJson(options, report).dump(2) + "\n");
    if (!options.htmlDir.empty()) writeDiffHtml(options, report);
    std::fflush(stdout);
    return report.pass ? 0 : 1;
}

}  // namespace ohref::ref
