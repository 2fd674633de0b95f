//! glTF metallic-roughness materials.

use super::mtoon::MToonMaterial;
use super::outline_style::OutlineOverride;
use super::toon::ToonMaterial;
use glam::{Mat3, Vec2, Vec3, Vec4};

/// How a material's alpha is used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AlphaMode {
    /// Alpha ignored.
    #[default]
    Opaque,
    /// Alpha tested against the cutoff.
    Mask,
    /// Alpha blended: drawn by the forward transparent pass after the deferred lighting,
    /// not into the G-buffer (see docs/forward.md).
    Blend,
}

/// `KHR_texture_transform`: applied to UVs as offset + rotation + scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextureTransform {
    /// UV offset.
    pub offset: Vec2,
    /// Rotation in radians (counter-clockwise in UV space).
    pub rotation: f32,
    /// UV scale.
    pub scale: Vec2,
}

impl Default for TextureTransform {
    fn default() -> Self {
        TextureTransform {
            offset: Vec2::ZERO,
            rotation: 0.0,
            scale: Vec2::ONE,
        }
    }
}

impl TextureTransform {
    /// The transform as the 3x3 matrix of the extension's definition
    /// (translation * rotation * scale), applied to `(u, v, 1)`.
    pub fn matrix(&self) -> Mat3 {
        let (s, c) = self.rotation.sin_cos();
        let translation = Mat3::from_cols(
            Vec3::X,
            Vec3::Y,
            Vec3::new(self.offset.x, self.offset.y, 1.0),
        );
        let rotation = Mat3::from_cols(Vec3::new(c, -s, 0.0), Vec3::new(s, c, 0.0), Vec3::Z);
        let scale = Mat3::from_diagonal(Vec3::new(self.scale.x, self.scale.y, 1.0));
        translation * rotation * scale
    }
}

/// A material slot's texture: which texture, which UV set, which transform.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TextureRef {
    /// Index into `Scene::textures`.
    pub texture: usize,
    /// UV set (0 or 1).
    pub tex_coord: u32,
    /// `KHR_texture_transform` (identity when absent).
    pub transform: TextureTransform,
}

/// A material: glTF PBR metallic-roughness plus the optional toon inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Name from the file ("material N" when unnamed).
    pub name: String,
    /// Linear base colour factor (RGBA).
    pub base_color_factor: Vec4,
    /// Base colour texture (sRGB).
    pub base_color_texture: Option<TextureRef>,
    /// Metallic factor.
    pub metallic_factor: f32,
    /// Roughness factor.
    pub roughness_factor: f32,
    /// Metallic (B) and roughness (G) texture (linear).
    pub metallic_roughness_texture: Option<TextureRef>,
    /// Tangent-space normal map (linear).
    pub normal_texture: Option<TextureRef>,
    /// Normal map XY scale.
    pub normal_scale: f32,
    /// Occlusion texture (R, linear).
    pub occlusion_texture: Option<TextureRef>,
    /// Occlusion strength.
    pub occlusion_strength: f32,
    /// Linear emissive factor (times `KHR_materials_emissive_strength`).
    pub emissive_factor: Vec3,
    /// Emissive texture (sRGB).
    pub emissive_texture: Option<TextureRef>,
    /// Alpha mode.
    pub alpha_mode: AlphaMode,
    /// Alpha cutoff for MASK (and for BLEND materials in the shadow map, which is alpha-tested).
    pub alpha_cutoff: f32,
    /// Both faces drawn, back faces with flipped normals.
    pub double_sided: bool,
    /// `KHR_materials_unlit`.
    pub unlit: bool,
    /// Toon inputs from `SUMI_materials_toon` or the look file; `None` = default lit
    /// (or unlit).
    pub toon: Option<ToonMaterial>,
    /// MToon 1.0 inputs (`VRMC_materials_mtoon`, or VRM 0.x MToon migrated); used when
    /// `toon` is `None` (a look file's toon setup takes precedence).
    pub mtoon: Option<MToonMaterial>,
    /// The look file's outline choice (`[[outlines]]`); `None` = the model's data decides
    /// ([`Material::outline_style`]).
    pub outline_override: Option<OutlineOverride>,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            name: "default".into(),
            base_color_factor: Vec4::ONE,
            base_color_texture: None,
            metallic_factor: 1.0,
            roughness_factor: 1.0,
            metallic_roughness_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            emissive_factor: Vec3::ZERO,
            emissive_texture: None,
            alpha_mode: AlphaMode::Opaque,
            alpha_cutoff: 0.5,
            double_sided: false,
            unlit: false,
            toon: None,
            mtoon: None,
            outline_override: None,
        }
    }
}
