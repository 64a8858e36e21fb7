#version 300 es
// backends/shaders/sss_blur.frag (ohref-gles: shaders::kSssBlurFragment; WebGL: backends/webgl)
// post/sss.cpp ssssBlurPixel: pixel-space taps, both footprint texels fetched, non-skin texels
// replaced by the centre's colour and depth, follow-surface on.
precision highp float;
precision highp int;
uniform highp sampler2D u_colour;   // RGBA16F (SSS_ACCUM or the horizontal pass)
uniform highp sampler2D u_surface;  // view depth, skin mask
uniform vec4 u_kernel[25];          // rgb weights, a offset (post::sssKernel)
uniform int u_taps;
uniform float u_sssWidth;
uniform float u_d2pw;
uniform int u_vertical;
layout(location = 0) out vec4 o_colour;

void main() {
    ivec2 xy = ivec2(gl_FragCoord.xy);
    ivec2 size = textureSize(u_colour, 0);
    vec4 surfaceM = texelFetch(u_surface, xy, 0);
    vec3 colorM = texelFetch(u_colour, xy, 0).rgb;
    if (surfaceM.g == 0.0) { o_colour = vec4(colorM, 0.0); return; }
    float depthM = surfaceM.r;
    float finalStep = u_sssWidth * (u_d2pw / depthM);
    finalStep *= 1.0 / 3.0;
    float stepPx = finalStep * float(size.y);
    int extent = u_vertical != 0 ? size.y : size.x;
    // Image rows grow downwards, GL rows upwards: a vertical offset +a in ohref is −a here.
    float dirSign = u_vertical != 0 ? -1.0 : 1.0;
    float centre = float(u_vertical != 0 ? xy.y : xy.x);
    vec3 blurred = colorM * u_kernel[0].rgb;
    for (int i = 1; i < u_taps; ++i) {
        float p = clamp(centre + (dirSign * u_kernel[i].a) * stepPx, -1.0, float(extent));
        float fi = floor(p);
        int i0 = int(fi);
        float alpha = p - fi;
        int ia = clamp(i0, 0, extent - 1), ib = clamp(i0 + 1, 0, extent - 1);
        ivec2 a = u_vertical != 0 ? ivec2(xy.x, ia) : ivec2(ia, xy.y);
        ivec2 b = u_vertical != 0 ? ivec2(xy.x, ib) : ivec2(ib, xy.y);
        vec4 sa = texelFetch(u_surface, a, 0), sb = texelFetch(u_surface, b, 0);
        bool skinA = sa.g != 0.0, skinB = sb.g != 0.0;
        vec3 ca = skinA ? texelFetch(u_colour, a, 0).rgb : colorM;
        vec3 cb = skinB ? texelFetch(u_colour, b, 0).rgb : colorM;
        // Mirrored, GL's texel a is the image's b and α the image's 1 − α: the same blend.
        vec3 colour = ca * (1.0 - alpha) + cb * alpha;
        float da = skinA ? sa.r : depthM, db = skinB ? sb.r : depthM;
        float depth = da * (1.0 - alpha) + db * alpha;
        float s = clamp(((300.0 * u_d2pw) * u_sssWidth) * abs(depthM - depth), 0.0, 1.0);
        colour = colour * (1.0 - s) + colorM * s;
        blurred += u_kernel[i].rgb * colour;
    }
    o_colour = vec4(blurred, 0.0);
}
