#version 300 es
// backends/shaders/material_prologue.glsl (ohref-gles: shaders::kMaterialPrologue; WebGL: backends/webgl)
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
uniform vec4 u_baseColorFactor;
uniform float u_metallic;
uniform float u_roughness;
uniform vec3 u_emissive;
uniform float u_normalScale;
uniform float u_occlusionStrength;
uniform int u_alphaMask;
uniform float u_alphaCutoff;
uniform int u_hasTexture[5];
uniform int u_texCoord[5];
uniform vec4 u_texTransform[5];  // offset.xy, cos, sin
uniform vec2 u_texScale[5];
uniform highp sampler2D u_baseColorTexture;
uniform highp sampler2D u_metallicRoughnessTexture;
uniform highp sampler2D u_normalTexture;
uniform highp sampler2D u_occlusionTexture;
uniform highp sampler2D u_emissiveTexture;
in vec3 v_posWorld;
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv0;
in vec2 v_uv1;

// KHR_texture_transform as shading/texture.h: S, then R (u' = c·u + s·v, v' = −s·u + c·v), then T.
vec2 slotUv(int slot) {
    vec2 uv = u_texCoord[slot] == 1 ? v_uv1 : v_uv0;
    vec4 t = u_texTransform[slot];
    vec2 s = uv * u_texScale[slot];
    return vec2(t.z * s.x + t.w * s.y, -t.w * s.x + t.z * s.y) + t.xy;
}
// texture(), or with --explicit-lod (a diagnostic) textureLod at docs/algorithms.md §7.4's
// λ = log2(max(|∂uv/∂x|, |∂uv/∂y|)) in level-0 texels from the GPU's dFdx/dFdy, instead of the
// GPU's own LOD approximation.
uniform int u_explicitLod;
vec4 sampleSlot(highp sampler2D t, int slot) {
    vec2 uv = slotUv(slot);
    if (u_explicitLod == 0) return texture(t, uv);
    vec2 size = vec2(textureSize(t, 0));
    vec2 dx = dFdx(uv) * size, dy = dFdy(uv) * size;
    float rho = max(sqrt(dx.x * dx.x + dx.y * dx.y), sqrt(dy.x * dy.x + dy.y * dy.y));
    return textureLod(t, uv, log2(rho));
}
vec4 baseColor() {
    vec4 base = u_baseColorFactor;
    if (u_hasTexture[0] != 0) base = base * sampleSlot(u_baseColorTexture, 0);
    return base;
}
