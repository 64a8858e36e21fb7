// ref/verify/report_images.h: how the web page report (ref/verify/html_report.h) shows a layer:
// the kind of each layer, its display image as the page's PNGs hold it, and its values as the
// page's pixel readout reads them.
//
// Display (docs/diff.md "The web page report"): HDR colour layers through the pipeline's tonemap
// (post/tonemap's ACESFilm, then pow(·, 1/2.2), exposure 1, rounded to unorm8 as the tonemap pass
// stores); LDR layers and 8-bit images as their codes; depth-like values (depth, view_depth,
// shadow_depth and other one-channel floats) through a viridis-like ramp over the finite range of
// reference and test together, so equal values get equal colours in both; masks (0/1) as two
// colours; IDs (triangle_id, UINT) as a colour per ID from a hash, 0xFFFFFFFF (no triangle) black.
// Not here: choosing layers, writing files.
#pragma once

#include "ref/verify/diff.h"

#include <string>

namespace ohref::ref {

enum class LayerKind { Hdr, Ldr, Depth, Mask, Id };

// "hdr", "ldr", "depth", "mask", "id": the names the page reads.
const char* layerKindName(LayerKind kind);

// From the frame's buffer table when the name is one of its buffers, else from the channels
// (R, G, B: colour, HDR when every channel is HALF and the file is an EXR) and the values (one
// channel of only 0 and 1: a mask).
LayerKind layerKind(const ImageLayer& layer);

// The false-colour range of a Depth layer: the finite values of both layers (`b` may be null).
struct DisplayRange {
    double low = 0, high = 1;
};
DisplayRange displayRange(const ImageLayer& a, const ImageLayer* b);

// The display image of a layer, opaque (alpha is not shown).
raster::Image<raster::Rgba8> displayImage(const ImageLayer& layer, LayerKind kind, DisplayRange range);

// The layer's values for the page: `type` "f16" (the HALF bits), "u8" (unorm8 codes of an LDR
// layer or an 8-bit file), "u32" (IDs) or "f32", and the little-endian bytes in base64, one value
// per pixel and channel, interleaved, row 0 on top.
struct LayerValues {
    std::string type;
    std::string base64;
};
LayerValues layerValues(const ImageLayer& layer, LayerKind kind);

// RFC 4648 base64 with padding.
std::string base64Encode(const void* data, std::size_t size);

}  // namespace ohref::ref
