#version 460
// ID pass vertex stage: the object (Scene::instances index), the humanoid bone of the
// vertex (upload/bone_ids.rs) and the material, each + 1 so that 0 means "none", at the
// scene depth's exact clip position (the pass tests EQUAL against it).
#include "scene_vertex.glsl"

layout(binding = 2, std430) readonly buffer Bones {
    uint bones[];
};

layout(location = 0) flat out uvec4 v_ids;

void main() {
    InstanceData inst = instances[draw.instance];
    gl_Position = scene_clip_position(inst.world);
    v_ids = uvec4(inst.ids.z + 1u, bones[uint(gl_VertexIndex) + inst.ids.w], draw.material + 1u, 0u);
}
