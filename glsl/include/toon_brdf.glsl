// The lighting functions per shading model. Rust twin: crates/toon/src/twin/*.rs; every
// function here has a namesake there, and the GPU tests compare them pixel by pixel.
#ifndef SUMI_TOON_BRDF
#define SUMI_TOON_BRDF

const float PI = 3.14159265358979;

// SPEC 2, step 1.
float half_lambert(vec3 n, vec3 l) {
    return dot(n, l) * 0.5 + 0.5;
}

// SPEC 2 + 3: the cel shading value fed to the ramp. `ao` is the G-buffer AO, which the
// base pass already made lerp(1, ao, intensity); `visibility` is the received shadow.
float body_shade(float hl, float ao, float shadow_mask, float mask_alpha, float visibility) {
    float light_with_ao = hl * ao * visibility;
    return mix(light_with_ao, shadow_mask, mask_alpha);
}

// SPEC 4, documented form: where the light is in the face map's sweep (1 = in front,
// 0.5 = at the side, 0 = behind, angle-linear around the head's up axis) and whether the
// map must be read mirrored (light from the head's -right side).
vec2 face_light(vec3 front, vec3 right, vec3 l) {
    float f = dot(front, l);
    float r = dot(right, l);
    float sweep = (f == 0.0 && r == 0.0) ? 0.5 : 1.0 - atan(abs(r), f) / PI;
    return vec2(sweep, r < 0.0 ? 1.0 : 0.0);
}

// How lit a texel with face-map value `map_value` is at `sweep` (lit when value <= sweep).
float face_lit_amount(float map_value, float sweep, float smooth_range) {
    if (smooth_range <= 0.0) {
        return map_value <= sweep ? 1.0 : 0.0;
    }
    float t = clamp((sweep - (map_value - smooth_range)) / (2.0 * smooth_range), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// SPEC 4: the face shading value fed to the ramp.
float face_shade(float sdf, float sdf_mirrored, vec3 front, vec3 right, vec3 l, float smoothing,
                 float shadow_mask, float mask_alpha, float visibility) {
    vec2 fl = face_light(front, right, l);
    float map_value = fl.y > 0.5 ? sdf_mirrored : sdf;
    float sdf_range = shadow_mask * face_lit_amount(map_value, fl.x, smoothing) * visibility;
    return mix(sdf_range, shadow_mask, mask_alpha);
}

// SPEC 5: Blinn-Phong hair with a masked, smoothstep-sharpened highlight band.
vec3 hair_light(vec3 base, vec3 n, vec3 l, vec3 v, float mask, float intensity, float shininess,
                vec2 edges, float visibility) {
    float n_dot_l = max(0.0, dot(n, l)) * visibility;
    vec3 diffuse = base * n_dot_l;
    vec3 h = normalize(l + v);
    float n_dot_h = max(0.0, dot(n, h));
    float masked = intensity * pow(n_dot_h, shininess) * mask;
    float band = smoothstep(edges.x, edges.y, masked) * visibility;
    return diffuse + vec3(band);
}

// SPEC 6: Fresnel rim with exponent and threshold.
vec3 rim_light(vec3 n, vec3 v, vec3 color, float exponent, float threshold) {
    float rim = 1.0 - clamp(dot(n, v), 0.0, 1.0);
    rim = pow(rim, exponent);
    if (rim < threshold) {
        rim = 0.0;
    }
    return color * rim;
}

// Default lit: GGX distribution, height-correlated Smith visibility, Schlick Fresnel,
// Lambert diffuse. Returns BRDF * N.L * PI, so a white Lambert surface facing a light of
// radiance 1 reflects 1 (the punctual-light convention of three.js and Filament).
vec3 default_lit(vec3 base, float metallic, float roughness, vec3 n, vec3 v, vec3 l) {
    float a = max(roughness * roughness, 1e-3);
    float a2 = a * a;
    float n_dot_l = clamp(dot(n, l), 0.0, 1.0);
    float n_dot_v = clamp(abs(dot(n, v)), 1e-4, 1.0);
    vec3 h = normalize(l + v);
    float n_dot_h = clamp(dot(n, h), 0.0, 1.0);
    float v_dot_h = clamp(dot(v, h), 0.0, 1.0);
    float d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    float distribution = a2 / (PI * d * d);
    float vis = 0.5 / (n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2)
                     + n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2));
    vec3 f0 = mix(vec3(0.04), base, metallic);
    vec3 fresnel = f0 + (1.0 - f0) * pow(1.0 - v_dot_h, 5.0);
    vec3 diffuse = (1.0 - fresnel) * (1.0 - metallic) * base / PI;
    return (diffuse + distribution * vis * fresnel) * n_dot_l * PI;
}

#endif
