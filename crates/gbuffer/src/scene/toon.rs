//! Toon inputs of a material (`SUMI_materials_toon` in the glTF, or a look file entry).

use super::material::TextureRef;
use glam::Vec3;

/// Which toon shading model a material uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ToonModel {
    /// Cel body: half-Lambert, shadow mask, AO, ramp.
    Body,
    /// Face: SDF face shadow, then the ramp.
    Face,
    /// Hair: Blinn-Phong with a masked highlight band.
    Hair,
    /// Eyebrow: lit as body, drawn into the custom depth and shown through hair.
    Eyebrow,
}

/// Where a ramp comes from: a row of a texture. Loading gathers all ramps into one atlas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampRef {
    /// Index into `Scene::textures`.
    pub texture: usize,
    /// Row of that texture, counted from the top, in rows of `rows` equal bands.
    pub row: u32,
    /// How many equal-height rows the texture holds (1 for a plain ramp strip).
    pub rows: u32,
}

/// The toon inputs of one material. Defaults are a two-band cel look.
#[derive(Debug, Clone, PartialEq)]
pub struct ToonMaterial {
    /// Shading model.
    pub model: ToonModel,
    /// Ramp; `None` = the built-in two-step ramp.
    pub ramp: Option<RampRef>,
    /// Shadow mask (R).
    pub shadow_mask: Option<TextureRef>,
    /// Weight of the shadow mask against the light term (SPEC 2).
    pub shadow_mask_alpha: f32,
    /// AO texture (R).
    pub ao: Option<TextureRef>,
    /// AO intensity (SPEC 3).
    pub ao_intensity: f32,
    /// Face shadow (SDF threshold) map (R), drawn for light from the character's left.
    pub face_sdf: Option<TextureRef>,
    /// Smoothing half-range of the face shadow edge.
    pub sdf_smoothing: f32,
    /// Name of the head whose front/right vectors drive the face (the only head when
    /// `None` and there is exactly one).
    pub head: Option<String>,
    /// Hair highlight mask (R).
    pub highlight_mask: Option<TextureRef>,
    /// Hair specular intensity.
    pub highlight_intensity: f32,
    /// Hair Blinn-Phong shininess.
    pub shininess: f32,
    /// Smoothstep edges that sharpen the highlight band.
    pub highlight_edges: [f32; 2],
    /// Rim colour (linear).
    pub rim_color: Vec3,
    /// Rim exponent.
    pub rim_exponent: f32,
    /// Rim threshold.
    pub rim_threshold: f32,
    /// Outline colour (linear).
    pub outline_color: Vec3,
    /// Outline width, in pixels at 1080p.
    pub outline_width: f32,
    /// Writes the silhouette / outline ID mask (and so gets an outer outline).
    pub outline: bool,
    /// Extra-lines mask texture (R) for colour lines.
    pub lines_mask: Option<TextureRef>,
    /// Writes the hair mask (hair casts the hair shadow). Defaults to true for hair.
    pub hair_mask: bool,
    /// Receives the hair shadow (faces). Defaults to true for faces.
    pub receives_hair_shadow: bool,
    /// Receives shadow-map shadows.
    pub receives_shadows: bool,
}

impl ToonMaterial {
    /// The defaults for `model`.
    pub fn new(model: ToonModel) -> Self {
        ToonMaterial {
            model,
            ramp: None,
            shadow_mask: None,
            shadow_mask_alpha: 0.0,
            ao: None,
            ao_intensity: 1.0,
            face_sdf: None,
            sdf_smoothing: 0.02,
            head: None,
            highlight_mask: None,
            highlight_intensity: 1.0,
            shininess: 32.0,
            highlight_edges: [0.4, 0.6],
            rim_color: Vec3::splat(0.3),
            rim_exponent: 4.0,
            rim_threshold: 0.5,
            outline_color: Vec3::splat(0.05),
            outline_width: 2.0,
            outline: true,
            lines_mask: None,
            hair_mask: model == ToonModel::Hair,
            receives_hair_shadow: model == ToonModel::Face,
            receives_shadows: model != ToonModel::Face,
        }
    }
}
