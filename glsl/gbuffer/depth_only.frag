#version 460
// Custom-depth and hair-depth passes: the same alpha test as the base pass, no colour.
#include "scene_types.glsl"

layout(constant_id = 0) const bool ALPHA_TEST = false;

layout(push_constant) uniform Draw {
    uint instance;
    uint material;
} draw;

layout(binding = 2, std430) readonly buffer Materials {
    MaterialParams materials[];
};

#include "material_sampling.glsl"

layout(binding = 3) uniform sampler2D t_base_color;

layout(location = 0) in vec2 v_uv0;
layout(location = 1) in vec2 v_uv1;
layout(location = 2) in float v_alpha;

void main() {
    UvGradients grads = uv_gradients(v_uv0, v_uv1);
    if (ALPHA_TEST) {
        uint mi = draw.material;
        uvec4 ids = materials[mi].ids;
        float alpha = materials[mi].base_color.a * v_alpha;
        if (material_has(ids, SLOT_BASE_COLOR)) {
            alpha *= material_sample(t_base_color, mi, ids, SLOT_BASE_COLOR, v_uv0, v_uv1, grads).a;
        }
        if (alpha < materials[mi].emissive_cutoff.w) {
            discard;
        }
    }
}
