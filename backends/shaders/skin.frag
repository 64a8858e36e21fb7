#version 300 es
// backends/shaders/skin.frag (ohref-gles: shaders::kSkinFragment; WebGL: backends/webgl)
precision mediump float;
out vec4 o_color;
void main() { o_color = vec4(0.0); }
