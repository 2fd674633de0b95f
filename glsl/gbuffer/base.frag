#version 460
// Base pass fragment stage: a material's textures and constants -> the G-buffer.
#include "gbuffer.glsl"
#include "scene_types.glsl"

layout(constant_id = 0) const bool ALPHA_TEST = false;

layout(push_constant) uniform Draw {
    uint instance;
    uint material;
} draw;

layout(binding = 0, std140) uniform Frame {
    FrameUniforms frame;
};

layout(binding = 2, std430) readonly buffer Materials {
    MaterialParams materials[];
};

#include "material_surface.glsl"

layout(location = 0) out vec4 o_t0;
layout(location = 1) out vec4 o_t1;
layout(location = 2) out vec4 o_t2;
layout(location = 3) out vec4 o_t3;
layout(location = 4) out vec4 o_t4;
layout(location = 5) out vec4 o_t5;

void main() {
    GBuffer g;
    float alpha;
    material_surface(gl_FrontFacing, ALPHA_TEST, g, alpha);
    encode_gbuffer(g, o_t0, o_t1, o_t2, o_t3, o_t4, o_t5);
}
