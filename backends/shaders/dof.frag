#version 300 es
// backends/shaders/dof.frag (ohref-gles: shaders::kDofFragment; WebGL: backends/webgl)
// post/dof.cpp: background pixels gather the centre and 32 spiral taps whose nearest pixel is
// background; character pixels and CoC 0 are copied.
precision highp float;
precision highp int;
uniform highp sampler2D u_hdr;
uniform highp sampler2D u_surface;  // view depth, skin, background
uniform vec3 u_spiral[32];          // radius (unit), cos θ, sin θ
uniform float u_focalDistance;
uniform float u_focalRange;
uniform float u_maxBlur;
uniform float u_clearDepth;
layout(location = 0) out vec4 o_hdr;
bool background(vec2 p, ivec2 size) {
    ivec2 i = clamp(ivec2(floor(p)), ivec2(0), size - 1);
    return texelFetch(u_surface, i, 0).b != 0.0;
}
void main() {
    ivec2 xy = ivec2(gl_FragCoord.xy);
    ivec2 size = textureSize(u_hdr, 0);
    vec4 centre = texelFetch(u_hdr, xy, 0);
    vec4 surface = texelFetch(u_surface, xy, 0);
    o_hdr = centre;
    if (surface.b == 0.0) return;
    float d = surface.r;
    bool drawn = d > 0.0 && d < 3.0e38;
    float outside = abs((drawn ? d : u_clearDepth) - u_focalDistance) - u_focalRange;
    float coc = u_maxBlur * clamp(outside / u_focalRange, 0.0, 1.0);
    if (!(coc > 0.0)) return;
    vec2 c = gl_FragCoord.xy;
    vec4 sum = centre;
    float weight = 1.0;
    for (int i = 0; i < 32; ++i) {
        float r = u_spiral[i].x * coc;
        vec2 p = vec2(c.x + (r * u_spiral[i].y), c.y - (r * u_spiral[i].z));  // image +row is GL −y
        if (!background(p, size)) continue;
        sum += texture(u_hdr, p / vec2(size));
        weight += 1.0;
    }
    o_hdr = sum / weight;
}
