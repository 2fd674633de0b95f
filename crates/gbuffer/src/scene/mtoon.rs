//! MToon 1.0 inputs of a material (`VRMC_materials_mtoon`, or VRM 0.x MToon migrated to
//! 1.0 on load). Every value is in MToon 1.0 units: linear colours, outline widths in
//! metres or in fractions of the screen height, UV-animation speeds in UV units and radians
//! per second. The base colour, normal map, emissive and alpha come from the glTF material.

use super::material::TextureRef;
use glam::{Vec2, Vec3};

/// How a hull outline's width is measured (`outlineWidthMode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OutlineWidthMode {
    /// No outline.
    #[default]
    None,
    /// `outlineWidthFactor` is a distance in metres along the normal.
    WorldCoordinates,
    /// `outlineWidthFactor` is a fraction of the screen height.
    ScreenCoordinates,
}

/// Where a material's MToon parameters came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MToonSource {
    /// `VRMC_materials_mtoon` 1.0 on the material.
    #[default]
    Vrm1,
    /// A VRM 0.x `materialProperties` entry (shader `VRM/MToon`), migrated to 1.0.
    Vrm0Migrated,
}

/// The MToon 1.0 parameters of one material. Defaults are the extension's defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct MToonMaterial {
    /// Where the values came from.
    pub source: MToonSource,
    /// `transparentWithZWrite` (BLEND materials write depth).
    pub transparent_with_z_write: bool,
    /// `renderQueueOffsetNumber` (only meaningful for BLEND; checked against the spec's range).
    pub render_queue_offset: i32,
    /// `shadeColorFactor` (linear).
    pub shade_color: Vec3,
    /// `shadeMultiplyTexture` (sRGB).
    pub shade_multiply_texture: Option<TextureRef>,
    /// `shadingShiftFactor`.
    pub shading_shift: f32,
    /// `shadingShiftTexture` (R, linear).
    pub shading_shift_texture: Option<TextureRef>,
    /// `shadingShiftTexture.scale`.
    pub shading_shift_texture_scale: f32,
    /// `shadingToonyFactor`.
    pub shading_toony: f32,
    /// `giEqualizationFactor`.
    pub gi_equalization: f32,
    /// `matcapFactor` (linear).
    pub matcap_factor: Vec3,
    /// `matcapTexture` (sRGB), sampled at view-space normal UVs.
    pub matcap_texture: Option<TextureRef>,
    /// `parametricRimColorFactor` (linear).
    pub rim_color: Vec3,
    /// `parametricRimFresnelPowerFactor`.
    pub rim_fresnel_power: f32,
    /// `parametricRimLiftFactor`.
    pub rim_lift: f32,
    /// `rimMultiplyTexture` (sRGB).
    pub rim_multiply_texture: Option<TextureRef>,
    /// `rimLightingMixFactor`.
    pub rim_lighting_mix: f32,
    /// `outlineWidthMode`.
    pub outline_width_mode: OutlineWidthMode,
    /// `outlineWidthFactor` (metres or screen-height fraction, by mode).
    pub outline_width: f32,
    /// `outlineWidthMultiplyTexture` (G, linear).
    pub outline_width_texture: Option<TextureRef>,
    /// `outlineColorFactor` (linear).
    pub outline_color: Vec3,
    /// `outlineLightingMixFactor`.
    pub outline_lighting_mix: f32,
    /// `uvAnimationMaskTexture` (B, linear).
    pub uv_animation_mask_texture: Option<TextureRef>,
    /// `uvAnimationScrollXSpeedFactor`, `uvAnimationScrollYSpeedFactor` (UV units per second).
    pub uv_scroll_speed: Vec2,
    /// `uvAnimationRotationSpeedFactor` (radians per second).
    pub uv_rotation_speed: f32,
}

impl Default for MToonMaterial {
    fn default() -> Self {
        MToonMaterial {
            source: MToonSource::Vrm1,
            transparent_with_z_write: false,
            render_queue_offset: 0,
            shade_color: Vec3::ZERO,
            shade_multiply_texture: None,
            shading_shift: 0.0,
            shading_shift_texture: None,
            shading_shift_texture_scale: 1.0,
            shading_toony: 0.9,
            gi_equalization: 0.9,
            matcap_factor: Vec3::ONE,
            matcap_texture: None,
            rim_color: Vec3::ZERO,
            rim_fresnel_power: 5.0,
            rim_lift: 0.0,
            rim_multiply_texture: None,
            rim_lighting_mix: 1.0,
            outline_width_mode: OutlineWidthMode::None,
            outline_width: 0.0,
            outline_width_texture: None,
            outline_color: Vec3::ZERO,
            outline_lighting_mix: 1.0,
            uv_animation_mask_texture: None,
            uv_scroll_speed: Vec2::ZERO,
            uv_rotation_speed: 0.0,
        }
    }
}

impl MToonMaterial {
    /// Whether any UV animation speed is non-zero.
    pub fn has_uv_animation(&self) -> bool {
        self.uv_scroll_speed != Vec2::ZERO || self.uv_rotation_speed != 0.0
    }
}
