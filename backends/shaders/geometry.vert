#version 300 es
// backends/shaders/geometry.vert (ohref-gles: shaders::kGeometryVertex; WebGL: backends/webgl)
//
// forward PBR pass (docs/pipeline.md §5.3–5.4).
//
// The vertex shader transforms the posed world position as raster::transformToClip sums it,
// ((m0·x + m1·y) + m2·z) + m3. The forward fragment shader is shading/forward.cpp's shade() line
// for line (shading/brdf.cpp, shading/ibl.cpp ambientCombine, shading/shadow.cpp pcfShadow): same
// operation order, same constants (π = 3.14159265, Schlick's x⁵ as (x²·x²)·x, mix written out as
// x·(1 − a) + y·a). What GLSL may still do differently: contract a·b + c into an FMA, and evaluate
// sqrt, division and normalize to its own accuracy; texture() picks its LOD from the GPU's
// derivatives (docs/algorithms.md §7.4).
//
// Every sampler is declared highp: GLSL ES gives fragment-shader samplers lowp by default, and the
// lookup then has the sampler's precision; Mesa lowers such lookups to fp16 (measured: albedo
// texels came back rounded to halfs, 3.7e-4 darker on average, before this was written).
precision highp float;
precision highp int;
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_tangent;
layout(location = 3) in vec2 a_uv0;
layout(location = 4) in vec2 a_uv1;
uniform mat4 u_viewProjection;
uniform uint u_firstTriangle;
uniform vec2 u_snapSize;  // --snap-vertices: the target's size; (0, 0) off
uniform float u_snapSteps;  // --snap-vertices: grid steps per pixel (256 unless --snap-steps)
out vec3 v_posWorld;
out vec3 v_normal;
out vec4 v_tangent;
out vec2 v_uv0;
out vec2 v_uv1;
flat out uint v_triangle;
void main() {
    mat4 m = u_viewProjection;
    gl_Position = ((m[0] * a_position.x + m[1] * a_position.y) + m[2] * a_position.z) + m[3];
    // Diagnostic (--snap-vertices): window x, y rounded to 1/u_snapSteps pixel here (256: as
    // ohref's setup snaps them), so that a rasterizer which sets its attribute and depth planes up
    // from the unsnapped floats (llvmpipe) interpolates from ohref's positions; 16 reproduces a
    // rasterizer with 4 sub-pixel bits (SwiftShader, docs/backends.md §5c). Off in the engine's frame.
    if (u_snapSize.x > 0.0 && gl_Position.w > 0.0) {
        vec2 win = (gl_Position.xy / gl_Position.w * 0.5 + 0.5) * u_snapSize;
        win = floor(win * u_snapSteps + 0.5) / u_snapSteps;
        gl_Position.xy = ((win / u_snapSize) * 2.0 - 1.0) * gl_Position.w;
    }
    v_posWorld = a_position;
    v_normal = a_normal;
    v_tangent = a_tangent;
    v_uv0 = a_uv0;
    v_uv1 = a_uv1;
    // De-indexed draws (--mode ids): three vertices per triangle, all naming it.
    v_triangle = u_firstTriangle + uint(gl_VertexID / 3);
}
