// A material's surface at the current fragment: its textures and constants sampled into
// a G-buffer pixel (before encoding) and its alpha. Shared by the base pass (which encodes
// it) and the forward passes (which light it at once), so both read a material one way.
// The including shader declares `draw` (push constants), `frame`, `materials[]` and the
// `ALPHA_TEST` specialisation constant, and the vertex outputs of base.vert at the locations
// below.
#ifndef SUMI_MATERIAL_SURFACE
#define SUMI_MATERIAL_SURFACE
#include "gbuffer.glsl"
#include "scene_types.glsl"
#include "material_sampling.glsl"
#include "mtoon_surface.glsl"

layout(binding = 3) uniform sampler2D t_base_color;
layout(binding = 4) uniform sampler2D t_metallic_roughness;
layout(binding = 5) uniform sampler2D t_normal;
layout(binding = 6) uniform sampler2D t_occlusion;
layout(binding = 7) uniform sampler2D t_shadow_mask;
layout(binding = 8) uniform sampler2D t_toon_ao;
layout(binding = 9) uniform sampler2D t_face_sdf;
layout(binding = 10) uniform sampler2D t_highlight_mask;
layout(binding = 11) uniform sampler2D t_lines_mask;
layout(binding = 12) uniform sampler2D t_emissive;

// The material's feature row (`MaterialParams::ids`), specialised per pipeline
// (`PipelineKey::features`; ids from MATERIAL_FEATURES_CONSTANT_ID): CPU rasterisers run
// both sides of every branch under a lane mask, so the slot and flag tests below must fold
// when the pipeline is made, or every fragment pays for every texture slot.
layout(constant_id = 16) const uint MATERIAL_IDS_X = 0u;
layout(constant_id = 17) const uint MATERIAL_IDS_Y = 0u;
layout(constant_id = 18) const uint MATERIAL_IDS_Z = 0u;
layout(constant_id = 19) const uint MATERIAL_IDS_W = 0u;

layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec4 v_tangent;
layout(location = 2) in vec2 v_uv0;
layout(location = 3) in vec2 v_uv1;
layout(location = 4) in vec4 v_color;

UvGradients grads;
vec2 uv0;
vec2 uv1;

// The texel of `slot` here. The material's slot tests are specialisation constants, so the
// samples run in uniform control flow and take implicit derivatives, except in alpha-tested
// variants, whose discard masks lanes off before most samples: they use the gradients taken
// at the start.
vec4 slot_texel(sampler2D tex, uvec4 ids, uint slot) {
    if (ALPHA_TEST) {
        return material_sample(tex, draw.material, ids, slot, uv0, uv1, grads);
    }
    return material_sample_implicit(tex, draw.material, ids, slot, uv0, uv1);
}

vec4 sample_slot(uvec4 ids, uint slot, sampler2D tex, vec4 fallback) {
    return material_has(ids, slot) ? slot_texel(tex, ids, slot) : fallback;
}

// The MToon channels of pixel `g` (normal already set): shade colour, shift sample and the
// rim term before lighting (layout: crates/gbuffer/src/layout.rs, "MToon:" meanings).
// `base_texel` is the base-colour texture sample (reused as the shade-multiply texture when
// the material says they are the same).
void mtoon_surface(inout GBuffer g, uint mi, uvec4 ids, vec3 base_texel) {
    vec3 shade_texel = (ids.w & MATERIAL_SHADE_IS_BASE) != 0u
        ? base_texel
        : sample_slot(ids, SLOT_MTOON_SHADE_MULTIPLY, t_shadow_mask, vec4(1.0)).rgb;
    vec3 shade = materials[mi].mtoon_shade.rgb * shade_texel;
    float shift_sample = sample_slot(ids, SLOT_MTOON_SHADING_SHIFT, t_toon_ao, vec4(0.0)).r;
    vec4 mc = materials[mi].mtoon_matcap;
    vec4 rc = materials[mi].mtoon_rim;
    vec3 bound = mtoon_rim_bound(mc.rgb, rc.rgb);
    if ((ids.w & MATERIAL_MTOON_RIM) == 0u) {
        mtoon_store(g, shade, shift_sample, vec3(0.0), bound);
        g.lines_mask = 0.0;
        return;
    }
    vec4 ndc = vec4(gl_FragCoord.xy * frame.viewport.zw * 2.0 - 1.0, gl_FragCoord.z, 1.0);
    vec4 world = frame.inv_view_proj * ndc;
    world /= world.w;
    vec3 v = normalize(frame.camera_position.xyz - world.xyz);
    vec3 matcap = vec3(0.0);
    if (material_has(ids, SLOT_MTOON_MATCAP)) {
        vec3 view_pos = (frame.view * world).xyz;
        vec2 muv = mtoon_matcap_uv(normalize(mat3(frame.view) * g.normal), normalize(-view_pos));
        matcap = textureLod(t_face_sdf, muv, 0.0).rgb;
    }
    vec3 rim_multiply = sample_slot(ids, SLOT_MTOON_RIM_MULTIPLY, t_highlight_mask, vec4(1.0)).rgb;
    vec3 rim = mtoon_rim_term(g.normal, v, matcap, mc.rgb, rc.rgb, rc.w, mc.w) * rim_multiply;
    mtoon_store(g, shade, shift_sample, rim, bound);
    g.lines_mask = 0.0;
}

