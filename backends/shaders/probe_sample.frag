#version 300 es
// backends/shaders/probe_sample.frag (ohref-gles --probe: shaders::kProbeSampleFragment; WebGL: run.mjs --page probe.html)
//
// The implementation probe's texture tests (docs/profiles.md), into a 256×1 RGBA32F target:
// u_test 0: a 2×1 LINEAR texture (texel values 0 and 1) sampled at the weight f = 1/4 + i/4096 of
// its second texel: 256 weights over 1/16, so a filter with b-bit weights returns about 2^b/16
// distinct values (how precisely the implementation filters);
// u_test 1: a 256×1 texture sampled at texel i's centre (NEAREST): what its texels decode to
// (SRGB8_ALPHA8 codes 0…255: the precision of the sRGB decode).
precision highp float;
precision highp int;
uniform highp sampler2D u_texture;
uniform int u_test;
layout(location = 0) out vec4 o_value;
void main() {
    float i = floor(gl_FragCoord.x);
    if (u_test == 0) {
        float f = 0.25 + i / 4096.0;
        o_value = texture(u_texture, vec2((0.5 + f) * 0.5, 0.5));
    } else {
        o_value = texture(u_texture, vec2((i + 0.5) / 256.0, 0.5));
    }
}
