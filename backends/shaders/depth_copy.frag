#version 300 es
// backends/shaders/depth_copy.frag (ohref-gles: shaders::kDepthCopyFragment; WebGL: backends/webgl)
precision highp float;
uniform highp sampler2D u_depth;
layout(location = 0) out vec4 o_depth;
void main() { o_depth = vec4(texelFetch(u_depth, ivec2(gl_FragCoord.xy), 0).r, 0.0, 0.0, 1.0); }
