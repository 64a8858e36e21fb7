#version 300 es
// backends/shaders/fxaa.frag (ohref-gles: shaders::kFxaaFragment; WebGL: backends/webgl)
// post/fxaa.cpp: FXAA 3.11's quality path (docs/algorithms.md §1.3), luma from alpha, in GL's own
// orientation (N = offset y −1), so no mirroring is needed.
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
