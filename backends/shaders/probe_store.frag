#version 300 es
// backends/shaders/probe_store.frag (ohref-gles --probe: shaders::kProbeStoreFragment; WebGL: run.mjs --page probe.html)
//
// The implementation probe's store tests (docs/profiles.md): pixel i of a 16×1 RGBA16F target
// (u_test 0) or an 8×1 RGBA8 target (u_test 1) is given the float with bits kHalf[i] or kUnorm[i],
// and the read-back shows how the store rounded it. backends/gles/probe.cpp holds the same values
// (a test compares the two lists).
precision highp float;
precision highp int;
uniform int u_test;
layout(location = 0) out vec4 o_value;
// 1+2⁻¹¹+2⁻¹³, 1+2⁻¹¹ (a tie), 1+2⁻¹⁰+2⁻¹¹ (a tie), −(1+2⁻¹¹+2⁻¹³), 65519, 65520, 65535, 65536,
// 1e6, +INF, −INF, 2⁻²⁴, 1e−5, 3·2⁻²⁶, −1e6, 0.7269474
const uint kHalf[16] = uint[](0x3F801400u, 0x3F801000u, 0x3F803000u, 0xBF801400u, 0x477FEF00u, 0x477FF000u,
                              0x477FFF00u, 0x47800000u, 0x49742400u, 0x7F800000u, 0xFF800000u, 0x33800000u,
                              0x3727C5ACu, 0x33400000u, 0xC9742400u, 0x3F3A193Au);
// 100.4/255, 100.6/255, 100.5/255, 7.5/255, 200.5/255, 0.5/255, 0.2, 1 (as floats)
const uint kUnorm[8] = uint[](0x3EC99663u, 0x3EC9FD30u, 0x3EC9C9CAu, 0x3CF0F0F1u, 0x3F494949u, 0x3B008081u,
                              0x3E4CCCCDu, 0x3F800000u);
void main() {
    int i = int(gl_FragCoord.x);
    float v = u_test == 0 ? uintBitsToFloat(kHalf[i]) : uintBitsToFloat(kUnorm[i]);
    o_value = vec4(v);
}
