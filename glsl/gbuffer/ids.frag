#version 460
// ID pass fragment stage: writes the triangle's ids (object; material << 8 | bone).
layout(location = 0) flat in uvec2 v_ids;
layout(location = 0) out uvec2 o_ids;

void main() {
    o_ids = v_ids;
}
