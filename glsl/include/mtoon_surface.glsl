// MToon 1.0 surface terms computed in the base pass (they depend on the view, not on the
// lights): UV animation, the matcap coordinate and the rim term before lighting.
// Rust twin: crates/toon/src/twin/mtoon.rs.
#ifndef SUMI_MTOON_SURFACE
#define SUMI_MTOON_SURFACE

// The UV rotation of `angle` radians (counter-clockwise in U-right, V-down space, as
// KHR_texture_transform), column-major as in the MToon spec.
mat2 mtoon_uv_rotation(float angle) {
    float c = cos(angle);
    float s = sin(angle);
    return mat2(c, s, -s, c);
}

// MToon UV animation: rotation about (0.5, 0.5), then the scroll.
vec2 mtoon_animate_uv(vec2 uv, mat2 rotation, vec2 scroll) {
    return rotation * (uv - 0.5) + 0.5 + scroll;
}

// The matcap coordinate of view-space normal `n` seen along view-space direction `v`
// (towards the camera), as three-vrm computes it (0.495 keeps off the disc's rim).
vec2 mtoon_matcap_uv(vec3 n, vec3 v) {
    vec3 x = vec3(v.z, 0.0, -v.x);
    float len = length(x);
    x = len > 1e-6 ? x / len : vec3(1.0, 0.0, 0.0);
    vec3 y = cross(v, x);
    return vec2(dot(x, n), dot(y, n)) * 0.495 + 0.5;
}

// The rim term before lighting: matcap x factor + parametric rim (fresnel power kept above
// an epsilon, as the spec asks). The caller multiplies by the rim-multiply texture.
vec3 mtoon_rim_term(vec3 n, vec3 v, vec3 matcap, vec3 matcap_factor, vec3 rim_color, float fresnel_power, float lift) {
    float rim = pow(clamp(1.0 - dot(n, v) + lift, 0.0, 1.0), max(fresnel_power, 1e-5));
    return matcap_factor * matcap + rim * rim_color;
}

#endif
