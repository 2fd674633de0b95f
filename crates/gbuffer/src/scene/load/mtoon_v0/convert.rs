//! The VRM 0.x MToon → MToon 1.0 formulas, as UniVRM's `MToon10Migrator` and
//! `MigrationMToonMaterial` apply them (see `docs/mtoon-import.md`).

use crate::scene::{OutlineWidthMode, TextureTransform};
use glam::{Vec2, Vec3, Vec4};

/// The sRGB transfer function's inverse (what Unity's `Color.linear` computes).
pub(crate) fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// An sRGB colour with linear alpha (0.x `_Color`) to linear RGBA.
pub(crate) fn srgb_rgba(c: [f32; 4]) -> Vec4 {
    Vec4::new(
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
        c[3],
    )
}

/// An sRGB colour's RGB to linear RGB.
pub(crate) fn srgb_rgb(c: [f32; 4]) -> Vec3 {
    srgb_rgba(c).truncate()
}

/// The 0.x lit/shade boundary as a range of N·L: (min, max) = (shift, lerp(1, shift, toony)).
fn shading_range(toony0: f32, shift0: f32) -> (f32, f32) {
    (shift0, 1.0 + (shift0 - 1.0) * toony0)
}

/// `shadingToonyFactor` from 0.x `_ShadeToony`, `_ShadeShift`: the range's margin,
/// clamp((2 − (max − min)) / 2, 0, 1).
pub(crate) fn shading_toony(toony0: f32, shift0: f32) -> f32 {
    let (min, max) = shading_range(toony0, shift0);
    ((2.0 - (max - min)) * 0.5).clamp(0.0, 1.0)
}

/// `shadingShiftFactor` from 0.x `_ShadeToony`, `_ShadeShift`: the range's centre negated,
/// clamp(−(max + min) / 2, −1, 1).
pub(crate) fn shading_shift(toony0: f32, shift0: f32) -> f32 {
    let (min, max) = shading_range(toony0, shift0);
    (-(max + min) * 0.5).clamp(-1.0, 1.0)
}

/// `giEqualizationFactor` from 0.x `_IndirectLightIntensity`: clamp(1 − x, 0, 1).
pub(crate) fn gi_equalization(indirect0: f32) -> f32 {
    (1.0 - indirect0).clamp(0.0, 1.0)
}

/// `outlineWidthFactor` from 0.x `_OutlineWidth`: world mode centimetres → metres; screen
/// mode percent of half the screen height → fraction of the screen height.
pub(crate) fn outline_width(mode: OutlineWidthMode, width0: f32) -> f32 {
    match mode {
        OutlineWidthMode::None => 0.0,
        OutlineWidthMode::WorldCoordinates => width0 * 0.01,
        OutlineWidthMode::ScreenCoordinates => width0 * 0.01 * 0.5,
    }
}

/// `uvAnimationRotationSpeedFactor` (radians per second) from 0.x `_UvAnimRotation`
/// (turns per second: the 0.x shader multiplies it by 2π).
pub(crate) fn uv_rotation_speed(turns0: f32) -> f32 {
    turns0 * std::f32::consts::TAU
}

/// `KHR_texture_transform` from a 0.x `_MainTex` scale/offset, written
/// `[offset.x, offset.y, scale.x, scale.y]` in Unity's bottom-up UV space: the offset's V
/// becomes 1 − offset.y − scale.y in glTF's top-down space.
pub(crate) fn main_tex_transform(st: [f32; 4]) -> TextureTransform {
    let [ox, oy, sx, sy] = st;
    TextureTransform {
        offset: Vec2::new(ox, 1.0 - oy - sy),
        rotation: 0.0,
        scale: Vec2::new(sx, sy),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-6
    }

    #[test]
    fn default_toony_and_shift() {
        // MToon 0.x defaults: _ShadeToony 0.9, _ShadeShift 0.
        assert!(close(shading_toony(0.9, 0.0), 0.95));
        assert!(close(shading_shift(0.9, 0.0), -0.05));
    }

    #[test]
    fn lambert_toony_and_shift() {
        // Toony 0, shift 0 is a Lambert ramp over N·L in 0..1.
        assert!(close(shading_toony(0.0, 0.0), 0.5));
        assert!(close(shading_shift(0.0, 0.0), -0.5));
    }

    #[test]
    fn hard_edge_and_clamps() {
        // Toony 1: a hard edge at N·L = shift; toony' 1, shift' = −shift.
        assert!(close(shading_toony(1.0, 0.3), 1.0));
        assert!(close(shading_shift(1.0, 0.3), -0.3));
        // Out-of-range inputs are clamped like UniVRM's Mathf.Clamp.
        assert!(close(shading_toony(0.0, -3.0), 0.0));
        assert!(close(shading_shift(1.0, -3.0), 1.0));
    }

    #[test]
    fn equals_three_vrm_form() {
        // three-vrm writes toony' = lerp(toony, 1, 0.5 + 0.5 shift) and
        // shift' = −shift − (1 − toony'); the same inside the clamps.
        for toony in [0.0f32, 0.25, 0.5, 0.8, 1.0] {
            for shift in [-1.0f32, -0.45, 0.0, 0.3, 1.0] {
                let t = toony + (1.0 - toony) * (0.5 + 0.5 * shift);
                let s = -shift - (1.0 - t);
                assert!(close(shading_toony(toony, shift), t.clamp(0.0, 1.0)));
                assert!(close(shading_shift(toony, shift), s.clamp(-1.0, 1.0)));
            }
        }
    }

    #[test]
    fn gi_and_units() {
        assert!(close(gi_equalization(0.1), 0.9));
        assert!(close(gi_equalization(1.5), 0.0));
        assert!(close(
            outline_width(OutlineWidthMode::WorldCoordinates, 0.5),
            0.005
        ));
        assert!(close(
            outline_width(OutlineWidthMode::ScreenCoordinates, 0.5),
            0.0025
        ));
        assert!(close(outline_width(OutlineWidthMode::None, 0.5), 0.0));
        assert!(close(uv_rotation_speed(0.5), std::f32::consts::PI));
    }

    #[test]
    fn srgb() {
        assert!(close(srgb_to_linear(0.0), 0.0));
        assert!(close(srgb_to_linear(1.0), 1.0));
        assert!((srgb_to_linear(0.5) - 0.214_041).abs() < 1e-5);
        assert!(close(srgb_to_linear(0.04), 0.04 / 12.92));
        // Alpha stays linear.
        assert_eq!(srgb_rgba([1.0, 1.0, 1.0, 0.5]).w, 0.5);
    }

    #[test]
    fn texture_transform_flips_v() {
        let t = main_tex_transform([0.0, 0.0, 1.0, 1.0]);
        assert_eq!(t, TextureTransform::default());
        let t = main_tex_transform([0.25, 0.1, 2.0, 0.5]);
        assert_eq!(t.scale, Vec2::new(2.0, 0.5));
        assert!(close(t.offset.x, 0.25) && close(t.offset.y, 0.4));
    }
}
