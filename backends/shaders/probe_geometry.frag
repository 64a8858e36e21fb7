#version 300 es
// backends/shaders/probe_geometry.frag (ohref-gles --probe: shaders::kProbeGeometryFragment; WebGL: run.mjs --page probe.html)
// Coverage and interpolation tests of probe_geometry.vert into RGBA32F: (weight, window depth, 0, 1).
precision highp float;
in float v_weight;
layout(location = 0) out vec4 o_value;
void main() { o_value = vec4(v_weight, gl_FragCoord.z, 0.0, 1.0); }
