#version 300 es
// backends/shaders/fullscreen.vert (ohref-gles: shaders::kFullscreenVertex; WebGL: backends/webgl)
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
precision highp float;
void main() {
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
