// backends/gles/probe.h: the implementation probe, which measures the choices an implementation
// profile names (ref/frame/profile.h, docs/profiles.md) on a real GL ES 3.0 or WebGL 2.
//
// Five small renders with backends/shaders/probe_*: fp16 and unorm8 stores of chosen values,
// left edges 0.75·2^−j pixel right of a pixel centre (the sub-pixel bits), one off-grid triangle's
// interpolated weight and depth (from snapped or unsnapped corners), two depths 2⁻²⁷ apart (a
// 24-bit or a float32 depth buffer), and bilinear weights and the sRGB decode of textures. The
// read-backs (ProbeReadback, in GL's row order, bottom first) are what the WebGL runner's probe
// writes as JSON too (backends/webgl/probe.js); classifyProbe turns them into a profile, so both
// backends are judged by one piece of code.
#pragma once

#include "ref/frame/profile.h"

#include <string>
#include <vector>

namespace ohref::gles {

struct ProbeReadback {
    std::string renderer;                 // GL_RENDERER and GL_VERSION, or the browser's
    int subPixelBitsQuery = -1;           // glGetIntegerv(GL_SUBPIXEL_BITS)
    std::vector<float> halfStore;         // 16: probe_store.frag's kHalf values after an RGBA16F store (R)
    std::vector<int> unorm8Store;         // 8: kUnorm values after an RGBA8 store (R code)
    std::vector<int> coverage;            // 6: pixel 0 of GL row r covered (1) or not (0)
    std::vector<float> interpolation;     // 8×8×2, GL rows bottom first: weight, depth; NaN where not covered
    std::vector<int> depthColumns;        // 8: the second, nearer draw passed the depth test (1)
    std::vector<float> filterRgba8;       // 256: bilinear result (R) per weight; empty when not probed
    std::vector<float> filterRgba16f;
    std::vector<float> filterRgba32f;     // empty without OES_texture_float_linear
    std::vector<float> srgbDecode;        // 256: SRGB8_ALPHA8 code i decoded (R)
};

// The probe's input values, the same as probe_store.frag's constants (a test compares them).
extern const float kProbeHalfValues[16];
extern const float kProbeUnormValues[8];

// Runs the probe in the current GL context (EglContext). Throws GlError on a GL failure.
ProbeReadback runProbe();

// The read-backs as JSON, and back; a bad file is InputError naming it and the field.
std::string probeToJson(const ProbeReadback& probe);
ProbeReadback parseProbe(const std::string& text, const std::string& file);

// The profile the read-backs show, named `name`: fp16 store rules and sub-pixel bits emulated,
// the rest recorded with what was measured. Throws InputError when a store rule is none that ohref
// can emulate (it names the values that showed it).
ref::Profile classifyProbe(const ProbeReadback& probe, const std::string& name, const std::string& probeName);

// A table of what was measured, for the terminal.
std::string describeProbe(const ProbeReadback& probe, const ref::Profile& profile);

}  // namespace ohref::gles
