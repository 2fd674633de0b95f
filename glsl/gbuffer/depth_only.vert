#version 460
// Custom-depth and hair-depth passes: position, plus what the alpha test needs.
#include "scene_vertex.glsl"

layout(location = 0) out vec2 v_uv0;
layout(location = 1) out vec2 v_uv1;
layout(location = 2) out float v_alpha;

void main() {
    gl_Position = scene_clip_position(instances[draw.instance].world);
    v_uv0 = a_uv0;
    v_uv1 = a_uv1;
    v_alpha = a_color.a;
}
