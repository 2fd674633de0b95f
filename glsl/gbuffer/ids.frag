#version 460
// ID pass fragment stage: writes the triangle's object, bone and material ids.
layout(location = 0) flat in uvec4 v_ids;
layout(location = 0) out uvec4 o_ids;

void main() {
    o_ids = v_ids;
}
