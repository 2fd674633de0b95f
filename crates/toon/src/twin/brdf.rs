//! Rust twins of `glsl/include/toon_brdf.glsl`, function by function.

use glam::{Vec2, Vec3};
use std::f32::consts::PI;

fn mix(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

/// GLSL `smoothstep`.
pub fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// SPEC 2 step 1: `dot(N, L) * 0.5 + 0.5`.
pub fn half_lambert(n: Vec3, l: Vec3) -> f32 {
    n.dot(l) * 0.5 + 0.5
}

/// SPEC 2 + 3: the cel shading value fed to the ramp (`ao` already `lerp(1, ao, intensity)`).
pub fn body_shade(hl: f32, ao: f32, shadow_mask: f32, mask_alpha: f32, visibility: f32) -> f32 {
    mix(hl * ao * visibility, shadow_mask, mask_alpha)
}

/// SPEC 4: the light's position in the face map's sweep (1 front, 0.5 side, 0 behind) and
/// whether to read the mirrored sample (light from the head's -right side).
pub fn face_light(front: Vec3, right: Vec3, l: Vec3) -> (f32, bool) {
    let f = front.dot(l);
    let r = right.dot(l);
    let sweep = if f == 0.0 && r == 0.0 {
        0.5
    } else {
        1.0 - r.abs().atan2(f) / PI
    };
    (sweep, r < 0.0)
}

/// How lit a face texel with map value `map_value` is at `sweep` (lit when value <= sweep).
pub fn face_lit_amount(map_value: f32, sweep: f32, smooth_range: f32) -> f32 {
    if smooth_range <= 0.0 {
        return if map_value <= sweep { 1.0 } else { 0.0 };
    }
    let t = ((sweep - (map_value - smooth_range)) / (2.0 * smooth_range)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Inputs of [`face_shade`] besides the light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceInputs {
    /// Face map at u.
    pub sdf: f32,
    /// Face map at 1 - u.
    pub sdf_mirrored: f32,
    /// Head front (world).
    pub front: Vec3,
    /// Head right (world).
    pub right: Vec3,
    /// Smoothing half-range.
    pub smoothing: f32,
    /// Shadow-mask sample.
    pub shadow_mask: f32,
    /// Shadow-mask alpha.
    pub mask_alpha: f32,
}

/// SPEC 4: the face shading value fed to the ramp.
pub fn face_shade(f: &FaceInputs, l: Vec3, visibility: f32) -> f32 {
    let (sweep, mirrored) = face_light(f.front, f.right, l);
    let map_value = if mirrored { f.sdf_mirrored } else { f.sdf };
    let sdf_range = f.shadow_mask * face_lit_amount(map_value, sweep, f.smoothing) * visibility;
    mix(sdf_range, f.shadow_mask, f.mask_alpha)
}

/// Inputs of [`hair_light`] besides the geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HairInputs {
    /// Highlight mask sample.
    pub mask: f32,
    /// Specular intensity.
    pub intensity: f32,
    /// Blinn-Phong shininess.
    pub shininess: f32,
    /// Smoothstep band edges.
    pub edges: Vec2,
}

/// SPEC 5: Blinn-Phong hair with a masked, smoothstep-sharpened highlight band.
pub fn hair_light(base: Vec3, n: Vec3, l: Vec3, v: Vec3, h: &HairInputs, visibility: f32) -> Vec3 {
    let n_dot_l = n.dot(l).max(0.0) * visibility;
    let diffuse = base * n_dot_l;
    let half = (l + v).normalize();
    let n_dot_h = n.dot(half).max(0.0);
    let masked = h.intensity * n_dot_h.powf(h.shininess) * h.mask;
    let band = smoothstep(h.edges.x, h.edges.y, masked) * visibility;
    diffuse + Vec3::splat(band)
}

/// SPEC 6: Fresnel rim with exponent and threshold.
pub fn rim_light(n: Vec3, v: Vec3, color: Vec3, exponent: f32, threshold: f32) -> Vec3 {
    let mut rim = (1.0 - n.dot(v).clamp(0.0, 1.0)).powf(exponent);
    if rim < threshold {
        rim = 0.0;
    }
    color * rim
}

/// Default lit: GGX, height-correlated Smith, Schlick, Lambert; returns BRDF * N.L * PI.
pub fn default_lit(base: Vec3, metallic: f32, roughness: f32, n: Vec3, v: Vec3, l: Vec3) -> Vec3 {
    let a = (roughness * roughness).max(1e-3);
    let a2 = a * a;
    let n_dot_l = n.dot(l).clamp(0.0, 1.0);
    let n_dot_v = n.dot(v).abs().clamp(1e-4, 1.0);
    let h = (l + v).normalize();
    let n_dot_h = n.dot(h).clamp(0.0, 1.0);
    let v_dot_h = v.dot(h).clamp(0.0, 1.0);
    let d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    let distribution = a2 / (PI * d * d);
    let vis = 0.5
        / (n_dot_l * (n_dot_v * n_dot_v * (1.0 - a2) + a2).sqrt()
            + n_dot_v * (n_dot_l * n_dot_l * (1.0 - a2) + a2).sqrt());
    let f0 = Vec3::splat(0.04).lerp(base, metallic);
    let fresnel = f0 + (Vec3::ONE - f0) * (1.0 - v_dot_h).powf(5.0);
    let diffuse = (Vec3::ONE - fresnel) * (1.0 - metallic) * base / PI;
    (diffuse + distribution * vis * fresnel) * n_dot_l * PI
}
