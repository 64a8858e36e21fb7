// backends/gles/shaders_post.cpp: the full-screen passes, docs/pipeline.md §5.5–5.7 (post/*.h).
//
// Every pass draws one full-screen triangle into its own target; gl_FragCoord.xy is the pixel
// centre in GL's window orientation (row 0 at the bottom). ohref's passes run in image rows (row 0
// at the top), so where a pass's taps are not symmetric in summation order, the shader mirrors the
// tap's y (SSS vertical offsets, Kawase taps, the DoF spiral) to add the same taps in the same
// order. Filtered taps are the GPU's own bilinear fetches (texture(), LINEAR, CLAMP_TO_EDGE) where
// ohref computes bilinear weights in float: that is the difference docs/backends.md allows for
// ("bilinear weight precision"). The SSS blur is the exception: its per-texel skin substitution
// (post/sss.h) needs both texels of a footprint, so it fetches them with texelFetch and blends in
// float exactly as ohref does.
#include "backends/gles/shaders.h"

namespace ohref::gles::shaders {

const char* const kFullscreenVertex = R"(#version 300 es
precision highp float;
void main() {
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
)";

const char* const kDepthCopyFragment = R"(#version 300 es
precision highp float;
uniform highp sampler2D u_depth;
layout(location = 0) out vec4 o_depth;
void main() { o_depth = vec4(texelFetch(u_depth, ivec2(gl_FragCoord.xy), 0).r, 0.0, 0.0, 1.0); }
)";

// post/sss.cpp ssssBlurPixel: pixel-space taps, both footprint texels fetched, non-skin texels
// replaced by the centre's colour and depth, follow-surface on.
const char* const kSssBlurFragment = R"(#version 300 es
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
)";

const char* const kSssCompositeFragment = R"(#version 300 es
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
    o_hdr = vec4(hdr.rgb + u_strength * d, hdr.a);
}
)";

const char* const kBloomBrightFragment = R"(#version 300 es
precision highp float;
uniform highp sampler2D u_hdr;
uniform float u_threshold;
layout(location = 0) out vec4 o_bright;
void main() {
    vec4 c = texelFetch(u_hdr, ivec2(gl_FragCoord.xy), 0);
    float luminance = ((0.2126 * c.r) + (0.7152 * c.g)) + (0.0722 * c.b);
    o_bright = luminance > u_threshold ? c : vec4(0.0);
}
)";

// post/bloom.cpp kawaseDown: halfpixel h = offset·(0.5/srcW, 0.5/srcH), taps in ohref's order.
const char* const kKawaseDownFragment = R"(#version 300 es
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
)";

// post/bloom.cpp kawaseUpTaps (+ the next level when u_hasAdd, kawaseUpAdd).
const char* const kKawaseUpFragment = R"(#version 300 es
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
    o_colour = u_hasAdd != 0 ? up + texelFetch(u_add, ivec2(gl_FragCoord.xy), 0) : up;
}
)";

const char* const kBloomCompositeFragment = R"(#version 300 es
precision highp float;
uniform highp sampler2D u_hdr;
uniform highp sampler2D u_bloom;
uniform float u_intensity;
layout(location = 0) out vec4 o_hdr;
void main() {
    ivec2 xy = ivec2(gl_FragCoord.xy);
    vec4 c = texelFetch(u_hdr, xy, 0), b = texelFetch(u_bloom, xy, 0);
    o_hdr = vec4(c.r + (u_intensity * b.r), c.g + (u_intensity * b.g), c.b + (u_intensity * b.b), c.a);
}
)";

// post/dof.cpp: background pixels gather the centre and 32 spiral taps whose nearest pixel is
// background; character pixels and CoC 0 are copied.
const char* const kDofFragment = R"(#version 300 es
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
)";

// post/tonemap.cpp: ACESFilm, pow 1/2.2, FXAA luma of the float gamma colour in alpha.
const char* const kTonemapFragment = R"(#version 300 es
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
)";

