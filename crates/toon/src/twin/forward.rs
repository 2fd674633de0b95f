//! Twins of the forward passes (`glsl/toon/forward.frag`, `glsl/toon/outline.vert`): the
//! premultiplied over operator of transparent surfaces, the hull outline's extrusion and
//! its colour.

use glam::{Mat4, Vec2, Vec3, Vec4};

/// The over operator on premultiplied colour, as the blend unit applies it:
/// `src + dst * (1 - src.a)` for colour and alpha. `src` is a forward fragment's output,
/// `vec4(colour * alpha, alpha)`.
pub fn over(src: Vec4, dst: Vec4) -> Vec4 {
    src + dst * (1.0 - src.w)
}

/// A forward fragment's output for lit colour `rgb` and alpha `alpha` (clamped to 0..1).
pub fn premultiplied(rgb: Vec3, alpha: f32) -> Vec4 {
    let a = alpha.clamp(0.0, 1.0);
    (rgb * a).extend(a)
}

/// Depth added to the outline in NDC units (`OUTLINE_DEPTH_BIAS`).
pub const OUTLINE_DEPTH_BIAS: f32 = 1e-6;

/// How a hull outline's width is measured on the GPU (`MaterialParams::hull.x`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HullMode {
    /// Metres along the unit world normal.
    World,
    /// A fraction of the image height.
    Screen,
}

/// The camera a hull vertex is projected by.
#[derive(Debug, Clone, Copy)]
pub struct HullCamera {
    /// World to view.
    pub view: Mat4,
    /// View to clip.
    pub proj: Mat4,
    /// Image width and height in pixels.
    pub size: Vec2,
}

/// The clip position of an outline vertex at world position `p` with world normal `n`
/// (any length), for a hull of `width` (already scaled by the width texture).
pub fn hull_clip_position(p: Vec3, n: Vec3, mode: HullMode, width: f32, cam: &HullCamera) -> Vec4 {
    let n = n.normalize_or_zero();
    let view_proj = cam.proj * cam.view;
    let mut clip = match mode {
        HullMode::World => view_proj * (p + n * width).extend(1.0),
        HullMode::Screen => {
            let mut clip = view_proj * p.extend(1.0);
            let nv = (glam::Mat3::from_mat4(cam.view) * n).normalize_or_zero();
            let nc = (glam::Mat3::from_mat4(cam.proj) * nv).truncate();
            let len = nc.length();
            let dir = if len > 1e-12 { nc / len } else { Vec2::ZERO };
            let focal = cam.proj.y_axis.y.abs();
            let mut offset = dir * 2.0 * width * clip.w.min(focal);
            offset.x *= cam.size.y / cam.size.x;
            offset *= (1.0 - nv.z * nv.z).clamp(0.0, 1.0);
            clip.x += offset.x;
            clip.y += offset.y;
            clip
        }
    };
    clip.z += OUTLINE_DEPTH_BIAS * clip.w;
    clip
}

/// The outline's colour: `outlineColor × lerp(1, lit, outlineLightingMix)`, where `lit` is
/// the surface's colour lit by the main light alone (GI, rim and emission included).
pub fn outline_color(color: Vec3, lit: Vec3, lighting_mix: f32) -> Vec3 {
    color * Vec3::ONE.lerp(lit, lighting_mix)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn over_of_opaque_source_is_the_source_and_of_clear_source_the_destination() {
        let dst = Vec4::new(0.2, 0.4, 0.6, 1.0);
        let src = premultiplied(Vec3::new(1.0, 0.5, 0.0), 1.0);
        assert_eq!(over(src, dst), src);
        assert_eq!(over(premultiplied(Vec3::ONE, 0.0), dst), dst);
        let half = over(premultiplied(Vec3::new(1.0, 0.0, 0.0), 0.5), Vec4::ZERO);
        assert_eq!(half, Vec4::new(0.5, 0.0, 0.0, 0.5));
    }

    #[test]
    fn screen_hull_offset_is_the_width_times_the_image_height_at_any_size() {
        for (w, h) in [(960.0, 540.0), (1920.0, 1080.0), (3840.0, 2160.0)] {
            let v = sumi_gbuffer::camera::View::look_at(
                Vec3::new(0.0, 0.0, 3.0),
                Vec3::ZERO,
                40f32.to_radians(),
                w as u32,
                h as u32,
            );
            let cam = HullCamera {
                view: v.view,
                proj: v.proj,
                size: Vec2::new(w, h),
            };
            let width = 0.01;
            for n in [Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)] {
                let p = Vec3::new(0.3, -0.2, 0.0);
                let a = hull_clip_position(p, n, HullMode::Screen, 0.0, &cam);
                let b = hull_clip_position(p, n, HullMode::Screen, width, &cam);
                let px = |c: Vec4| Vec2::new(c.x / c.w * w / 2.0, c.y / c.w * h / 2.0);
                let moved = (px(b) - px(a)).length();
                assert!(
                    (moved - width * h).abs() < 1e-3 * h,
                    "{moved} vs {}",
                    width * h
                );
            }
        }
    }

    #[test]
    fn outline_colour_mixes_towards_the_lit_colour() {
        let c = Vec3::new(1.0, 0.5, 0.0);
        let lit = Vec3::new(0.5, 0.5, 0.5);
        assert_eq!(outline_color(c, lit, 0.0), c);
        assert_eq!(outline_color(c, lit, 1.0), c * lit);
    }
}
