// backends/shaders/ids.frag (ohref-gles: shaders::kIdsFragment; WebGL: backends/webgl)
flat in uint v_triangle;
layout(location = 0) out uint o_triangle;
void main() {
    if (u_alphaMask != 0 && baseColor().a < u_alphaCutoff) discard;
    o_triangle = v_triangle;
}
