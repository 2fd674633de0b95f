// One G-buffer pixel lit by every light: the per-model BxDFs of toon_brdf.glsl combined by
// the documented multi-light rule (docs/lighting.md). Rust twin: crates/toon/src/twin/shade.rs.
// The including shader declares `frame`, `materials[]`, `lights[]`, `params`, `u_ramp` and
// `u_shadow`.
#ifndef SUMI_TOON_SHADE
#define SUMI_TOON_SHADE
#include "gbuffer.glsl"
#include "scene_types.glsl"
#include "toon_brdf.glsl"
#include "toon_lights.glsl"
#include "mtoon_lighting.glsl"

// The ramp atlas row `row` at shading value `s`, filtered linearly along the row exactly
// like the Rust twin (two texel fetches, so GPU and twin agree to float precision).
vec3 ramp_lookup(float s, int row) {
    int width = textureSize(u_ramp, 0).x;
    float p = clamp(s, 0.0, 1.0) * float(width) - 0.5;
    float i = floor(p);
    float f = p - i;
    int i0 = clamp(int(i), 0, width - 1);
    int i1 = clamp(int(i) + 1, 0, width - 1);
    return mix(texelFetch(u_ramp, ivec2(i0, row), 0).rgb, texelFetch(u_ramp, ivec2(i1, row), 0).rgb, f);
}

// The toon shading value of `model` for one light (`toon` = the material's toon constants).
float toon_value(GBuffer g, uint model, uint mi, vec4 toon, vec3 l, float visibility) {
    if (model == SHADING_MODEL_TOON_FACE) {
        return face_shade(g.face_sdf, g.face_sdf_mirrored, materials[mi].head_front.xyz,
                          materials[mi].head_right.xyz, l, toon.z, g.shadow_mask, toon.x, visibility);
    }
    return body_shade(half_lambert(g.normal, l), g.ao, g.shadow_mask, toon.x, visibility);
}

// One light's term for a pixel of shading model `model`: direction `l`, arriving
// `radiance`, received-shadow `visibility`; `main` says whether it is the main light (whose
// ramp band is taken whole; another light adds only what it lifts above the ramp's floor).
vec3 light_term(GBuffer g, uint model, uint mi, vec4 toon, int row, vec3 ramp_floor, vec3 v,
                vec3 l, vec3 radiance, float visibility, bool main) {
    vec3 base = g.base_color;
    if (model == SHADING_MODEL_DEFAULT_LIT) {
        return default_lit(base, g.metallic, g.roughness, g.normal, v, l) * radiance * visibility;
    }
    if (model == SHADING_MODEL_TOON_HAIR) {
        vec4 hair = materials[mi].hair;
        return hair_light(base, g.normal, l, v, g.highlight_mask, hair.x, hair.y, hair.zw,
                          visibility) * radiance;
    }
    vec3 ramp = ramp_lookup(toon_value(g, model, mi, toon, l, visibility), row);
    vec3 band = main ? ramp : max(ramp - ramp_floor, vec3(0.0));
    return base * band * radiance;
}

// The lit colour of a pixel of shading model `model` (a constant in the specialised
// per-model pipelines, so the branches below fold away) and material row `mi`;
// `main_only` lights it by the main light alone (MToon's outline pass does). The main
// light (with its shadow map) is lit first, outside the loop over the others: CPU
// rasterisers run every branch of a loop body, so a shadow lookup inside the loop would be
// paid once per light.
vec3 shade_pixel(GBuffer g, uint model, uint mi, vec3 p, vec3 v, bool main_only) {
    vec3 base = g.base_color;
    vec3 emission = materials[mi].emissive_cutoff.rgb * g.emission;
    if (model == SHADING_MODEL_UNLIT) {
        return base + emission;
    }
    if (model == SHADING_MODEL_MTOON) {
        return shade_mtoon(g, mi, p, v, main_only) + emission;
    }
    uint count = min(params.counts.x, uint(lights.length()));
    uint main_light = params.counts.y;
    vec3 total = params.ambient.rgb * base * g.ao;
    vec4 rim_params = materials[mi].rim_params;
    vec4 toon = materials[mi].toon;
    float receives = rim_params.y;
    int row = int(toon.w * float(textureSize(u_ramp, 0).y));
    vec3 ramp_floor = ramp_lookup(0.0, row);
    vec3 main_l = vec3(0.0);
    if (main_light < count) {
        LightData light = lights[main_light];
        vec4 la = light_direction_attenuation(light, p);
        main_l = la.xyz;
        float visibility = mix(1.0, shadow_visibility(u_shadow, params, p, g.normal), receives);
        total += light_term(g, model, mi, toon, row, ramp_floor, v, la.xyz,
                            light.color.rgb * la.w, visibility, true);
    }
    // The main light is lights[0] when there is one (LightRig::light_data).
    for (uint i = main_light < count ? 1u : 0u; EXTRA_LIGHTS && i < count && !main_only; i++) {
        LightData light = lights[i];
        vec4 la = light_direction_attenuation(light, p);
        if (la.w <= 0.0) {
            continue; // out of range or outside the cone: this light does not touch the pixel
        }
        total += light_term(g, model, mi, toon, row, ramp_floor, v, la.xyz,
                            light.color.rgb * la.w, 1.0, false);
    }
    if (model >= SHADING_MODEL_TOON_BODY) {
        vec4 rim_color = materials[mi].rim;
        vec3 rim = rim_light(g.normal, v, rim_color.rgb, rim_color.w, rim_params.x);
        if ((params.counts.z & OPTION_RIM_LIT_SIDE) != 0u) {
            rim *= dot(g.normal, main_l) > 0.0 ? 1.0 : 0.0;
        }
        total += rim;
    }
    return total + emission;
}

#endif
