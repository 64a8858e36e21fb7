#version 300 es
// backends/shaders/probe_geometry.vert (ohref-gles --probe: shaders::kProbeGeometryVertex; WebGL: run.mjs --page probe.html)
//
// The implementation probe's rasterization tests (docs/profiles.md), attribute-less, into an 8×8
// target (window x, y = 4·(ndc + 1), exact for these values):
// u_test 0 (coverage, 36 vertices): row r = 0…5 (GL rows, bottom first) is a rectangle from
//   x = 0.5 + d_r to 7.5 with d_r = 0.75·2^−(r+4): pixel 0 of row r is covered only when the
//   implementation snaps that left edge onto the pixel centre, i.e. with fewer than r + 4
//   sub-pixel bits;
// u_test 1 (interpolation, 3 vertices): one triangle with off-grid corners, carrying the
//   barycentric weight of its second corner and window depths 0.1, 0.9, 0.5: compared with values
//   computed from snapped and from unsnapped corners;
// u_test 2 (depth precision, 6 vertices): a quad over the whole target (depth is written by
//   probe_depth.frag).
precision highp float;
precision highp int;
uniform int u_test;
out float v_weight;
const float kOffset[6] = float[](0.046875, 0.0234375, 0.01171875, 0.005859375, 0.0029296875, 0.00146484375);
const vec2 kTriangle[3] = vec2[](vec2(0.2, 0.1), vec2(7.7, 0.35), vec2(0.45, 7.8));
const float kTriangleZ[3] = float[](-0.8, 0.8, 0.0);
// Two triangles of a rectangle, corners 0…3 = (x0,y0) (x1,y0) (x1,y1) (x0,y1).
const int kCorner[6] = int[](0, 1, 2, 0, 2, 3);
vec2 rectangleCorner(int c, vec2 lo, vec2 hi) {
    return vec2(c == 1 || c == 2 ? hi.x : lo.x, c >= 2 ? hi.y : lo.y);
}
void main() {
    vec2 window;
    float z = 0.0;
    v_weight = 0.0;
    if (u_test == 0) {
        int row = gl_VertexID / 6;
        window = rectangleCorner(kCorner[gl_VertexID % 6], vec2(0.5 + kOffset[row], float(row)),
                                 vec2(7.5, float(row + 1)));
    } else if (u_test == 1) {
        window = kTriangle[gl_VertexID];
        z = kTriangleZ[gl_VertexID];
        v_weight = gl_VertexID == 1 ? 1.0 : 0.0;
    } else {
        window = rectangleCorner(kCorner[gl_VertexID], vec2(0.0), vec2(8.0));
    }
    gl_Position = vec4(window * 0.25 - 1.0, z, 1.0);
}
