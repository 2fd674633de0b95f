//! Rust twin of `glsl/include/mtoon_surface.glsl` (the base pass's MToon terms) and
//! `glsl/include/mtoon_lighting.glsl` (MToon lighting), following UniVRM's MToon10 shader:
//! the main light as its ForwardBase pass, every other light as its ForwardAdd pass.

use super::shade::{arriving_lights, LightingInputs};
use crate::gpu_types::OPTION_DIRECT_OVER_PI;
use glam::{Mat2, Vec2, Vec3};
use sumi_gbuffer::encoding::mtoon_rim_bound;
use sumi_gbuffer::gpu_types::MaterialParams;
use sumi_gbuffer::GBuffer;

fn v3(a: &[f32; 4]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// `saturate((t - a) / (b - a))`, the width kept above 1e-5 (toony 1 is a step).
pub fn linearstep(a: f32, b: f32, t: f32) -> f32 {
    ((t - a) / (b - a).max(1e-5)).clamp(0.0, 1.0)
}

/// The main light's shade: `lerp(-1, 1, linearstep(-1, 1, N.L))` plus the shift, through
/// the toony window, times the light's attenuation (the received shadow).
pub fn shade_main(ndotl: f32, shift: f32, toony: f32, attenuation: f32) -> f32 {
    let input = ndotl.clamp(-1.0, 1.0);
    linearstep(-1.0 + toony, 1.0 - toony, input + shift) * attenuation
}

/// An additional light's shade: N.L plus the shift, through the toony window.
pub fn shade_additional(ndotl: f32, shift: f32, toony: f32) -> f32 {
    linearstep(-1.0 + toony, 1.0 - toony, ndotl + shift)
}

/// An additional light's heuristic shadow: `attenuation * 0.5 * (min(0, N.L) + 1)`.
pub fn additional_shadow(ndotl: f32, attenuation: f32) -> f32 {
    attenuation * 0.5 * (ndotl.min(0.0) + 1.0)
}

/// sumi's ambient as a direction-dependent GI: `sky` straight up, `ground` straight down.
pub fn raw_gi(n: Vec3, sky: Vec3, ground: Vec3) -> Vec3 {
    ground.lerp(sky, (n.y * 0.5 + 0.5).clamp(0.0, 1.0))
}

/// `gi(n) = lerp(rawGi(n), (rawGi(up) + rawGi(down)) / 2, giEqualization)`.
pub fn gi(n: Vec3, sky: Vec3, ground: Vec3, equalization: f32) -> Vec3 {
    raw_gi(n, sky, ground).lerp((sky + ground) * 0.5, equalization)
}

/// The UV rotation of `angle` radians (column-major, as the MToon spec writes it).
pub fn uv_rotation(angle: f32) -> Mat2 {
    let (s, c) = angle.sin_cos();
    Mat2::from_cols(Vec2::new(c, s), Vec2::new(-s, c))
}

/// MToon UV animation at time `t` with animation-mask value `mask`: rotation about
/// (0.5, 0.5) by `rotation_speed * mask * t`, then the scroll `scroll_speed * mask * t`.
pub fn animate_uv(uv: Vec2, scroll_speed: Vec2, rotation_speed: f32, mask: f32, t: f32) -> Vec2 {
    let r = uv_rotation(rotation_speed * mask * t);
    r * (uv - Vec2::splat(0.5)) + Vec2::splat(0.5) + scroll_speed * mask * t
}

/// The matcap coordinate of view-space normal `n` seen along view-space direction `v`
/// (towards the camera), as three-vrm computes it.
pub fn matcap_uv(n: Vec3, v: Vec3) -> Vec2 {
    let x = Vec3::new(v.z, 0.0, -v.x);
    let len = x.length();
    let x = if len > 1e-6 { x / len } else { Vec3::X };
    let y = v.cross(x);
    Vec2::new(x.dot(n), y.dot(n)) * 0.495 + Vec2::splat(0.5)
}

/// The rim term before lighting: `matcapFactor * matcap + pow(saturate(1 - N.V + lift),
/// max(power, 1e-5)) * rimColor` (the caller multiplies by the rim-multiply texture).
pub fn rim_term(
    n: Vec3,
    v: Vec3,
    matcap: Vec3,
    matcap_factor: Vec3,
    rim_color: Vec3,
    fresnel_power: f32,
    lift: f32,
) -> Vec3 {
    let rim = (1.0 - n.dot(v) + lift)
        .clamp(0.0, 1.0)
        .powf(fresnel_power.max(1e-5));
    matcap_factor * matcap + rim * rim_color
}

/// Twin of `shade_mtoon`: the lit colour (without emission) of an MToon pixel at `p`, seen
/// along `v` (unit, towards the camera).
pub fn shade_mtoon(g: &GBuffer, m: &MaterialParams, p: Vec3, inputs: &LightingInputs<'_>) -> Vec3 {
    let params = inputs.params;
    let lit = g.base_color;
    let shade = g.mtoon_shade();
    let shift = m.mtoon_shift[0] + g.mtoon_shift_sample() * m.mtoon_shift[1];
    let toony = m.mtoon_shade[3];
    let mix = m.mtoon_shift[3];
    let scale = if params.counts[2] & OPTION_DIRECT_OVER_PI != 0 {
        std::f32::consts::FRAC_1_PI
    } else {
        1.0
    };
    let receives = m.rim_params[1];
    let mut total = Vec3::ZERO;
    let mut main_radiance = Vec3::ZERO;
    let mut additional_rim = Vec3::ZERO;
    for light in arriving_lights(inputs, p, g.normal, receives) {
        let radiance = light.color * light.attenuation * scale;
        let ndotl = g.normal.dot(light.l);
        if light.main {
            let s = shade_main(ndotl, shift, toony, light.visibility);
            total += shade.lerp(lit, s) * radiance;
            main_radiance = radiance;
        } else {
            let s = shade_additional(ndotl, shift, toony);
            let shadow = additional_shadow(ndotl, 1.0);
            total += shade.lerp(lit, s) * radiance * shadow;
            additional_rim += radiance * shadow;
        }
    }
    let sky = v3(&params.ambient);
    let ground = v3(&params.ambient_ground);
    total += lit * gi(g.normal, sky, ground, m.mtoon_shift[2]);
    let rim_light =
        Vec3::ONE.lerp(main_radiance + raw_gi(g.normal, sky, ground), mix) + additional_rim * mix;
    let bound = mtoon_rim_bound(v3(&m.mtoon_matcap), true, v3(&m.mtoon_rim));
    total + g.mtoon_rim(bound) * rim_light
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toony_window_and_shift() {
        assert_eq!(shade_main(0.0, 0.0, 0.9, 1.0), 0.5);
        assert_eq!(shade_main(0.2, 0.0, 0.9, 1.0), 1.0);
        assert_eq!(shade_main(-0.2, 0.0, 0.9, 1.0), 0.0);
        assert!((shade_main(0.0, 0.05, 0.9, 1.0) - 0.75).abs() < 1e-6);
        assert_eq!(shade_main(0.5, 0.0, 0.9, 0.0), 0.0, "shadowed");
        assert_eq!(shade_main(0.01, 0.0, 1.0, 1.0), 1.0, "toony 1 is a step");
        assert_eq!(shade_main(-0.01, 0.0, 1.0, 1.0), 0.0, "toony 1 is a step");
        assert_eq!(additional_shadow(-1.0, 1.0), 0.0);
        assert_eq!(additional_shadow(0.5, 1.0), 0.5);
    }

    #[test]
    fn gi_equalization_flattens_the_hemisphere() {
        let (sky, ground) = (Vec3::new(1.0, 1.0, 1.0), Vec3::new(0.2, 0.1, 0.0));
        assert_eq!(gi(Vec3::Y, sky, ground, 0.0), sky);
        assert_eq!(gi(Vec3::NEG_Y, sky, ground, 0.0), ground);
        assert_eq!(gi(Vec3::Y, sky, ground, 1.0), (sky + ground) * 0.5);
        assert_eq!(gi(Vec3::X, sky, sky, 0.3), sky, "uniform ambient");
    }

    #[test]
    fn matcap_faces_the_camera_at_the_centre() {
        let uv = matcap_uv(Vec3::Z, Vec3::Z);
        assert!((uv - Vec2::splat(0.5)).length() < 1e-6);
        let right = matcap_uv(Vec3::X, Vec3::Z);
        assert!((right - Vec2::new(0.995, 0.5)).length() < 1e-6);
        let up = matcap_uv(Vec3::Y, Vec3::Z);
        assert!((up - Vec2::new(0.5, 0.995)).length() < 1e-6);
        assert!(matcap_uv(Vec3::Y, Vec3::Y).is_finite());
    }

    #[test]
    fn uv_animation_rotates_about_the_centre_then_scrolls() {
        let quarter = std::f32::consts::FRAC_PI_2;
        let uv = animate_uv(Vec2::new(1.0, 0.5), Vec2::ZERO, quarter, 1.0, 1.0);
        assert!((uv - Vec2::new(0.5, 1.0)).length() < 1e-6, "{uv}");
        let uv = animate_uv(Vec2::new(0.2, 0.3), Vec2::new(0.5, -1.0), 0.0, 0.5, 2.0);
        assert!((uv - Vec2::new(0.7, -0.7)).length() < 1e-6, "{uv}");
        let still = animate_uv(Vec2::new(0.2, 0.3), Vec2::ONE, 3.0, 0.0, 5.0);
        assert!((still - Vec2::new(0.2, 0.3)).length() < 1e-6, "masked");
    }

    #[test]
    fn rim_term_is_fresnel_times_colour_plus_matcap() {
        let r = rim_term(
            Vec3::Z,
            Vec3::Z,
            Vec3::ONE,
            Vec3::splat(0.5),
            Vec3::ONE,
            5.0,
            0.0,
        );
        assert!((r - Vec3::splat(0.5)).length() < 1e-6);
        let grazing = rim_term(Vec3::X, Vec3::Z, Vec3::ZERO, Vec3::ZERO, Vec3::X, 2.0, 0.0);
        assert!((grazing - Vec3::X).length() < 1e-6);
    }
}
