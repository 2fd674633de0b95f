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

/// One numeric toon field as files spell it and the range it must lie in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToonNumber {
    /// The look-file key (snake_case); `SUMI_materials_toon` spells it in camelCase.
    pub key: &'static str,
    /// The value (one component of a colour or pair).
    pub value: f32,
    /// Smallest allowed value.
    pub min: f32,
    /// Largest allowed value.
    pub max: f32,
}

impl ToonNumber {
    /// The key in `SUMI_materials_toon`'s camelCase spelling (`rim_color[1]` -> `rimColor[1]`).
    pub fn camel_key(&self) -> String {
        let mut out = String::with_capacity(self.key.len());
        let mut upper = false;
        for c in self.key.chars() {
            if c == '_' {
                upper = true;
            } else if upper {
                out.extend(c.to_uppercase());
                upper = false;
            } else {
                out.push(c);
            }
        }
        out
    }

    /// The problem with this value, if it is not finite or not in range.
    pub fn problem(&self, key: &str) -> Option<String> {
        if self.value.is_finite() && self.value >= self.min && self.value <= self.max {
            return None;
        }
        Some(format!(
            "{key} is {}, must be a finite number in {}..={}",
            self.value, self.min, self.max
        ))
    }
}

impl ToonMaterial {
    /// Every numeric field with its file key and allowed range (colours and pairs per
    /// component).
    pub fn numbers(&self) -> Vec<ToonNumber> {
        let n = |key, value, min, max| ToonNumber {
            key,
            value,
            min,
            max,
        };
        let mut out = vec![
            n("shadow_mask_alpha", self.shadow_mask_alpha, 0.0, 1.0),
            n("ao_intensity", self.ao_intensity, 0.0, 1.0),
            n("face_shadow_smoothing", self.sdf_smoothing, 0.0, 0.5),
            n("highlight_intensity", self.highlight_intensity, 0.0, 100.0),
            n("shininess", self.shininess, 0.0, 10000.0),
            n("highlight_edges[0]", self.highlight_edges[0], 0.0, 1.0),
            n("highlight_edges[1]", self.highlight_edges[1], 0.0, 1.0),
            n("rim_exponent", self.rim_exponent, 0.0, 1000.0),
            n("rim_threshold", self.rim_threshold, 0.0, 1.0),
            n("outline_width", self.outline_width, 0.0, 64.0),
        ];
        const RIM: [&str; 3] = ["rim_color[0]", "rim_color[1]", "rim_color[2]"];
        const OUTLINE: [&str; 3] = ["outline_color[0]", "outline_color[1]", "outline_color[2]"];
        for i in 0..3 {
            out.push(n(RIM[i], self.rim_color[i], 0.0, 1000.0));
            out.push(n(OUTLINE[i], self.outline_color[i], 0.0, 1000.0));
        }
        out
    }

    /// The first numeric field that is not finite or out of range, as a message using the
    /// look file's keys (`camel` = the glTF extension's camelCase keys).
    pub fn check_numbers(&self, camel: bool) -> Result<(), String> {
        for number in self.numbers() {
            let key = if camel {
                number.camel_key()
            } else {
                number.key.to_string()
            };
            if let Some(problem) = number.problem(&key) {
                return Err(problem);
            }
        }
        Ok(())
    }
}
