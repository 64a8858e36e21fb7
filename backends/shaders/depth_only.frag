#version 300 es
// backends/shaders/depth_only.frag (ohref-gles: shaders::kDepthOnlyFragment; WebGL: backends/webgl)
precision highp float;
void main() {}
