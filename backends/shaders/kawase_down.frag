#version 300 es
// backends/shaders/kawase_down.frag (ohref-gles: shaders::kKawaseDownFragment; WebGL: backends/webgl)
// post/bloom.cpp kawaseDown: halfpixel h = offset·(0.5/srcW, 0.5/srcH), taps in ohref's order.
precision highp float;
uniform highp sampler2D u_src;
uniform float u_offset;
uniform vec2 u_dstSize;
layout(location = 0) out vec4 o_colour;
vec4 tap(vec2 uv, vec2 d) { return texture(u_src, uv + vec2(d.x, -d.y)); }  // image y is −GL y
void main() {
    vec2 srcSize = vec2(textureSize(u_src, 0));
    vec2 h = u_offset * vec2(0.5 / srcSize.x, 0.5 / srcSize.y);
    vec2 uv = gl_FragCoord.xy / u_dstSize;
    vec4 sum = tap(uv, vec2(0.0)) * 4.0;
    sum += tap(uv, -h);
    sum += tap(uv, h);
    sum += tap(uv, vec2(h.x, -h.y));
    sum += tap(uv, vec2(-h.x, h.y));
    o_colour = sum / 8.0;
}
