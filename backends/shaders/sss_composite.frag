#version 300 es
// backends/shaders/sss_composite.frag (ohref-gles: shaders::kSssCompositeFragment; WebGL: backends/webgl)
precision highp float;
uniform highp sampler2D u_hdr;
uniform highp sampler2D u_accum;
uniform highp sampler2D u_blurred;
uniform highp sampler2D u_surface;
uniform float u_strength;
layout(location = 0) out vec4 o_hdr;
void main() {
    ivec2 xy = ivec2(gl_FragCoord.xy);
    vec4 hdr = texelFetch(u_hdr, xy, 0);
    if (texelFetch(u_surface, xy, 0).g == 0.0) { o_hdr = hdr; return; }
    vec3 d = texelFetch(u_blurred, xy, 0).rgb - texelFetch(u_accum, xy, 0).rgb;
    o_hdr = vec4(clamp(hdr.rgb + u_strength * d, -65504.0, 65504.0), hdr.a);  // saturated as forward.frag's
}
