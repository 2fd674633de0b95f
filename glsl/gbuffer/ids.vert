#version 460
// ID pass vertex stage: the object (Scene::instances index) in R, and in G the material
// (bits 8-31) and the humanoid bone of the vertex (bits 0-7, upload/bone_ids.rs), each + 1
// so that 0 means "none", at the scene depth's exact clip position (the pass tests EQUAL
// against it).
#include "scene_vertex.glsl"

layout(binding = 2, std430) readonly buffer Bones {
    uint bones[];
};

layout(location = 0) flat out uvec2 v_ids;

void main() {
    InstanceData inst = instances[draw.instance];
    gl_Position = scene_clip_position(inst.world);
    uint bone = bones[uint(gl_VertexIndex) + inst.ids.w] & 255u;
    v_ids = uvec2(inst.ids.z + 1u, ((draw.material + 1u) << 8) | bone);
}
