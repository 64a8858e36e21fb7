// post/bloom.h: dual-Kawase bloom on HDR_COLOR (RGBA16F), in place or into another buffer.
//
// docs/algorithms.md §3 (Bjørge 2015, "Bandwidth-Efficient Rendering"), with the choices of §9.2 and
// docs/pipeline.md §5.5:
//   bright = hdrIn where luminanceRec709(hdrIn.rgb) > threshold (strictly: "exceeds"), else 0;
//   L1 = Down(bright), L_{k+1} = Down(L_k) for k = 1..3, size_{k+1} = max(1, floor(size_k/2));
//   U4 = L4, U_k = Up(U_{k+1}) + L_k for k = 3, 2, 1 (one fp16 store of the sum);
//   bloom = Up(U1) at the internal size;  hdrOut.rgb = hdrIn.rgb + intensity·bloom.rgb.
// Down and Up are §3.1's filters with the halfpixel h = offset·(0.5/srcW, 0.5/srcH) of the texture
// being read and offset = 1 + 2·radius (radius 0: the plain 2×2-box chain). Taps are bilinear
// fetches with CLAMP_TO_EDGE (docs/algorithms.md §7.5: x = u·W − 0.5, clamp(i, 0, W − 1)), the sampler
// the engine uses for its ping-pong buffers, at the destination's texel-centre UV (x + 0.5)/dstW;
// the bilinear weights are not quantized (§9.10). Every level is an RGBA16F target: each pass's
// output goes through raster::Half::fromFloat (§7.7, §9.5), and the composite is stored the same
// way. All arithmetic is float32 in the formulas' order.
//
// Alpha: the chain filters alpha like any other channel (a GPU filters RGBA): the bright pass
// keeps a bright pixel's whole RGBA and writes (0, 0, 0, 0) elsewhere, so the levels' alpha is a
// blurred coverage of the bright pixels. The composite does not read it: hdrOut.a = hdrIn.a.
//
// Not here: the tone map (post/tonemap) and the choice of whether bloom runs (the quality preset,
// ref/). Each pixel of each level has one writer; rows are split into fixed chunks, so the output
// does not depend on the thread count.
#pragma once

#include "raster/formats.h"
#include "raster/image.h"

#include <array>

