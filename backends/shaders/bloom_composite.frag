#version 300 es
// backends/shaders/bloom_composite.frag (ohref-gles: shaders::kBloomCompositeFragment; WebGL: backends/webgl)
precision highp float;
uniform highp sampler2D u_hdr;
uniform highp sampler2D u_bloom;
uniform float u_intensity;
layout(location = 0) out vec4 o_hdr;
void main() {
    ivec2 xy = ivec2(gl_FragCoord.xy);
    vec4 c = texelFetch(u_hdr, xy, 0), b = texelFetch(u_bloom, xy, 0);
    // Saturated as ohref's fp16 store (forward.frag).
    o_hdr = clamp(vec4(c.r + (u_intensity * b.r), c.g + (u_intensity * b.g), c.b + (u_intensity * b.b), c.a), -65504.0, 65504.0);
}
