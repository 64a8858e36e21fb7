// ref/verify/flip.h: ꟻLIP, the perceptual difference of two display-referred images (`ohref diff`).
//
// LDR-FLIP as Andersson et al., "FLIP: A Difference Evaluator for Alternating Images", HPG 2020,
// describe it (implemented from the paper's text, no code copied):
//   colour pipeline: sRGB → linear RGB → XYZ → YCxCz; each opponent channel is filtered with the
//     contrast sensitivity function of its channel as a spatial kernel at `ppd` pixels per degree;
//     the result goes back to linear RGB, is clamped to [0,1], then to CIELAB, gets the Hunt
//     adjustment (a,b scaled by L/100), and the HyAB distance of the two images is raised to
//     qc = 0.7 and remapped with pc = 0.4, pt = 0.95 against cmax (green against blue) to [0,1];
//   feature pipeline: on the unfiltered achromatic channel, edges (first Gaussian derivative) and
//     points (second derivative) with σ = 0.5·0.082°·ppd, ΔEf = (max(|‖e_t‖−‖e_r‖|, |‖p_t‖−‖p_r‖|)/√2)^qf,
//     qf = 0.5;
//   combined: ΔE = ΔEc^(1 − ΔEf).
// Every Gaussian here is separable, and the one two-term CSF (blue–yellow) is a sum of two
// separable terms, so every filter runs as row and column passes with the paper's 2-D weights.
// Borders: every filter clamps to the edge, as NVIDIA's implementation (NVlabs/flip) does; with
// it, ohref's mean agrees with NVIDIA's tool within 1e-5 (ref/verify/flip_test.cpp).
//
// Note on the normalisation: the error is 1 exactly for the pair that defines cmax (pure green
// against pure blue); black against white gives (100^0.7 − pc·cmax)/(cmax − pc·cmax)·(1 − pt) + pt
// ≈ 0.967 at every pixel, which ref/verify/flip_test.cpp checks against that closed form.
//
// Not here: HDR-FLIP (HDR layers are tonemapped by ref/diff before they get here), choosing layers.
#pragma once

#include <numbers>
#include <vector>

namespace ohref::ref {

// The paper's constants.
struct FlipParams {
    // Pixels per degree: 0.7 m from a 0.7 m wide display of 3840 pixels, NVIDIA's default,
    // distance · (pixels / width) · π/180 = 67.0206.
    double ppd = 0.7 * (3840.0 / 0.7) * std::numbers::pi / 180.0;
};

// Per-pixel ꟻLIP error in [0,1] of `test` against `reference`, both `width`×`height`, 3 floats
// per pixel (R G B), sRGB-encoded display values in [0,1] (values outside are clamped first).
// Row-major, row 0 on top. Deterministic: every pixel has one writer, sums run in tap order.
std::vector<float> flipErrorMap(const FlipParams& params, const std::vector<float>& testRgb,
                                const std::vector<float>& referenceRgb, int width, int height);

// The mean of a map in a fixed order (row sums, then rows in order), in double.
double flipMean(const std::vector<float>& map);

}  // namespace ohref::ref
