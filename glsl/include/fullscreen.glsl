// A triangle that covers the whole viewport, from gl_VertexIndex 0..2.
vec4 fullscreen_position(int vertex_index) {
    vec2 uv = vec2((vertex_index << 1) & 2, vertex_index & 2);
    return vec4(uv * 2.0 - 1.0, 0.0, 1.0);
}
