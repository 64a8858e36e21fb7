// post/sss.h: the separable subsurface-scattering blur of skin and its lighting composite.
//
// docs/pipeline.md §5.5, docs/algorithms.md §2 (Jimenez et al., iryoku/separable-sss) with the decisions
// of docs/algorithms.md §9.7. SSS_ACCUM (RGB16F, the diffuse radiance of skin pixels) is blurred with
// the sum-of-Gaussians skin kernel (sssKernel, a port of SeparableSSS::calculateKernel, §2.2):
// horizontally into SssScratch::horizontal (RGB16F, a store rounds as the GPU's), then vertically
// into SSS_BLURRED (RGB16F), each pass as SSSSBlurPS (§2.3) with follow-surface on. Then
// sssComposite adds strength·(blurred − SSS_ACCUM) to HDR_COLOR on skin pixels.
//
// Decisions (beyond §9.7, and how §9.7 is read):
//   - Pixel space. The step is isotropic in pixels, step_px = finalStep·H, with finalStep the
//     shader's UV step (sssFinalStep) and H the image height (§9.7). A tap of offset a from the
//     pixel (x, y) is read at texel coordinate x + a·step_px (horizontal pass; y likewise in the
//     vertical pass), i.e. the sampler's u·W − 0.5 with u = (x + 0.5 + a·step_px)/W, computed in
//     pixels rather than through u. The other axis is exactly on a pixel centre.
//   - Bilinear fetch (LINEAR, CLAMP_TO_EDGE, §7.5): texels i0 = floor(p) and i0 + 1, clamped to
//     the image, weighted (1 − α) and α, α = p − i0, full float weights (§9.10).
//   - Skin-only reads combined with bilinear: the test is per texel of the footprint. Each of the
//     two texels that is not skin contributes the centre pixel's colour (colorM) and depth
//     (depthM) instead of its own. So a tap wholly on non-skin takes the centre colour, as §9.7
//     says, and a tap straddling the skin's edge blends towards the centre colour instead of
//     reading the zeros SSS_ACCUM holds off skin.
//   - Follow surface (§2.3, on by §9.7): the tap's depth is the same bilinear fetch of
//     view_depth (with the substitution above); s = saturate(300·d2pw·width·|depthM − depth|);
//     C ← mix(C, colorM, s), GLSL's mix x·(1 − a) + y·a (the engine is WebGL2).
//   - Strength source (colorM.a or a strength texture in the original) is 1 on every skin
//     pixel: the skin mask plays the stencil, and the job's strength is the composite's mix
//     factor instead (§9.7).
//   - Non-skin pixels of the scratch and of SSS_BLURRED are copies of SSS_ACCUM, so
//     blurred − SSS_ACCUM is exactly 0 there.
//   - A skin pixel must have a finite view depth > 0 (checked; abort with the pixel).
//
// Not here: the forward pass that writes SSS_ACCUM, the skin mask and view_depth
// (shading/forward.h), transmittance (SSSSTransmittance is not part of the frame). Every pixel is
// independent within a pass; rows are split into fixed chunks, so the output does not depend on
// the thread count.
#pragma once

#include "raster/formats.h"
#include "raster/image.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ohref::post {

// docs/algorithms.md §2.1: the SeparableSSS constructor's defaults.
inline constexpr glm::vec3 kSssDefaultFalloff{1.0f, 0.37f, 0.3f};
inline constexpr glm::vec3 kSssDefaultKernelStrength{0.48f, 0.41f, 0.28f};
// docs/algorithms.md §2.3: SSSS_FOLLOW_SURFACE's constant, 300·d2pw·width·|Δdepth|.
inline constexpr float kSssFollowSurfaceScale = 300.0f;

// docs/algorithms.md §2.2, SeparableSSS::calculateKernel in float32: taps entries, each rgb = the
// per-channel weight and a = the offset (in units of finalStep), in the original's order
// [0, −RANGE, …, +RANGE]; each channel sums to 1. taps must be odd and ≥ 3 (abort otherwise).
std::vector<glm::vec4> sssKernel(int taps, glm::vec3 falloff = kSssDefaultFalloff,
                                 glm::vec3 strength = kSssDefaultKernelStrength);

