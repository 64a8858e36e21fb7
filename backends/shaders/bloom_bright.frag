#version 300 es
// backends/shaders/bloom_bright.frag (ohref-gles: shaders::kBloomBrightFragment; WebGL: backends/webgl)
precision highp float;
uniform highp sampler2D u_hdr;
uniform float u_threshold;
layout(location = 0) out vec4 o_bright;
void main() {
    vec4 c = texelFetch(u_hdr, ivec2(gl_FragCoord.xy), 0);
    float luminance = ((0.2126 * c.r) + (0.7152 * c.g)) + (0.0722 * c.b);
    o_bright = luminance > u_threshold ? c : vec4(0.0);
}