namespace ohref::post {

// docs/pipeline.md §3's defaults (the engine's setBloom).
struct BloomParams {
    float threshold = 0.9f;  // Rec.709 luminance of linear HDR that a pixel must exceed
    float intensity = 0.15f;  // scale of the bloom added to HDR
    float radius = 0.4f;      // tap spread: offset = 1 + 2·radius (docs/algorithms.md §9.2)
};

// The number of Down levels (and of Up levels) of the chain.
inline constexpr int kBloomLevels = 4;

// The levels of one bloom pass, kept so that `ohref render` can write them as EXR layers. Each step
// below resizes its image to the level's size (and leaves it alone when it already has that size).
//   bright  — the bright pass, internal size (L0 of docs/algorithms.md §3.2);
//   down[0] — L1 at ½, down[1] — L2 at ¼, down[2] — L3 at ⅛, down[3] — L4 at 1/16 (each size
//             max(1, floor(size/2)) of the one before);
//   up[k]   — U_{k+1}: up[3] = U4 (a copy of L4), up[2] = U3, up[1] = U2, up[0] = U1 (L1's size);
//   bloom   — Up(U1), internal size (before the intensity scale).
struct BloomScratch {
    raster::Image<raster::Rgba16f> bright;
    std::array<raster::Image<raster::Rgba16f>, kBloomLevels> down;
    std::array<raster::Image<raster::Rgba16f>, kBloomLevels> up;
    raster::Image<raster::Rgba16f> bloom;
};

// offset = 1 + 2·radius (docs/algorithms.md §9.2), in float32.
float bloomOffset(float radius);

// Size of the next level: max(1, floor(size/2)) (docs/algorithms.md §3.2).
inline int bloomLevelSize(int size) {
    return size / 2 > 1 ? size / 2 : 1;
}

// The bright pass: dst = src where luminanceRec709(src.rgb) > threshold, else (0, 0, 0, 0).
// src and dst have the same size (checked).
void bloomBrightPass(float threshold, raster::ImageView<const raster::Rgba16f> src,
                     raster::ImageView<raster::Rgba16f> dst);

// docs/algorithms.md §3.1 Down: (4·S(uv) + S(uv − h) + S(uv + h) + S(uv + (h.x, −h.y)) + S(uv + (−h.x, h.y)))/8
// at every texel centre of dst, h from src's size. Any sizes (bloom() passes dst = src/2).
void kawaseDown(raster::ImageView<const raster::Rgba16f> src, float offset, raster::ImageView<raster::Rgba16f> dst);

// docs/algorithms.md §3.1 Up: (S(uv ± (2h.x, 0)) + S(uv ± (0, 2h.y)) + 2·Σ S(uv + (±h.x, ±h.y)))/12 at every
// texel centre of dst, h from src's size. Any sizes (bloom() passes dst = the next larger level).
void kawaseUp(raster::ImageView<const raster::Rgba16f> src, float offset, raster::ImageView<raster::Rgba16f> dst);

// The additive variant of the chain: dst = Up(src) + add, summed in float32 and stored once, as
// one fragment shader reading both textures does. add has dst's size (checked).
void kawaseUpAdd(raster::ImageView<const raster::Rgba16f> src, float offset,
                 raster::ImageView<const raster::Rgba16f> add, raster::ImageView<raster::Rgba16f> dst);

// The composite: hdrOut.rgb = hdrIn.rgb + intensity·bloom.rgb in float32, one fp16 store;
// hdrOut.a = hdrIn.a. All three the same size (checked); hdrOut may be hdrIn.
void bloomComposite(float intensity, raster::ImageView<const raster::Rgba16f> hdrIn,
                    raster::ImageView<const raster::Rgba16f> bloom, raster::ImageView<raster::Rgba16f> hdrOut);

// The chain's steps, one per pass of the frame (ref/frame/pass_table.h: bloom_bright, bloom_down_k,
// bloom_up_k, bloom_upsample, then bloomComposite); bloom() runs them in that order.
//   bloomBrightStep:   bright = the bright pass of hdrIn, at hdrIn's size;
//   bloomDownStep(k):  L_k = down[k − 1] = Down(L_{k−1}) at max(1, floor(size/2)) of L_{k−1} (L0 = bright), k = 1..4;
//   bloomUpStep(k):    U_k = up[k − 1]: U4 = L4 (a copy), U_k = Up(U_{k+1}) + L_k for k = 3, 2, 1;
//   bloomUpsampleStep: bloom = Up(U1) at width × height (the internal size).
// Each reads only the levels the chain says (the caller has made them, or given them).
void bloomBrightStep(float threshold, raster::ImageView<const raster::Rgba16f> hdrIn, BloomScratch& scratch);
void bloomDownStep(int level, float offset, BloomScratch& scratch);
void bloomUpStep(int level, float offset, BloomScratch& scratch);
void bloomUpsampleStep(float offset, int width, int height, BloomScratch& scratch);

// The pass. hdrIn and hdrOut have the same size (checked; abort on mismatch) and may be the same
// memory (hdrIn is read only by the bright pass and, pixel by pixel, by the composite). With
// intensity 0 and a finite hdrIn, hdrOut == hdrIn bit for bit, except that −0 becomes +0 (the
// float add −0 + 0, as on the GPU); an INF in hdrIn can reach the bloom and give 0·INF = NaN.
void bloom(const BloomParams& params, raster::ImageView<const raster::Rgba16f> hdrIn, BloomScratch& scratch,
           raster::ImageView<raster::Rgba16f> hdrOut);

}  // namespace ohref::post