// The surface of material `draw.material` here; `front_facing` false flips the normal (a
// back face of a double-sided material); `alpha_test` discards below the cutoff.
void material_surface(bool front_facing, bool alpha_test, out GBuffer g, out float alpha) {
    grads = uv_gradients(v_uv0, v_uv1);
    uv0 = v_uv0;
    uv1 = v_uv1;
    uint mi = draw.material;
    uvec4 ids = uvec4(MATERIAL_IDS_X, MATERIAL_IDS_Y, MATERIAL_IDS_Z, MATERIAL_IDS_W);
    uint model = ids.x & 15u;
    bool mtoon = model == SHADING_MODEL_MTOON;
    if (mtoon && (ids.w & MATERIAL_UV_ANIMATION) != 0u) {
        // The mask is read at the unanimated coordinates; every other slot but the matcap
        // at the animated ones (VRMC_materials_mtoon, UV Animation).
        float mask = sample_slot(ids, SLOT_MTOON_UV_ANIMATION_MASK, t_lines_mask, vec4(1.0)).b;
        vec4 anim = materials[mi].mtoon_uv_animation;
        mat2 r = mtoon_uv_rotation(anim.z * mask * frame.params.w);
        vec2 scroll = anim.xy * mask * frame.params.w;
        uv0 = mtoon_animate_uv(v_uv0, r, scroll);
        uv1 = mtoon_animate_uv(v_uv1, r, scroll);
        grads = UvGradients(r * grads.dx0, r * grads.dy0, r * grads.dx1, r * grads.dy1);
    }
    vec4 vertex_color = mtoon ? vec4(1.0) : v_color; // MToon ignores vertex colours
    vec4 base_texel = sample_slot(ids, SLOT_BASE_COLOR, t_base_color, vec4(1.0));
    vec4 base = materials[mi].base_color * vertex_color * base_texel;
    if (alpha_test && base.a < materials[mi].emissive_cutoff.w) {
        discard;
    }
    alpha = base.a;

    vec3 n = normalize(v_normal);
    vec3 t = v_tangent.xyz;
    float handedness = v_tangent.w;
    if (!front_facing) {
        n = -n;
        t = -t;
    }
    vec4 pbr = materials[mi].pbr;
    if (material_has(ids, SLOT_NORMAL)) {
        t = normalize(t - n * dot(n, t));
        vec3 b = cross(n, t) * (handedness < 0.0 ? -1.0 : 1.0);
        vec3 tn = slot_texel(t_normal, ids, SLOT_NORMAL).xyz * 2.0 - 1.0;
        tn.xy *= pbr.z;
        n = normalize(t * tn.x + b * tn.y + n * tn.z);
    }

    g.base_color = base.rgb;
    g.normal = n;
    g.shading_model = model;
    g.flags = (ids.x >> 4) & 15u;
    g.material_index = draw.material;
    vec4 rim_params = materials[mi].rim_params;
    g.outline_id = uint(rim_params.z * 255.0 + 0.5);
    g.hair_mask = rim_params.w;
    g.emission = sample_slot(ids, SLOT_EMISSIVE, t_emissive, vec4(1.0)).rgb;
    if (mtoon) {
        mtoon_surface(g, mi, ids, base_texel.rgb);
    } else {
        vec4 mr = sample_slot(ids, SLOT_METALLIC_ROUGHNESS, t_metallic_roughness, vec4(1.0));
        float occlusion = sample_slot(ids, SLOT_OCCLUSION, t_occlusion, vec4(1.0)).r;
        float ao = 1.0 + pbr.w * (occlusion - 1.0);
        if (model >= SHADING_MODEL_TOON_BODY) {
            float toon_ao = sample_slot(ids, SLOT_TOON_AO, t_toon_ao, vec4(occlusion)).r;
            ao = mix(1.0, toon_ao, materials[mi].toon.y);
        }
        g.ao = ao;
        g.roughness = pbr.y * mr.g;
        g.metallic = pbr.x * mr.b;
        g.shadow_mask = sample_slot(ids, SLOT_SHADOW_MASK, t_shadow_mask, vec4(1.0)).r;
        g.face_sdf = 0.0;
        g.face_sdf_mirrored = 0.0;
        if (material_has(ids, SLOT_FACE_SDF)) {
            vec2 uv = material_uv(mi, ids, SLOT_FACE_SDF, uv0, uv1);
            vec2 dx, dy;
            material_gradients(mi, ids, SLOT_FACE_SDF, grads, dx, dy);
            g.face_sdf = textureGrad(t_face_sdf, uv, dx, dy).r;
            g.face_sdf_mirrored = textureGrad(t_face_sdf, vec2(1.0 - uv.x, uv.y), vec2(-dx.x, dx.y), vec2(-dy.x, dy.y)).r;
        }
        g.highlight_mask = sample_slot(ids, SLOT_HIGHLIGHT_MASK, t_highlight_mask, vec4(1.0)).r;
        g.lines_mask = sample_slot(ids, SLOT_LINES_MASK, t_lines_mask, vec4(0.0)).r;
    }
}

#endif
