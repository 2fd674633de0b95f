//! How a shader uses a baked face map: the Rust reference of the lookup.

use glam::Vec3;

/// Where the light stands in the face map's sweep, and from which side it comes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceLight {
    /// The sweep position in `0..=1`: 1 with the light straight in front of the face, 0.5 at
    /// the side, 0 straight behind. A texel with map value `v` is lit when `v <= sweep`.
    pub sweep: f32,
    /// `true` when the light comes from the head's `-right` side: the map (painted for light
    /// from the `+right` side) is then sampled mirrored, at `(1 - u, v)`.
    pub mirror_u: bool,
}

/// The suggested mapping from the light direction to the sweep, for masks painted at equal
/// steps of the light's horizontal angle from the side of the head's `+right` vector
/// (mask `i` of `N` with the light at `180° * (1 - i / (N - 1))` from the front, so the last
/// mask is lit from straight in front).
///
/// `front` and `right` are the head's unit front and right vectors, `to_light` the unit
/// direction towards the light. Only the light's projection on the plane of `front` and
/// `right` counts; `sweep = 1 - angle / 180°` where `angle` is the projected light's angle
/// from `front`, and a light straight above or below (no projection) counts as from the side
/// (`sweep = 0.5`). For masks painted at equal steps of `dot(front, L)` instead, use
/// `dot(front, L) * 0.5 + 0.5`: the baked map itself does not depend on the choice.
pub fn face_light(front: Vec3, right: Vec3, to_light: Vec3) -> FaceLight {
    let f = front.dot(to_light);
    let r = right.dot(to_light);
    let sweep = if f == 0.0 && r == 0.0 {
        0.5
    } else {
        1.0 - r.abs().atan2(f) / std::f32::consts::PI
    };
    FaceLight {
        sweep,
        mirror_u: r < 0.0,
    }
}

/// How lit a texel with map value `map_value` is when the light is at `sweep`: a step
/// (`map_value <= sweep` is lit) when `smooth_range` is 0, else
/// `smoothstep(map_value - smooth_range, map_value + smooth_range, sweep)`, 0.5 on the edge.
pub fn face_lit_amount(map_value: f32, sweep: f32, smooth_range: f32) -> f32 {
    if smooth_range <= 0.0 {
        return if map_value <= sweep { 1.0 } else { 0.0 };
    }
    let t = ((sweep - (map_value - smooth_range)) / (2.0 * smooth_range)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}
