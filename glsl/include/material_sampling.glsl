// Reading a material's textures through its slot bits and KHR_texture_transform rows.
// Slots: crates/gbuffer/src/gpu_types.rs (TEXTURE_SLOTS).
#ifndef SUMI_MATERIAL_SAMPLING
#define SUMI_MATERIAL_SAMPLING
#include "scene_types.glsl"

bool material_has(MaterialParams m, uint slot) {
    return ((m.ids.y >> slot) & 1u) != 0u;
}

// The texture-space coordinate of `slot`: its UV set, then its transform.
vec2 material_uv(MaterialParams m, uint slot, vec2 uv0, vec2 uv1) {
    vec3 uv = vec3(((m.ids.z >> slot) & 1u) != 0u ? uv1 : uv0, 1.0);
    return vec2(dot(m.uv_transform[slot * 2u].xyz, uv), dot(m.uv_transform[slot * 2u + 1u].xyz, uv));
}

#endif
