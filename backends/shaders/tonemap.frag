#version 300 es
// backends/shaders/tonemap.frag (ohref-gles: shaders::kTonemapFragment; WebGL: backends/webgl)
// post/tonemap.cpp: ACESFilm, pow 1/2.2, FXAA luma of the float gamma colour in alpha.
precision highp float;
uniform highp sampler2D u_hdr;
layout(location = 0) out vec4 o_ldr;
vec3 ACESFilm(vec3 x) { return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0); }
void main() {
    vec3 ldr = ACESFilm(texelFetch(u_hdr, ivec2(gl_FragCoord.xy), 0).rgb);
    vec3 gamma = pow(ldr, vec3(1.0 / 2.2));
    float luma = ((gamma.r * 0.299) + (gamma.g * 0.587)) + (gamma.b * 0.114);
    o_ldr = vec4(gamma, luma);
}
