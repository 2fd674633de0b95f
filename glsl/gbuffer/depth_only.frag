#version 460
// Custom-depth and hair-depth passes: the same alpha test as the base pass, no colour.
#include "material_sampling.glsl"

layout(constant_id = 0) const bool ALPHA_TEST = false;

layout(push_constant) uniform Draw {
    uint instance;
    uint material;
} draw;

layout(binding = 2, std430) readonly buffer Materials {
    MaterialParams materials[];
};

layout(binding = 3) uniform sampler2D t_base_color;

layout(location = 0) in vec2 v_uv0;
layout(location = 1) in vec2 v_uv1;
layout(location = 2) in float v_alpha;

void main() {
    if (ALPHA_TEST) {
        MaterialParams m = materials[draw.material];
        float alpha = m.base_color.a * v_alpha;
        if (material_has(m, SLOT_BASE_COLOR)) {
            alpha *= texture(t_base_color, material_uv(m, SLOT_BASE_COLOR, v_uv0, v_uv1)).a;
        }
        if (alpha < m.emissive_cutoff.w) {
            discard;
        }
    }
}
