// shading/color.h: colour encodings at the boundary between job/texture data and shading math.
//
// docs/pipeline.md §1: a hex colour ("#fff5e6") is sRGB-encoded and converted to linear
// with the exact sRGB curve before use; docs/algorithms.md §7.6 gives the curve and its test values
// (decode per texel before filtering, "an exact 256-entry table"). This unit also holds the
// Rec.709 luminance used by the bloom bright pass (docs/algorithms.md §9.2).
//
// Not here: the display encode pow(c, 1/2.2) after ACES (post/tonemap), the FXAA luma
// (post/fxaa), and unorm8/fp16 stores (raster/). Parsing reports failure as an empty optional;
// turning that into a message with a place is the caller's job (ref/scene/job.cpp).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <string_view>

namespace ohref::shading {

// sRGB-encoded [0, 1] to linear (docs/algorithms.md §7.6). Exact curve, evaluated in double and
// rounded once to float.
float srgbToLinear(float c);
glm::vec3 srgbToLinear(glm::vec3 c);

// Linear to sRGB-encoded (docs/algorithms.md §7.6 "Encode"), for sRGB render targets only; evaluated
// in double and rounded once. Inputs outside [0, 1] follow the formula (no clamping).
float linearToSrgb(float linear);

// An 8-bit sRGB value to linear: the exact table a GPU uses for SRGB8 formats, i.e.
// srgbToLinear(v / 255) with v / 255 taken in double, rounded once to float. This can differ by
// one float ulp from srgbToLinear(float(v / 255.0)), which rounds twice.
float srgb8ToLinear(std::uint8_t v);

// Parses "#rrggbb" or "#rrggbbaa" (hex digits in either case) into the sRGB-encoded components
// byte / 255 in [0, 1]; alpha, when present, is linear coverage and 1 when absent. Anything else
// (no '#', other lengths, non-hex digits, spaces) gives nullopt.
std::optional<glm::vec4> parseHexColor(std::string_view hex);

// A hex colour as linear RGB (docs/pipeline.md §1): each byte through srgb8ToLinear.
// Accepts what parseHexColor accepts; any alpha is ignored.
std::optional<glm::vec3> hexToLinear(std::string_view hex);

// A hex colour as linear RGBA: rgb through srgb8ToLinear, alpha = byte / 255 as is (1 when
// absent). What a job's "background" hex means.
std::optional<glm::vec4> hexToLinearRgba(std::string_view hex);

// Rec.709 / sRGB-primaries luminance of linear RGB, summed in the order r, g, b in float
// (docs/algorithms.md §9.2 bright pass).
float luminanceRec709(glm::vec3 linear);

}  // namespace ohref::shading
