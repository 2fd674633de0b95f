// Reading a material's textures through its slot bits and KHR_texture_transform rows. The
// including shader declares `materials[]` (the material table); fields are read one by one
// (never the whole row) because each load is a gather on CPU rasterisers.
// Slots: crates/gbuffer/src/gpu_types.rs (TEXTURE_SLOTS).
#ifndef SUMI_MATERIAL_SAMPLING
#define SUMI_MATERIAL_SAMPLING
#include "scene_types.glsl"

bool material_has(uvec4 ids, uint slot) {
    return ((ids.y >> slot) & 1u) != 0u;
}

// The texture-space coordinate of `slot`: its UV set, then its transform (skipped when the
// material's identity bit for the slot says so).
vec2 material_uv(uint material, uvec4 ids, uint slot, vec2 uv0, vec2 uv1) {
    vec2 uv = ((ids.z >> slot) & 1u) != 0u ? uv1 : uv0;
    if (((ids.w >> (8u + slot)) & 1u) == 0u) {
        return uv;
    }
    vec3 h = vec3(uv, 1.0);
    return vec2(dot(materials[material].uv_transform[slot * 2u].xyz, h),
                dot(materials[material].uv_transform[slot * 2u + 1u].xyz, h));
}

#endif
