#version 460
// Debug views of the G-buffer: one meaning at a time, display-ready (RGBA8 UNORM, the
// base colour sRGB-encoded). Rust twin: crates/gbuffer/src/debug_view.rs.
#include "gbuffer.glsl"

layout(binding = 0) uniform sampler2D u_color;
layout(binding = 1) uniform sampler2D u_normal;
layout(binding = 2) uniform sampler2D u_surface;
layout(binding = 3) uniform sampler2D u_toon;
layout(binding = 4) uniform sampler2D u_masks;
layout(binding = 5) uniform sampler2D u_depth;
layout(binding = 6) uniform sampler2D u_custom_depth;
layout(binding = 7) uniform sampler2D u_hair_depth;

layout(push_constant) uniform View {
    uint view;
    float near;
    float far;
    float depth_near;
    float depth_far;
} pc;

layout(location = 0) out vec4 o_color;

vec3 model_color(uint model) {
    if (model == SHADING_MODEL_UNLIT) return vec3(0.5);
    if (model == SHADING_MODEL_DEFAULT_LIT) return vec3(0.2, 0.4, 1.0);
    if (model == SHADING_MODEL_TOON_BODY) return vec3(1.0, 0.6, 0.2);
    if (model == SHADING_MODEL_TOON_FACE) return vec3(1.0, 0.75, 0.8);
    if (model == SHADING_MODEL_TOON_HAIR) return vec3(0.6, 0.3, 0.9);
    if (model == SHADING_MODEL_MTOON) return vec3(0.3, 0.9, 0.4);
    return vec3(1.0, 0.0, 0.0);
}

vec3 index_color(uint index) {
    uint h = (index + 1u) * 2654435761u;
    return vec3(float(h & 255u), float((h >> 8) & 255u), float((h >> 16) & 255u)) / 255.0;
}

float srgb_encode(float c) {
    return c <= 0.0031308 ? c * 12.92 : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

// Linear view depth of a 0..1 depth value, mapped to 1 (near) .. 0 (far) over the range.
float depth_display(float d) {
    if (d >= 1.0) return 0.0;
    float z = pc.far > 0.0 ? pc.near * pc.far / (pc.far - d * (pc.far - pc.near)) : pc.near / max(1.0 - d, 1e-7);
    return clamp((pc.depth_far - z) / max(pc.depth_far - pc.depth_near, 1e-6), 0.0, 1.0);
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    float depth = texelFetch(u_depth, p, 0).r;
    GBuffer g = decode_gbuffer(
        texelFetch(u_color, p, 0),
        texelFetch(u_normal, p, 0),
        texelFetch(u_surface, p, 0),
        texelFetch(u_toon, p, 0),
        texelFetch(u_masks, p, 0),
        vec4(0.0)); // no debug view shows the emission target
    vec3 c = vec3(0.0);
    bool background = depth >= 1.0;
    switch (pc.view) {
        case 0u: c = background ? vec3(0.0) : model_color(g.shading_model); break;
        case 1u: c = background ? vec3(0.0) : g.normal * 0.5 + 0.5; break;
        case 2u: c = vec3(srgb_encode(g.base_color.r), srgb_encode(g.base_color.g), srgb_encode(g.base_color.b)); break;
        case 3u: c = vec3(g.ao); break;
        case 4u: c = vec3(g.roughness); break;
        case 5u: c = vec3(g.metallic); break;
        case 6u: c = background ? vec3(0.0) : index_color(g.material_index); break;
        case 7u: c = vec3(g.shadow_mask); break;
        case 8u: c = vec3(g.face_sdf); break;
        case 9u: c = vec3(g.face_sdf_mirrored); break;
        case 10u: c = vec3(g.highlight_mask); break;
        case 11u: c = g.outline_id == 0u ? vec3(0.0) : index_color(g.outline_id); break;
        case 12u: c = vec3(g.lines_mask); break;
        case 13u: c = vec3(g.hair_mask); break;
        case 14u: c = vec3(g.flags & 1u, (g.flags >> 1) & 1u, (g.flags >> 2) & 1u) * ((g.flags & 8u) != 0u ? 1.0 : 0.5); break;
        case 15u: c = vec3(depth_display(depth)); break;
        case 16u: c = vec3(depth_display(texelFetch(u_custom_depth, p, 0).r)); break;
        case 17u: c = vec3(depth_display(texelFetch(u_hair_depth, p, 0).r)); break;
        default: c = vec3(1.0, 0.0, 1.0); break;
    }
    o_color = vec4(c, 1.0);
}