struct SssParams {
    int taps = 25;                  // 25 at high, 17 at medium (§9.7); odd, ≥ 3
    float widthMetres = 0.012f;     // the job's sss.width (sssWidth, §2.1)
    float strength = 0.6f;          // the job's sss.strength: the composite's mix factor (§9.7)
    float fovYDegrees = 20.0f;      // the job camera's vertical fov; 20° is SSSS_FOVY's default
    glm::vec3 falloff = kSssDefaultFalloff;                 // kernel falloff (§2.1)
    glm::vec3 kernelStrength = kSssDefaultKernelStrength;   // kernel strength (§2.1)
    bool followSurface = true;      // SSSS_FOLLOW_SURFACE (§9.7: on)
};

// A pass's input as planes of float32 (exact: every half is a float), r, g, b and the skin depth
// (the view depth on skin pixels, kSssNotSkin elsewhere), each width × height, then padding
// (post/sss_simd.h). Scratch: sssBlurPass (re)fills it.
struct SssPlanes {
    raster::PixelVector<float> values;
    int width = 0, height = 0;
};

// The floats SssPlanes holds for a width × height pass. sssBlurPass resizes the planes within
// their capacity (touching nothing), so a caller may reserve them for a later pass too.
std::size_t sssPlaneFloats(int width, int height);

struct SssScratch {
    raster::Image<raster::Rgb16f> horizontal;  // the temp RT; (re)sized by sssBlur
    SssPlanes decoded;                         // each pass's input decoded to float32 planes
};

// docs/algorithms.md §2.3: distanceToProjectionWindow = 1/tan(0.5·radians(fovY)), float32.
float sssDistanceToProjectionWindow(float fovYDegrees);

// docs/algorithms.md §2.3, in the shader's order: ((sssWidth·(d2pw/depthM))·strengthSource)·(1.0/3.0),
// the step in UV units.
float sssFinalStep(float sssWidth, float distanceToProjectionWindow, float depthM, float strengthSource = 1.0f);

// docs/algorithms.md §9.7: the step in pixels, sssFinalStep(...)·H with H the image height.
float sssStepPx(float sssWidth, float distanceToProjectionWindow, float depthM, int height);

// docs/algorithms.md §2.3 follow surface: saturate(300·d2pw·sssWidth·|depthM − depth|).
float sssFollowSurface(float distanceToProjectionWindow, float sssWidth, float depthM, float depth);

enum class SssDirection { Horizontal, Vertical };

// One SSSSBlurPS pass (§2.3: dir = (1, 0), then (0, 1)): every skin pixel of `in` blurred along
// `direction`, every other pixel copied from `in`. `decoded` is scratch (resized as needed). All
// views have the same size (checked; abort on mismatch); out must not overlap in. The rows run
// in the best vector form the CPU has (post/sss_simd.h), with the bits of sssBlurPassReference.
void sssBlurPass(const SssParams& params, SssDirection direction, raster::ImageView<const raster::Rgb16f> in,
                 raster::ImageView<const std::uint8_t> skinMask, raster::ImageView<const float> viewDepth,
                 SssPlanes& decoded, raster::ImageView<raster::Rgb16f> out);

// The scalar pass, one pixel at a time: the reference the vector form is tested against.
void sssBlurPassReference(const SssParams& params, SssDirection direction, raster::ImageView<const raster::Rgb16f> in,
                          raster::ImageView<const std::uint8_t> skinMask, raster::ImageView<const float> viewDepth,
                          raster::ImageView<raster::Rgb16f> out);

// The blur: horizontal pass into scratch.horizontal, vertical pass into sssBlurred. All views
// have the same size (checked; abort on mismatch). sssBlurred may be sssAccum's buffer: the
// vertical pass reads only the scratch, the mask and the depth.
void sssBlur(const SssParams& params, raster::ImageView<const raster::Rgb16f> sssAccum,
             raster::ImageView<const std::uint8_t> skinMask, raster::ImageView<const float> viewDepth,
             SssScratch& scratch, raster::ImageView<raster::Rgb16f> sssBlurred);

// docs/pipeline.md §5.5: on skin pixels rgb = hdr + strength·(blurred − accum), per channel in
// float32, stored RGBA16F; alpha and every non-skin pixel are copied bit for bit. Same sizes
// (checked). hdrOut may be hdrIn (each pixel reads only itself).
void sssComposite(const SssParams& params, raster::ImageView<const raster::Rgba16f> hdrIn,
                  raster::ImageView<const raster::Rgb16f> sssAccum, raster::ImageView<const raster::Rgb16f> sssBlurred,
                  raster::ImageView<const std::uint8_t> skinMask, raster::ImageView<raster::Rgba16f> hdrOut);

}  // namespace ohref::post