// post/fxaa.cpp: FXAA 3.11's quality path (docs/algorithms.md §1.3), luma from alpha, in GL's own
// orientation (N = offset y −1), so no mirroring is needed.
const char* const kFxaaFragment = R"(#version 300 es
precision highp float;
precision highp int;
uniform highp sampler2D u_ldr;
uniform int u_steps;        // 8 (preset 15) or 12 (preset 29)
uniform float u_step[12];   // P0 … P11
uniform float u_subpix;
uniform float u_edgeThreshold;
uniform float u_edgeThresholdMin;
layout(location = 0) out vec4 o_ldr;
float lumaAt(vec2 p) { return textureLod(u_ldr, p, 0.0).a; }
void main() {
    vec2 size = vec2(textureSize(u_ldr, 0));
    vec2 rcpFrame = vec2(1.0 / size.x, 1.0 / size.y);
    vec2 pos = gl_FragCoord.xy / size;
    vec4 rgbyM = textureLod(u_ldr, pos, 0.0);
    float lumaM = rgbyM.a;
    float lumaS = textureLodOffset(u_ldr, pos, 0.0, ivec2(0, 1)).a;
    float lumaE = textureLodOffset(u_ldr, pos, 0.0, ivec2(1, 0)).a;
    float lumaN = textureLodOffset(u_ldr, pos, 0.0, ivec2(0, -1)).a;
    float lumaW = textureLodOffset(u_ldr, pos, 0.0, ivec2(-1, 0)).a;
    float maxSM = max(lumaS, lumaM), minSM = min(lumaS, lumaM);
    float maxESM = max(lumaE, maxSM), minESM = min(lumaE, minSM);
    float maxWN = max(lumaN, lumaW), minWN = min(lumaN, lumaW);
    float rangeMax = max(maxWN, maxESM), rangeMin = min(minWN, minESM);
    float rangeMaxScaled = rangeMax * u_edgeThreshold;
    float range = rangeMax - rangeMin;
    float rangeMaxClamped = max(u_edgeThresholdMin, rangeMaxScaled);
    if (range < rangeMaxClamped) { o_ldr = rgbyM; return; }
    float lumaNW = textureLodOffset(u_ldr, pos, 0.0, ivec2(-1, -1)).a;
    float lumaSE = textureLodOffset(u_ldr, pos, 0.0, ivec2(1, 1)).a;
    float lumaNE = textureLodOffset(u_ldr, pos, 0.0, ivec2(1, -1)).a;
    float lumaSW = textureLodOffset(u_ldr, pos, 0.0, ivec2(-1, 1)).a;
    float lumaNS = lumaN + lumaS, lumaWE = lumaW + lumaE;
    float subpixRcpRange = 1.0 / range;
    float subpixNSWE = lumaNS + lumaWE;
    float edgeHorz1 = (-2.0 * lumaM) + lumaNS, edgeVert1 = (-2.0 * lumaM) + lumaWE;
    float lumaNESE = lumaNE + lumaSE, lumaNWNE = lumaNW + lumaNE;
    float edgeHorz2 = (-2.0 * lumaE) + lumaNESE, edgeVert2 = (-2.0 * lumaN) + lumaNWNE;
    float lumaNWSW = lumaNW + lumaSW, lumaSWSE = lumaSW + lumaSE;
    float edgeHorz4 = (abs(edgeHorz1) * 2.0) + abs(edgeHorz2);
    float edgeVert4 = (abs(edgeVert1) * 2.0) + abs(edgeVert2);
    float edgeHorz3 = (-2.0 * lumaW) + lumaNWSW, edgeVert3 = (-2.0 * lumaS) + lumaSWSE;
    float edgeHorz = abs(edgeHorz3) + edgeHorz4, edgeVert = abs(edgeVert3) + edgeVert4;
    float subpixNWSWNESE = lumaNWSW + lumaNESE;
    float lengthSign = rcpFrame.x;
    bool horzSpan = edgeHorz >= edgeVert;
    float subpixA = subpixNSWE * 2.0 + subpixNWSWNESE;
    if (!horzSpan) { lumaN = lumaW; lumaS = lumaE; }
    if (horzSpan) lengthSign = rcpFrame.y;
    float subpixB = (subpixA * (1.0 / 12.0)) - lumaM;
    float gradientN = lumaN - lumaM, gradientS = lumaS - lumaM;
    float lumaNN = lumaN + lumaM, lumaSS = lumaS + lumaM;
    bool pairN = abs(gradientN) >= abs(gradientS);
    float gradient = max(abs(gradientN), abs(gradientS));
    if (pairN) lengthSign = -lengthSign;
    float subpixC = clamp(abs(subpixB) * subpixRcpRange, 0.0, 1.0);
    vec2 posB = pos;
    vec2 offNP = vec2(!horzSpan ? 0.0 : rcpFrame.x, horzSpan ? 0.0 : rcpFrame.y);
    if (!horzSpan) posB.x += lengthSign * 0.5;
    if (horzSpan) posB.y += lengthSign * 0.5;
    vec2 posN = posB - offNP * u_step[0];
    vec2 posP = posB + offNP * u_step[0];
    float subpixD = (-2.0 * subpixC) + 3.0;
    float lumaEndN = lumaAt(posN);
    float subpixE = subpixC * subpixC;
    float lumaEndP = lumaAt(posP);
    if (!pairN) lumaNN = lumaSS;
    float gradientScaled = gradient * (1.0 / 4.0);
    float lumaMM = lumaM - lumaNN * 0.5;
    float subpixF = subpixD * subpixE;
    bool lumaMLTZero = lumaMM < 0.0;
    lumaEndN -= lumaNN * 0.5;
    lumaEndP -= lumaNN * 0.5;
    bool doneN = abs(lumaEndN) >= gradientScaled, doneP = abs(lumaEndP) >= gradientScaled;
    if (!doneN) posN -= offNP * u_step[1];
    bool doneNP = (!doneN) || (!doneP);
    if (!doneP) posP += offNP * u_step[1];
    for (int k = 2; k < u_steps; ++k) {
        if (!doneNP) break;
        if (!doneN) lumaEndN = lumaAt(posN);
        if (!doneP) lumaEndP = lumaAt(posP);
        if (!doneN) lumaEndN = lumaEndN - lumaNN * 0.5;
        if (!doneP) lumaEndP = lumaEndP - lumaNN * 0.5;
        doneN = abs(lumaEndN) >= gradientScaled;
        doneP = abs(lumaEndP) >= gradientScaled;
        if (!doneN) posN -= offNP * u_step[k];
        doneNP = (!doneN) || (!doneP);
        if (!doneP) posP += offNP * u_step[k];
    }
    float dstN = pos.x - posN.x, dstP = posP.x - pos.x;
    if (!horzSpan) { dstN = pos.y - posN.y; dstP = posP.y - pos.y; }
    bool goodSpanN = (lumaEndN < 0.0) != lumaMLTZero;
    float spanLength = dstP + dstN;
    bool goodSpanP = (lumaEndP < 0.0) != lumaMLTZero;
    float spanLengthRcp = 1.0 / spanLength;
    bool directionN = dstN < dstP;
    float dst = min(dstN, dstP);
    bool goodSpan = directionN ? goodSpanN : goodSpanP;
    float subpixG = subpixF * subpixF;
    float pixelOffset = (dst * (-spanLengthRcp)) + 0.5;
    float subpixH = subpixG * u_subpix;
    float pixelOffsetGood = goodSpan ? pixelOffset : 0.0;
    float pixelOffsetSubpix = max(pixelOffsetGood, subpixH);
    vec2 posM = pos;
    if (!horzSpan) posM.x += pixelOffsetSubpix * lengthSign;
    if (horzSpan) posM.y += pixelOffsetSubpix * lengthSign;
    o_ldr = vec4(textureLod(u_ldr, posM, 0.0).rgb, lumaM);
}
)";

// post/upscale.cpp: equal sizes copy, otherwise bilinear at the destination's pixel centre; alpha 1.
const char* const kBlitFragment = R"(#version 300 es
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
)";

}  // namespace ohref::gles::shaders
