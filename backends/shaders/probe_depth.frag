#version 300 es
// backends/shaders/probe_depth.frag (ohref-gles --probe: shaders::kProbeDepthFragment; WebGL: run.mjs --page probe.html)
//
// The depth-precision test (docs/profiles.md) on an 8×1 RGBA8 target with a DEPTH_COMPONENT24
// attachment, depth test LESS: the first draw (u_pass 0, black) writes depth b_i = 2⁻⁵ + i·2⁻²⁰ in
// column i, the second (u_pass 1, white) b_i − 2⁻²⁷. A 24-bit buffer holds both as one code (or
// two, where a code boundary lies between them: about one column in eight); a float32 buffer holds
// them apart, and every column turns white.
precision highp float;
precision highp int;
uniform int u_pass;
layout(location = 0) out vec4 o_colour;
void main() {
    float base = 0.03125 + floor(gl_FragCoord.x) * 9.5367431640625e-07;  // 2⁻⁵ + i·2⁻²⁰, exact
    gl_FragDepth = u_pass == 0 ? base : base - 7.450580596923828e-09;    // − 2⁻²⁷, exact
    o_colour = vec4(float(u_pass));
}
