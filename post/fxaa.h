// post/fxaa.h: FXAA 3.11, quality path (FXAA_PC = 1), on the LDR image.
//
// docs/algorithms.md §1 and §9.1: a port of Lottes' FxaaPixelShader (Fxaa3_11.h, `#if (FXAA_PC == 1)`,
// no gather4, FXAA_DISCARD = 0) in float32, operation for operation in the header's order: the
// early exit, the edge direction, the end-of-edge search with the preset's step table (preset 29
// for high, 15 for medium, §1.2), the subpixel blend. Every texture fetch is a bilinear fetch of
// the RGBA8 input (each channel code/255 as a float, CLAMP_TO_EDGE, docs/algorithms.md §7.5, no weight
// quantization, §9.10), at the shader's UV positions; integer-offset fetches are fetches at
// pos + offset·rcpFrame (§1.1).
//
// Rows: ohref images keep row 0 at the TOP; the shader runs in GL's window order, row 0 at the
// BOTTOM (docs/algorithms.md §7.1). The port keeps GL's coordinates throughout (pos.y = (jGL + 0.5)/H
// with jGL = H − 1 − y) and only the sampler maps a GL row to an image row. So the shader's "N"
// (offset y = −1) is the image row BELOW (y + 1), its "S" the image row above, and the
// tie-breaks horzSpan (≥), pairN (≥) and directionN (<) fall as on the GPU (§1.4).
//
// What is stored: the shader returns float4(fetch(posM).rgb, lumaM) on the filtered path and the
// centre fetch rgbyM on the early exit; the pass stores each channel with raster::toUnorm8. With
// luma from alpha (the default, §9.1) the stored alpha is therefore the input alpha of the pixel
// on both paths. With lumaFromGreen, a filtered pixel's alpha is its green (lumaM), as the shader
// returns it; an early-exit pixel keeps its alpha.
//
// Not here: writing the luma (post/tonemap writes it into alpha), the canvas alpha = 1 (the blit).
// Pixels are independent; rows are split into fixed chunks, so the output does not depend on the
// thread count.
#pragma once

#include "raster/formats.h"
#include "raster/image.h"

namespace ohref::post {

// §1.2 / §9.1: P29 = high (12 steps), P15 = medium (8 steps).
enum class FxaaPreset { P15, P29 };

// §1.1 defaults, the header's documented ones.
struct FxaaParams {
    FxaaPreset preset = FxaaPreset::P29;
    float subpix = 0.75f;             // fxaaQualitySubpix
    float edgeThreshold = 0.166f;     // fxaaQualityEdgeThreshold
    float edgeThresholdMin = 0.0833f; // fxaaQualityEdgeThresholdMin
    // FXAA_GREEN_AS_LUMA: false reads luma from alpha (ohref's choice, §9.1); true reads green
    // (§1.5 image C tells the two apart).
    bool lumaFromGreen = false;
};

// What one pixel decided, for tests and for replaying one pixel (docs/architecture.md §5). Distances are in
// texels along the edge (the shader's UV distance times W or H); the rest are the shader's values.
struct FxaaTrace {
    bool earlyExit = false;
    bool horzSpan = false;
    bool pairN = false;
    bool goodSpan = false;
    float subpixC = 0.0f;
    float subpixH = 0.0f;
    float dstNTexels = 0.0f;
    float dstPTexels = 0.0f;
    float pixelOffset = 0.0f;        // 0.5 − dst/spanLength
    float pixelOffsetSubpix = 0.0f;  // max(goodSpan ? pixelOffset : 0, subpixH)
};

// One output pixel, as the float4 FxaaPixelShader returns (before the unorm8 store). (x, y) is
// the image pixel, row 0 at the top. `trace`, when given, receives the pixel's decisions.
raster::Rgba32f fxaaPixel(const FxaaParams& params, raster::ImageView<const raster::Rgba8> ldrIn, int x, int y,
                          FxaaTrace* trace = nullptr);

// The pass. ldrIn and ldrOut must have the same size and must not overlap (checked; abort).
// The early exit runs in the best vector form the CPU has (post/fxaa_simd.h), with
// fxaaReference's bits; the pixels past it run the scalar shader.
void fxaa(const FxaaParams& params, raster::ImageView<const raster::Rgba8> ldrIn,
          raster::ImageView<raster::Rgba8> ldrOut);

// The scalar pass, one pixel at a time: the reference the vector form is tested against.
void fxaaReference(const FxaaParams& params, raster::ImageView<const raster::Rgba8> ldrIn,
                   raster::ImageView<raster::Rgba8> ldrOut);

}  // namespace ohref::post
