// The decoded G-buffer and its encoding. The bit layout comes from the generated
// gbuffer_layout.glsl (from crates/gbuffer/src/layout.rs); Rust twin: crates/gbuffer/src/encoding.rs.
#ifndef SUMI_GBUFFER
#define SUMI_GBUFFER
#include "gbuffer_layout.glsl"

struct GBuffer {
    vec3 base_color;
    float ao;
    vec3 normal;
    uint shading_model;
    uint flags;
    float roughness;
    float metallic;
    uint material_index;
    float shadow_mask;
    float face_sdf;
    float face_sdf_mirrored;
    float highlight_mask;
    uint outline_id;
    float lines_mask;
    float hair_mask;
    vec3 emission;
};

vec2 oct_sign_not_zero(vec2 v) {
    return vec2(v.x >= 0.0 ? 1.0 : -1.0, v.y >= 0.0 ? 1.0 : -1.0);
}

// Unit normal -> octahedral coordinates in 0..1.
vec2 oct_encode(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 p = n.xy;
    if (n.z < 0.0) {
        p = (1.0 - abs(p.yx)) * oct_sign_not_zero(p);
    }
    return p * 0.5 + 0.5;
}

// Octahedral coordinates in 0..1 -> unit normal.
vec3 oct_decode(vec2 e) {
    vec2 f = e * 2.0 - 1.0;
    vec3 n = vec3(f.x, f.y, 1.0 - abs(f.x) - abs(f.y));
    float t = max(-n.z, 0.0);
    n.x += n.x >= 0.0 ? -t : t;
    n.y += n.y >= 0.0 ? -t : t;
    return normalize(n);
}

void encode_gbuffer(GBuffer g, out vec4 t0, out vec4 t1, out vec4 t2, out vec4 t3, out vec4 t4, out vec4 t5) {
    GBufferFields f;
    f.base_color_r = g.base_color.r;
    f.base_color_g = g.base_color.g;
    f.base_color_b = g.base_color.b;
    f.ao = g.ao;
    vec2 oct = oct_encode(g.normal);
    f.normal_oct_x = oct.x;
    f.normal_oct_y = oct.y;
    f.shading_model = g.shading_model;
    f.flags = g.flags;
    f.roughness = g.roughness;
    f.metallic = g.metallic;
    f.material_index = g.material_index;
    f.shadow_mask = g.shadow_mask;
    f.face_sdf = g.face_sdf;
    f.face_sdf_mirrored = g.face_sdf_mirrored;
    f.highlight_mask = g.highlight_mask;
    f.outline_id = g.outline_id;
    f.lines_mask = g.lines_mask;
    f.hair_mask = g.hair_mask;
    f.spare = 0.0;
    f.emission_r = g.emission.r;
    f.emission_g = g.emission.g;
    f.emission_b = g.emission.b;
    f.emission_spare = 0.0;
    gbuffer_pack(f, t0, t1, t2, t3, t4, t5);
}

GBuffer decode_gbuffer(vec4 t0, vec4 t1, vec4 t2, vec4 t3, vec4 t4, vec4 t5) {
    GBufferFields f = gbuffer_unpack(t0, t1, t2, t3, t4, t5);
    GBuffer g;
    g.base_color = vec3(f.base_color_r, f.base_color_g, f.base_color_b);
    g.ao = f.ao;
    g.normal = oct_decode(vec2(f.normal_oct_x, f.normal_oct_y));
    g.shading_model = f.shading_model;
    g.flags = f.flags;
    g.roughness = f.roughness;
    g.metallic = f.metallic;
    g.material_index = f.material_index;
    g.shadow_mask = f.shadow_mask;
    g.face_sdf = f.face_sdf;
    g.face_sdf_mirrored = f.face_sdf_mirrored;
    g.highlight_mask = f.highlight_mask;
    g.outline_id = f.outline_id;
    g.lines_mask = f.lines_mask;
    g.hair_mask = f.hair_mask;
    g.emission = vec3(f.emission_r, f.emission_g, f.emission_b);
    return g;
}

// MToon: the shade colour stored square-root encoded in the toon channels, the shift
// sample in the highlight channel (twin: GBuffer::set_mtoon_shade / mtoon_shade).
vec3 mtoon_shade_color(GBuffer g) {
    vec3 s = vec3(g.shadow_mask, g.face_sdf, g.face_sdf_mirrored);
    return s * s;
}

// MToon: the rim term over its per-channel bound, square-root encoded in the roughness,
// metallic and AO channels (twin: GBuffer::set_mtoon_rim / mtoon_rim).
vec3 mtoon_rim_color(GBuffer g, vec3 bound) {
    vec3 s = vec3(g.roughness, g.metallic, g.ao);
    return s * s * bound;
}

// Twin: sumi_gbuffer::encoding::mtoon_rim_bound (the matcap factor is 0 without a texture).
vec3 mtoon_rim_bound(vec3 matcap_factor, vec3 rim_color) {
    return max(max(matcap_factor, vec3(0.0)) + max(rim_color, vec3(0.0)), vec3(1e-6));
}

void mtoon_store(inout GBuffer g, vec3 shade, float shift_sample, vec3 rim, vec3 bound) {
    vec3 s = sqrt(clamp(shade, vec3(0.0), vec3(1.0)));
    g.shadow_mask = s.r;
    g.face_sdf = s.g;
    g.face_sdf_mirrored = s.b;
    g.highlight_mask = shift_sample;
    vec3 r = sqrt(clamp(rim / bound, vec3(0.0), vec3(1.0)));
    g.roughness = r.r;
    g.metallic = r.g;
    g.ao = r.b;
}
#endif
