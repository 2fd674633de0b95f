//! Rust twins of `glsl/include/toon_lights.glsl`.

use crate::gpu_types::{LightData, LightingParams, OPTION_SHADOWS};
use glam::{Mat4, Vec3, Vec4};

/// Direction towards the light and attenuation at `p` (`KHR_lights_punctual` falloff).
pub fn light_direction_attenuation(light: &LightData, p: Vec3) -> (Vec3, f32) {
    let kind = light.position_kind[3];
    let dir = Vec3::from_slice(&light.direction_range[..3]);
    if kind == 0.0 {
        return (-dir, 1.0);
    }
    let d = Vec3::from_slice(&light.position_kind[..3]) - p;
    let dist2 = d.dot(d).max(1e-8);
    let dist = dist2.sqrt();
    let l = d / dist;
    let mut att = 1.0 / dist2;
    let range = light.direction_range[3];
    if range > 0.0 {
        let x = dist / range;
        let window = (1.0 - x * x * x * x).clamp(0.0, 1.0);
        att *= window * window;
    }
    if kind == 2.0 {
        let cd = dir.dot(-l);
        let t = ((cd - light.cone[0]) / (light.cone[1] - light.cone[0]).max(1e-4)).clamp(0.0, 1.0);
        att *= t * t;
    }
    (l, att)
}

/// A shadow map read back to the host: `D32_SFLOAT` depths, row-major.
#[derive(Debug, Clone, Copy)]
pub struct ShadowMapView<'a> {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Depths.
    pub depths: &'a [f32],
}

/// Twin of `shadow_visibility`: crisp received shadow from a 3x3 depth comparison.
pub fn shadow_visibility(
    map: Option<&ShadowMapView<'_>>,
    params: &LightingParams,
    p: Vec3,
    n: Vec3,
) -> f32 {
    let Some(map) = map.filter(|_| params.counts[2] & OPTION_SHADOWS != 0) else {
        return 1.0;
    };
    let m = Mat4::from_cols_array_2d(&params.shadow_view_proj);
    let c: Vec4 = m * (p + n * params.shadow[2]).extend(1.0);
    let s = c.truncate() / c.w;
    let (u, v) = (s.x * 0.5 + 0.5, s.y * 0.5 + 0.5);
    if !(0.0..=1.0).contains(&u) || !(0.0..=1.0).contains(&v) || s.z > 1.0 {
        return 1.0;
    }
    let (w, h) = (map.width as i32, map.height as i32);
    let cx = (u * w as f32) as i32;
    let cy = (v * h as f32) as i32;
    let mut lit = 0.0;
    for dy in -1..=1 {
        for dx in -1..=1 {
            let qx = (cx + dx).clamp(0, w - 1);
            let qy = (cy + dy).clamp(0, h - 1);
            let d = map.depths[(qy * w + qx) as usize];
            if s.z - params.shadow[1] <= d {
                lit += 1.0;
            }
        }
    }
    let pcf = lit / 9.0;
    let edge = params.shadow[0];
    if edge > 0.0 {
        super::brdf::smoothstep(0.5 - edge, 0.5 + edge, pcf)
    } else if pcf >= 0.5 {
        1.0
    } else {
        0.0
    }
}
