#version 300 es
// backends/shaders/kawase_up.frag (ohref-gles: shaders::kKawaseUpFragment; WebGL: backends/webgl)
// post/bloom.cpp kawaseUpTaps (+ the next level when u_hasAdd, kawaseUpAdd).
precision highp float;
uniform highp sampler2D u_src;
uniform highp sampler2D u_add;
uniform int u_hasAdd;
uniform float u_offset;
uniform vec2 u_dstSize;
layout(location = 0) out vec4 o_colour;
vec4 tap(vec2 uv, vec2 d) { return texture(u_src, uv + vec2(d.x, -d.y)); }
void main() {
    vec2 srcSize = vec2(textureSize(u_src, 0));
    vec2 h = u_offset * vec2(0.5 / srcSize.x, 0.5 / srcSize.y);
    vec2 uv = gl_FragCoord.xy / u_dstSize;
    vec2 h2 = 2.0 * h;
    vec4 axis = tap(uv, vec2(-h2.x, 0.0));
    axis += tap(uv, vec2(h2.x, 0.0));
    axis += tap(uv, vec2(0.0, h2.y));
    axis += tap(uv, vec2(0.0, -h2.y));
    vec4 diagonal = tap(uv, vec2(-h.x, h.y));
    diagonal += tap(uv, vec2(h.x, h.y));
    diagonal += tap(uv, vec2(h.x, -h.y));
    diagonal += tap(uv, vec2(-h.x, -h.y));
    vec4 up = (axis + (2.0 * diagonal)) / 12.0;
    // The level sum can exceed its inputs: saturated as ohref's fp16 store (forward.frag).
    o_colour = clamp(u_hasAdd != 0 ? up + texelFetch(u_add, ivec2(gl_FragCoord.xy), 0) : up, -65504.0, 65504.0);
}
