#version 460
// Two axis-aligned quads (6 vertices each) whose edges fall on pixel edges for sizes that
// are multiples of 8, so the CPU reference in demo.rs can predict every pixel.

layout(location = 0) flat out uint v_quad;

const vec4 RECTS[2] = vec4[2](vec4(-0.75, -0.5, 0.25, 0.75), vec4(-0.25, -0.75, 0.75, 0.25));
const float DEPTHS[2] = float[2](0.5, 0.25);
const ivec2 CORNERS[6] = ivec2[6](ivec2(0, 0), ivec2(1, 0), ivec2(1, 1), ivec2(0, 0), ivec2(1, 1), ivec2(0, 1));

void main() {
    uint quad = uint(gl_VertexIndex / 6);
    ivec2 corner = CORNERS[gl_VertexIndex % 6];
    vec4 r = RECTS[quad];
    gl_Position = vec4(corner.x == 0 ? r.x : r.z, corner.y == 0 ? r.y : r.w, DEPTHS[quad], 1.0);
    v_quad = quad;
}
