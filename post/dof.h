// post/dof.h: depth of field on HDR_COLOR (RGBA16F): a bokeh gather over background pixels only.
//
// docs/algorithms.md §9.6 (the model chosen among §8.2's) and docs/pipeline.md §5.6:
//   coc_px = maxBlur·saturate((|d − focalDistance| − focalRange)/focalRange),
// d the linear view depth (metres) of the background pixel being written. The gather takes the
// centre tap and 32 taps on the golden-angle spiral r_i = sqrt((i + 0.5)/32)·coc_px,
// θ_i = i·2.399963230 rad, each a bilinear fetch of hdrIn with CLAMP_TO_EDGE (§7.5,
// x = u·W − 0.5, weights not quantized, §9.10). A tap has weight 1 when the pixel NEAREST to it
// (§7.5 NEAREST, i = floor(u·W) clamped to the edge) is background, else 0; the centre tap always
// counts (the pixel itself is background). Result = Σ weight·tap / Σ weight, stored through
// raster::Half::fromFloat (§7.7, §9.5).
//
// Decisions:
//  * Character pixels (backgroundMask 0) are copied bit for bit: "never changed" (§9.6).
//  * A background pixel whose coc_px is 0 (inside the focal range, or a NaN CoC) is copied bit for
//    bit too: every tap would land on the centre, and a mean of 33 equal floats need not return
//    the same float, nor the same half after the toward-zero store.
//  * As §9.6 says, only the tap's NEAREST pixel is classified; its bilinear footprint may still
//    include up to half a texel of a neighbouring character pixel, as the GPU's LINEAR colour
//    fetch next to a NEAREST mask fetch would.
//  * Tap positions are in pixels: p = (x + 0.5 + r_i·cos θ_i, y + 0.5 + r_i·sin θ_i), so u·W = p
//    (the texel-size multiply and divide fold away), bilinear at p − 0.5. The spiral's x axis is
//    +x of the image and its y axis is +row; the disc is symmetric enough that this only fixes
//    which bits come out.
//  * Bilinear is GLSL mix(mix(t00, t10, α), mix(t01, t11, α), β), mix(a, b, t) = a·(1 − t) + b·t,
//    as the rest of ohref filters (shading/cubemap.cpp, post/bloom).
//  * Alpha is gathered like r, g and b (the shader averages RGBA): a constant alpha stays
//    constant (to one fp16 ulp, as the colour).
//  * Clear pixels: viewDepth holds the linear depth of drawn pixels. Where nothing was drawn the
//    caller may leave any value that is not a finite positive number (0 or +INF from a cleared
//    buffer); such a depth is read as clearDepthMetres (the far plane). A caller that linearises
//    a cleared depth buffer (z_w = 1) gets the far plane anyway.
//  * The sums run in tap order (centre, then i = 0 … 31), float32.
//
// Not here: whether DoF runs (enabled and the quality preset, ref/), building the mask (from the
// meshes' extras.background, ref/) and linearising depth. hdrIn and hdrOut must be different
// buffers (the gather reads neighbours). Rows are split into fixed chunks, so the output does not
// depend on the thread count.
#pragma once

#include "raster/formats.h"
#include "raster/image.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>

namespace ohref::post {

// docs/pipeline.md §3's defaults (the engine's setDoF).
struct DofParams {
    float focalDistance = 1.2f;  // metres from the camera, along the view axis
    float focalRange = 0.3f;     // metres either side of focalDistance that stay sharp; > 0
    float maxBlur = 8.0f;        // CoC radius in pixels (internal resolution) at full blur; ≥ 0
};

// §9.6's taps: 32 on the spiral, plus the centre tap.
inline constexpr int kDofTaps = 32;
inline constexpr float kGoldenAngle = 2.399963230f;

// docs/algorithms.md §9.6: coc_px = maxBlur·saturate((|d − focalDistance| − focalRange)/focalRange),
// float32 in that order; saturate is GPU clamp (a NaN gives 0).
float circleOfConfusion(const DofParams& params, float viewDepthMetres);

// docs/algorithms.md §8.2/§9.6: tap i of n on the golden-angle spiral of radius radiusPx, in pixels:
// r = sqrt((i + 0.5)/n)·radiusPx, θ = i·2.399963230, (r·cos θ, r·sin θ) in float32.
glm::vec2 goldenSpiralTap(int i, int n, float radiusPx);

// The vector gather's scratch: hdrIn as float32 r, g, b and a planes and each pixel's CoC (−1 on
// character pixels, so one plane also classifies a tap's nearest pixel), each width × height,
// then padding (post/dof_simd.h). dof (re)sizes it within its capacity and never shrinks it: a
// caller that keeps one (the frame, ref/frame/frame_passes.h) allocates nothing per call.
struct DofScratch {
    raster::PixelVector<float> planes;
};

// The floats a DofScratch holds for a width × height pass (the memory plan counts them).
std::size_t dofScratchFloats(int width, int height);

// The pass. All views must have the same size (checked; abort on mismatch), hdrOut must not be
// hdrIn, params must be finite with focalRange > 0 and maxBlur ≥ 0 (checked).
// backgroundMask: 1 = background (the clear colour or a background mesh), 0 = character.
// The gather runs in the best vector form the CPU has (post/dof_simd.h), with dofReference's bits.
void dof(const DofParams& params, float clearDepthMetres, raster::ImageView<const raster::Rgba16f> hdrIn,
         raster::ImageView<const std::uint8_t> backgroundMask, raster::ImageView<const float> viewDepth,
         DofScratch& scratch, raster::ImageView<raster::Rgba16f> hdrOut);

// The scalar pass, one pixel at a time: the reference the vector form is tested against.
void dofReference(const DofParams& params, float clearDepthMetres, raster::ImageView<const raster::Rgba16f> hdrIn,
                  raster::ImageView<const std::uint8_t> backgroundMask, raster::ImageView<const float> viewDepth,
                  raster::ImageView<raster::Rgba16f> hdrOut);

}  // namespace ohref::post
