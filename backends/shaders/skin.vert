#version 300 es
// backends/shaders/skin.vert (ohref-gles: shaders::kSkinVertex; WebGL: backends/webgl)
//
// The seed's vertex shader (docs/pipeline.md §5.2, ref/pose/skinning.h): p' = Σᵢ wᵢ·(J[jᵢ]·(p, 1)) in the
// order x, y, z, w of the weights; normals by each joint's normal matrix (the inverse-transpose of
// its upper 3×3, computed on the CPU with ref::normalMatrices, uploaded beside the palette) and
// tangents by the upper 3×3, weighted and summed the same way; then renormalised (a zero vector
// stays zero, as ohref's safeNormalize), tangent w kept. Morph deltas are added after skinning
// (the engine's order, the default) or to the bind pose before it (u_morphFirst), for the active
// targets in FACS order k = 0…51 (CPU-side list, zero weights skipped as ohref skips them).
//
// Data: the palette is an RGBA32F texture of 7 texels per joint (4 columns of J, 3 of the normal
// matrix); the morph deltas an RGBA32F texture of 3 texels (Δp, Δn, Δt) per (target, vertex),
// row-major with width kMorphTextureWidth; WebGL 2 has no buffer textures, so texelFetch it is.
// a_vertex is the vertex's index in the primitive (the morph texture's index), so the same shader
// skins a de-indexed stream (--mode ids).
//
// Flat normals (u_flat; glTF: a primitive without NORMAL, ref::Primitive::flatNormals): the loader
// un-indexed the primitive, so vertex a_vertex is a corner of triangle a_vertex / 3. Each vertex
// skins and morphs the three corners of its triangle (their bind position, JOINTS_0 and WEIGHTS_0
// from u_corners, 3 texels per vertex at kMorphTextureWidth, the joints as exact floats; each
// corner's deltas by its own index, in the same order as a vertex's own) and outputs the posed
// face normal as ohref's skinning does: normalize((p1 − p0) × (p2 − p0)), +Z where the cross
// product's length is zero or not finite. Its position and tangent are computed as any vertex's.
// The three vertices of a triangle compute the same corners, so they get the same normal. Other
// primitives never read u_corners.
precision highp float;
precision highp int;
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_tangent;
layout(location = 3) in uvec4 a_joints;
layout(location = 4) in vec4 a_weights;
layout(location = 5) in int a_vertex;

uniform highp sampler2D u_palette;
uniform highp sampler2D u_morphs;
uniform highp sampler2D u_corners;  // u_flat: position, JOINTS_0, WEIGHTS_0 of every vertex
uniform int u_flat;
uniform int u_morphCount;
uniform float u_morphWeights[52];
uniform int u_morphTargets[52];
uniform int u_morphChannels[52];  // bit 0: normals, bit 1: tangents
uniform int u_vertexCount;
uniform int u_morphFirst;

out vec3 v_position;
out vec3 v_normal;
out vec4 v_tangent;

const int kMorphWidth = 2048;

vec4 fetchLinear(highp sampler2D t, int i, int width) { return texelFetch(t, ivec2(i % width, i / width), 0); }

// M·(p, 1) as ohref sums it: ((m0·x + m1·y) + m2·z) + m3.
vec3 transformPoint(int j, vec3 p) {
    vec4 r = ((texelFetch(u_palette, ivec2(0, j), 0) * p.x + texelFetch(u_palette, ivec2(1, j), 0) * p.y) +
              texelFetch(u_palette, ivec2(2, j), 0) * p.z) + texelFetch(u_palette, ivec2(3, j), 0);
    return r.xyz;
}
vec3 transformNormal(int j, vec3 v) {
    return (texelFetch(u_palette, ivec2(4, j), 0).xyz * v.x + texelFetch(u_palette, ivec2(5, j), 0).xyz * v.y) +
           texelFetch(u_palette, ivec2(6, j), 0).xyz * v.z;
}
vec3 transformTangent(int j, vec3 v) {
    return (texelFetch(u_palette, ivec2(0, j), 0).xyz * v.x + texelFetch(u_palette, ivec2(1, j), 0).xyz * v.y) +
           texelFetch(u_palette, ivec2(2, j), 0).xyz * v.z;
}
vec3 safeNormalize(vec3 v) {
    float len = sqrt(dot(v, v));
    return len > 0.0 ? v / len : v;
}
void addMorphs(int vertex, inout vec3 p, inout vec3 n, inout vec3 t) {
    for (int k = 0; k < u_morphCount; ++k) {
        int base = (u_morphTargets[k] * u_vertexCount + vertex) * 3;
        float w = u_morphWeights[k];
        p += w * fetchLinear(u_morphs, base, kMorphWidth).xyz;
        if ((u_morphChannels[k] & 1) != 0) n += w * fetchLinear(u_morphs, base + 1, kMorphWidth).xyz;
        if ((u_morphChannels[k] & 2) != 0) t += w * fetchLinear(u_morphs, base + 2, kMorphWidth).xyz;
    }
}

// Only the position deltas, as addMorphs adds them.
void addMorphPositions(int vertex, inout vec3 p) {
    for (int k = 0; k < u_morphCount; ++k) {
        int base = (u_morphTargets[k] * u_vertexCount + vertex) * 3;
        p += u_morphWeights[k] * fetchLinear(u_morphs, base, kMorphWidth).xyz;
    }
}

// The posed position of vertex `vertex` of a flat primitive, the way main() poses its own.
vec3 posedCorner(int vertex) {
    vec3 p = fetchLinear(u_corners, vertex * 3, kMorphWidth).xyz;
    uvec4 j = uvec4(fetchLinear(u_corners, vertex * 3 + 1, kMorphWidth));
    vec4 w = fetchLinear(u_corners, vertex * 3 + 2, kMorphWidth);
    if (u_morphFirst != 0) addMorphPositions(vertex, p);
    vec3 ps = vec3(0.0);
    for (int i = 0; i < 4; ++i) ps += w[i] * transformPoint(int(j[i]), p);
    if (u_morphFirst == 0) addMorphPositions(vertex, ps);
    return ps;
}

// normalize(e1 × e2) with glm::cross's products and differences, +Z for a zero or non-finite length.
vec3 faceNormal(vec3 p0, vec3 p1, vec3 p2) {
    vec3 a = p1 - p0, b = p2 - p0;
    vec3 c = vec3(a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y);
    float len = sqrt((c.x * c.x + c.y * c.y) + c.z * c.z);
    // Not finite: NaN fails both comparisons, +inf the second.
    return len > 0.0 && len <= 3.40282347e38 ? c / len : vec3(0.0, 0.0, 1.0);
}

void main() {
    vec3 p = a_position, n = a_normal, t = a_tangent.xyz;
    if (u_morphFirst != 0) addMorphs(a_vertex, p, n, t);
    vec3 ps = vec3(0.0), ns = vec3(0.0), ts = vec3(0.0);
    for (int i = 0; i < 4; ++i) {
        int j = int(a_joints[i]);
        ps += a_weights[i] * transformPoint(j, p);
        ns += a_weights[i] * transformNormal(j, n);
        ts += a_weights[i] * transformTangent(j, t);
    }
    if (u_morphFirst == 0) addMorphs(a_vertex, ps, ns, ts);
    v_position = ps;
    v_normal = safeNormalize(ns);
    if (u_flat != 0) {
        int first = a_vertex - a_vertex % 3;
        v_normal = faceNormal(posedCorner(first), posedCorner(first + 1), posedCorner(first + 2));
    }
    v_tangent = vec4(safeNormalize(ts), a_tangent.w);
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
