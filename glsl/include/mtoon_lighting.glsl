// MToon 1.0 lighting of one G-buffer pixel, as UniVRM's MToon10 shader computes it (the
// reference of VRMC_materials_mtoon): the main light as its ForwardBase pass (with GI and
// emission), every other light as its ForwardAdd pass. Rust twin: crates/toon/src/twin/mtoon.rs.
// The including shader declares `materials[]`, `lights[]` and `params`.
#ifndef SUMI_MTOON_LIGHTING
#define SUMI_MTOON_LIGHTING
#include "gbuffer.glsl"
#include "scene_types.glsl"
#include "toon_lights.glsl"

// saturate((t - a) / (b - a)), with the width kept above 1e-5 (shading toony 1 is a step).
float mtoon_linearstep(float a, float b, float t) {
    return clamp((t - a) / max(b - a, 1e-5), 0.0, 1.0);
}

// The main light's shade: lerp(-1, 1, linearstep(-1, 1, N.L)) shifted, then the toony
// window, times the light's attenuation (the received shadow).
float mtoon_shade_main(float ndotl, float shift, float toony, float attenuation) {
    float shade_input = clamp(ndotl, -1.0, 1.0);
    return mtoon_linearstep(-1.0 + toony, 1.0 - toony, shade_input + shift) * attenuation;
}

// An additional light's shade: N.L shifted, then the toony window.
float mtoon_shade_additional(float ndotl, float shift, float toony) {
    return mtoon_linearstep(-1.0 + toony, 1.0 - toony, ndotl + shift);
}

// An additional light's heuristic shadow term: half strength, darkened on the back side.
float mtoon_additional_shadow(float ndotl, float attenuation) {
    return attenuation * 0.5 * (min(0.0, ndotl) + 1.0);
}

// sumi's ambient as a direction-dependent GI: sky colour straight up, ground colour straight
// down, blended by n.y (a uniform ambient when both are equal).
vec3 mtoon_raw_gi(vec3 n, vec3 sky, vec3 ground) {
    return mix(ground, sky, clamp(n.y * 0.5 + 0.5, 0.0, 1.0));
}

// gi(n) = lerp(rawGi(n), (rawGi(up) + rawGi(down)) / 2, giEqualization).
vec3 mtoon_gi(vec3 n, vec3 sky, vec3 ground, float equalization) {
    return mix(mtoon_raw_gi(n, sky, ground), (sky + ground) * 0.5, equalization);
}

// The lit colour of an MToon pixel of material `mi` at `p`, seen along `v`.
// `main_only` skips the additional lights (MToon's outline pass).
vec3 shade_mtoon(GBuffer g, uint mi, vec3 p, vec3 v, bool main_only) {
    vec3 lit = g.base_color;
    vec3 shade = mtoon_shade_color(g);
    vec4 shade_params = materials[mi].mtoon_shade;
    vec4 shift_params = materials[mi].mtoon_shift;
    float shift = shift_params.x + g.highlight_mask * shift_params.y;
    float toony = shade_params.w;
    float mix_factor = shift_params.w;
    bool over_pi = (params.counts.z & OPTION_DIRECT_OVER_PI) != 0u;
    float scale = over_pi ? 1.0 / 3.14159265358979 : 1.0;
    uint count = min(params.counts.x, uint(lights.length()));
    uint main_light = params.counts.y;
    float receives = materials[mi].rim_params.y;
    vec3 total = vec3(0.0);
    vec3 main_radiance = vec3(0.0);
    vec3 additional_rim = vec3(0.0);
    if (main_light < count) {
        LightData light = lights[main_light];
        vec4 la = light_direction_attenuation(light, p);
        vec3 radiance = light.color.rgb * la.w * scale;
        float ndotl = dot(g.normal, la.xyz);
        float visibility = mix(1.0, shadow_visibility(u_shadow, params, p, g.normal), receives);
        float s = mtoon_shade_main(ndotl, shift, toony, visibility);
        total += mix(shade, lit, s) * radiance;
        main_radiance = radiance;
    }
    // The other lights after the main one, outside its branch (see shade_pixel).
    for (uint i = main_light < count ? 1u : 0u; EXTRA_LIGHTS && i < count && !main_only; i++) {
        LightData light = lights[i];
        vec4 la = light_direction_attenuation(light, p);
        if (la.w <= 0.0) {
            continue;
        }
        vec3 radiance = light.color.rgb * la.w * scale;
        float ndotl = dot(g.normal, la.xyz);
        float s = mtoon_shade_additional(ndotl, shift, toony);
        float shadow = mtoon_additional_shadow(ndotl, 1.0);
        total += mix(shade, lit, s) * radiance * shadow;
        additional_rim += radiance * shadow;
    }
    vec3 sky = params.ambient.rgb;
    vec3 ground = params.ambient_ground.rgb;
    total += lit * mtoon_gi(g.normal, sky, ground, shift_params.z);
    vec3 rim_light = mix(vec3(1.0), main_radiance + mtoon_raw_gi(g.normal, sky, ground), mix_factor)
        + additional_rim * mix_factor;
    vec3 bound = mtoon_rim_bound(materials[mi].mtoon_matcap.rgb, materials[mi].mtoon_rim.rgb);
    total += mtoon_rim_color(g, bound) * rim_light;
    return total;
}

#endif
