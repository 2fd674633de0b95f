#version 460
// Base pass vertex stage: object to world to clip, world-space normal and tangent frame.
#include "scene_vertex.glsl"

layout(location = 0) out vec3 v_normal;
layout(location = 1) out vec4 v_tangent;
layout(location = 2) out vec2 v_uv0;
layout(location = 3) out vec2 v_uv1;
layout(location = 4) out vec4 v_color;

void main() {
    InstanceData inst = instances[draw.instance];
    gl_Position = scene_clip_position(inst.world);
    v_normal = mat3(inst.normal) * a_normal;
    v_tangent = vec4(mat3(inst.world) * a_tangent.xyz, a_tangent.w);
    v_uv0 = a_uv0;
    v_uv1 = a_uv1;
    v_color = a_color;
}
