#version 300 es
// backends/shaders/blit.frag (ohref-gles: shaders::kBlitFragment; WebGL: backends/webgl)
// post/upscale.cpp: equal sizes copy, otherwise bilinear at the destination's pixel centre; alpha 1.
precision highp float;
uniform highp sampler2D u_ldr;
uniform vec2 u_dstSize;
layout(location = 0) out vec4 o_final;
void main() {
    ivec2 srcSize = textureSize(u_ldr, 0);
    vec3 c = ivec2(u_dstSize) == srcSize ? texelFetch(u_ldr, ivec2(gl_FragCoord.xy), 0).rgb
                                          : texture(u_ldr, gl_FragCoord.xy / u_dstSize).rgb;
    o_final = vec4(c, 1.0);
}
