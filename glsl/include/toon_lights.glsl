// Punctual lights (KHR_lights_punctual attenuation) and the main light's shadow map.
// Rust twin: crates/toon/src/twin/lights.rs.
#ifndef SUMI_TOON_LIGHTS
#define SUMI_TOON_LIGHTS
#include "toon_types.glsl"

// Direction towards the light (xyz) and the radiance arriving at `p` (in w: attenuation).
vec4 light_direction_attenuation(LightData light, vec3 p) {
    if (light.position_kind.w == 0.0) {
        return vec4(-light.direction_range.xyz, 1.0);
    }
    vec3 d = light.position_kind.xyz - p;
    float dist2 = max(dot(d, d), 1e-8);
    float dist = sqrt(dist2);
    vec3 l = d / dist;
    float att = 1.0 / dist2;
    float range = light.direction_range.w;
    if (range > 0.0) {
        float x = dist / range;
        float window = clamp(1.0 - x * x * x * x, 0.0, 1.0);
        att *= window * window;
    }
    if (light.position_kind.w == 2.0) {
        float cd = dot(light.direction_range.xyz, -l);
        float t = clamp((cd - light.cone.x) / max(light.cone.y - light.cone.x, 1e-4), 0.0, 1.0);
        att *= t * t;
    }
    return vec4(l, att);
}

// Whether the pipeline may read a shadow map (a pipeline variant; the frame's
// OPTION_SHADOWS still decides). False folds the lookup away: CPU rasterisers would run it
// under a lane mask for every pixel even with shadows off.
layout(constant_id = 8) const bool SHADOW_MAP = true;

// Whether the pipeline lights more than the main light (a pipeline variant; the rig's light
// count still decides). False compiles the loop over the other lights away: a rig of one
// light never runs it, and llvmpipe compiles each variant at its first draw, so a pipeline
// without the loop is a shorter wait on a first frame.
layout(constant_id = 9) const bool EXTRA_LIGHTS = true;

// Crisp received shadow from a 3x3 depth comparison: the lit fraction through a
// smoothstep of half-width `edge` around 0.5 (a hard step when `edge` is 0).
float shadow_lookup(sampler2D shadow_map, LightingParams params, vec3 p, vec3 n) {
    vec4 c = params.shadow_view_proj * vec4(p + n * params.shadow.z, 1.0);
    vec3 s = c.xyz / c.w;
    vec2 uv = s.xy * 0.5 + 0.5;
    if (uv.x < 0.0 || uv.x > 1.0 || uv.y < 0.0 || uv.y > 1.0 || s.z > 1.0) {
        return 1.0;
    }
    ivec2 size = textureSize(shadow_map, 0);
    ivec2 center = ivec2(uv * vec2(size));
    // The 3x3 texels around `center` (indices clamped to the map) from four gathers of the
    // 2x2 blocks whose top-left texels are center + (-1 | +1, -1 | +1): the sampler clamps
    // to the edge, so a gather at the blocks' shared corner reads exactly those texels.
    // Gather order: x (i0, j1), y (i1, j1), z (i1, j0), w (i0, j0); the blocks' texels
    // beyond the 3x3 are left out. Four texture reads instead of nine.
    vec2 texel = 1.0 / vec2(size);
    float depth = s.z - params.shadow.y;
    vec2 corner = vec2(center);
    vec4 top_left = step(depth, textureGather(shadow_map, corner * texel));
    vec4 top_right = step(depth, textureGather(shadow_map, (corner + vec2(2.0, 0.0)) * texel));
    vec4 bottom_left = step(depth, textureGather(shadow_map, (corner + vec2(0.0, 2.0)) * texel));
    vec4 bottom_right = step(depth, textureGather(shadow_map, (corner + vec2(2.0)) * texel));
    float lit = dot(top_left, vec4(1.0)) + top_right.x + top_right.w + bottom_left.z
        + bottom_left.w + bottom_right.w;
    float pcf = lit / 9.0;
    float edge = params.shadow.x;
    return edge > 0.0 ? smoothstep(0.5 - edge, 0.5 + edge, pcf) : step(0.5, pcf);
}

// The main light's received-shadow visibility at `p` (normal `n`): 1 without shadows.
float shadow_visibility(sampler2D shadow_map, LightingParams params, vec3 p, vec3 n) {
    if (SHADOW_MAP && (params.counts.z & OPTION_SHADOWS) != 0u) {
        return shadow_lookup(shadow_map, params, p, n);
    }
    return 1.0;
}

#endif
