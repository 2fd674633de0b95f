#version 460
// Test shader: encodes one G-buffer pixel per fragment from a storage buffer of inputs,
// so tests can compare GLSL encoding with the Rust decoder.
#include "gbuffer.glsl"

struct Input {
    vec4 normal_model;   // xyz normal, w shading model
    vec4 flags_surface;  // x flags, y material index, z roughness, w metallic
    vec4 color_ao;       // rgb linear base colour, a ao
    vec4 toon;           // shadow mask, face sdf, face sdf mirrored, highlight mask
    vec4 masks;          // outline id, lines mask, hair mask, unused
    vec4 emission;       // emission rgb, unused
};

layout(binding = 0, std430) readonly buffer Inputs {
    Input inputs[];
};

layout(push_constant) uniform Push {
    uint width;
} pc;

layout(location = 0) out vec4 o_t0;
layout(location = 1) out vec4 o_t1;
layout(location = 2) out vec4 o_t2;
layout(location = 3) out vec4 o_t3;
layout(location = 4) out vec4 o_t4;
layout(location = 5) out vec4 o_t5;

void main() {
    uvec2 p = uvec2(gl_FragCoord.xy);
    Input i = inputs[p.y * pc.width + p.x];
    GBuffer g;
    g.normal = i.normal_model.xyz;
    g.shading_model = uint(i.normal_model.w);
    g.flags = uint(i.flags_surface.x);
    g.material_index = uint(i.flags_surface.y);
    g.roughness = i.flags_surface.z;
    g.metallic = i.flags_surface.w;
    g.base_color = i.color_ao.rgb;
    g.ao = i.color_ao.a;
    g.shadow_mask = i.toon.x;
    g.face_sdf = i.toon.y;
    g.face_sdf_mirrored = i.toon.z;
    g.highlight_mask = i.toon.w;
    g.outline_id = uint(i.masks.x);
    g.lines_mask = i.masks.y;
    g.hair_mask = i.masks.z;
    g.emission = i.emission.rgb;
    encode_gbuffer(g, o_t0, o_t1, o_t2, o_t3, o_t4, o_t5);
}
