//! Twins of the hair-shadow pass (`glsl/post/hair_shadow.frag`) and of the covered-eyebrow
//! test and colour (`glsl/post/edges.frag`, `glsl/post/lines.frag`).

use super::{linear_depth, pixels_per_unit, world_position, FrameInputs};
use crate::gpu_types::HairShadowConstants;
use crate::settings::EyebrowParams;
use glam::{Mat4, Vec2, Vec3};
use sumi_gbuffer::encoding::{ShadingModel, FLAG_RECEIVES_HAIR_SHADOW};

const D: f32 = std::f32::consts::FRAC_1_SQRT_2;

/// The hair-shadow taps in the unit disc (as `SHADOW_TAPS`).
pub const SHADOW_TAPS: [[f32; 2]; 8] = [
    [0.5, 0.0],
    [0.0, 0.5],
    [-0.5, 0.0],
    [0.0, -0.5],
    [D, D],
    [-D, D],
    [-D, -D],
    [D, -D],
];

/// The fraction (0..1) of the hair-shadow taps that find casting hair for pixel (x, y),
/// or `None` where the pixel does not receive the hair shadow.
pub fn hair_shadow_amount(f: &FrameInputs, c: &HairShadowConstants, x: i32, y: i32) -> Option<f32> {
    let i = f.index(x, y);
    let d = f.depth[i];
    if d >= 1.0 {
        return None;
    }
    let g = &f.gbuffer[i];
    if g.flags & FLAG_RECEIVES_HAIR_SHADOW == 0
        || g.hair_mask >= 0.5
        || g.shading_model == ShadingModel::ToonHair as u8
    {
        return None;
    }
    let hair_depth = f.hair_depth?;
    let world = world_position(f.frame, x, y, d);
    let z = linear_depth(f.frame, d);
    let view_proj = Mat4::from_cols_array_2d(&f.frame.view_proj);
    let here = view_proj * world.extend(1.0);
    let light = Vec3::new(c.light[0], c.light[1], c.light[2]);
    let there = view_proj * (world + light * c.light[3]).extend(1.0);
    if there.w <= 0.0 {
        return Some(0.0);
    }
    let viewport = Vec2::new(f.frame.viewport[0], f.frame.viewport[1]);
    let centre = (Vec2::new(there.x, there.y) / there.w * 0.5 + 0.5) * viewport;
    let radius = (c.shadow[3] * pixels_per_unit(f.frame, here.w)).max(0.5);
    let mut hits = 0.0;
    for tap in SHADOW_TAPS {
        let q = centre + Vec2::from(tap) * radius;
        let (qx, qy) = (q.x.floor() as i32, q.y.floor() as i32);
        if !f.inside(qx, qy) {
            continue;
        }
        let dh = hair_depth[f.index(qx, qy)];
        if dh < 1.0 && linear_depth(f.frame, dh) <= z + c.misc[0] {
            hits += 1.0;
        }
    }
    Some(hits / 8.0)
}

/// The hair-shadowed colour of pixel (x, y) (as `hair_shadow()`).
pub fn hair_shadow(f: &FrameInputs, c: &HairShadowConstants, x: i32, y: i32, color: Vec3) -> Vec3 {
    match hair_shadow_amount(f, c, x, y) {
        Some(amount) => {
            let shadow = Vec3::new(c.shadow[0], c.shadow[1], c.shadow[2]);
            color * Vec3::ONE.lerp(shadow, amount)
        }
        None => color,
    }
}

/// Whether pixel (x, y) is an eyebrow covered by something nearer by at least the
/// `threshold` (as the edge pass decides it).
pub fn eyebrow_covered(f: &FrameInputs, threshold: f32, x: i32, y: i32) -> bool {
    let i = f.index(x, y);
    let Some(dc) = f.custom_depth.map(|cd| cd[i]) else {
        return false;
    };
    if dc >= 1.0 || f.depth[i] >= 1.0 {
        return false;
    }
    let difference = (linear_depth(f.frame, dc) - linear_depth(f.frame, f.depth[i])).abs();
    difference >= threshold
}

/// The colour of pixel (x, y) after the covered-eyebrow colour (before any line).
pub fn eyebrow(f: &FrameInputs, params: &EyebrowParams, x: i32, y: i32, color: Vec3) -> Vec3 {
    if params.enabled && eyebrow_covered(f, params.threshold, x, y) {
        color.lerp(params.color, params.opacity.clamp(0.0, 1.0))
    } else {
        color
    }
}
