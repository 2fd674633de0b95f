//! Expressions: named groups of morph-target weights, material colours and texture
//! transforms (`VRMC_vrm.expressions`; 0.x `blendShapeMaster.blendShapeGroups`).

use super::names::VrmEnum;
use glam::{Vec2, Vec4};

/// A VRM 1.0 preset expression (0.x presets are mapped to these on load).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ExpressionPreset {
    /// `happy` (0.x `joy`).
    Happy,
    /// `angry`.
    Angry,
    /// `sad` (0.x `sorrow`).
    Sad,
    /// `relaxed` (0.x `fun`).
    Relaxed,
    /// `surprised` (new in 1.0).
    Surprised,
    /// `aa` (0.x `a`).
    Aa,
    /// `ih` (0.x `i`).
    Ih,
    /// `ou` (0.x `u`).
    Ou,
    /// `ee` (0.x `e`).
    Ee,
    /// `oh` (0.x `o`).
    Oh,
    /// `blink`.
    Blink,
    /// `blinkLeft` (0.x `blink_l`).
    BlinkLeft,
    /// `blinkRight` (0.x `blink_r`).
    BlinkRight,
    /// `lookUp`.
    LookUp,
    /// `lookDown`.
    LookDown,
    /// `lookLeft`.
    LookLeft,
    /// `lookRight`.
    LookRight,
    /// `neutral`.
    Neutral,
}

impl VrmEnum for ExpressionPreset {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("happy", ExpressionPreset::Happy),
        ("angry", ExpressionPreset::Angry),
        ("sad", ExpressionPreset::Sad),
        ("relaxed", ExpressionPreset::Relaxed),
        ("surprised", ExpressionPreset::Surprised),
        ("aa", ExpressionPreset::Aa),
        ("ih", ExpressionPreset::Ih),
        ("ou", ExpressionPreset::Ou),
        ("ee", ExpressionPreset::Ee),
        ("oh", ExpressionPreset::Oh),
        ("blink", ExpressionPreset::Blink),
        ("blinkLeft", ExpressionPreset::BlinkLeft),
        ("blinkRight", ExpressionPreset::BlinkRight),
        ("lookUp", ExpressionPreset::LookUp),
        ("lookDown", ExpressionPreset::LookDown),
        ("lookLeft", ExpressionPreset::LookLeft),
        ("lookRight", ExpressionPreset::LookRight),
        ("neutral", ExpressionPreset::Neutral),
    ];
}

impl ExpressionPreset {
    /// The 1.0 preset of a 0.x `presetName` (case-insensitive); `None` for `unknown` and
    /// for names 0.x does not define.
    pub fn from_v0_name(name: &str) -> Option<ExpressionPreset> {
        use ExpressionPreset::*;
        Some(match name.to_ascii_lowercase().as_str() {
            "joy" => Happy,
            "angry" => Angry,
            "sorrow" => Sad,
            "fun" => Relaxed,
            "a" => Aa,
            "i" => Ih,
            "u" => Ou,
            "e" => Ee,
            "o" => Oh,
            "blink" => Blink,
            "blink_l" => BlinkLeft,
            "blink_r" => BlinkRight,
            "lookup" => LookUp,
            "lookdown" => LookDown,
            "lookleft" => LookLeft,
            "lookright" => LookRight,
            "neutral" => Neutral,
            _ => return None,
        })
    }
}

/// How an expression overrides the procedural ones (blink, lookAt, mouth).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ExpressionOverride {
    /// `none`: no effect.
    #[default]
    None,
    /// `block`: the procedural weight is 0 while this expression is on.
    Block,
    /// `blend`: the procedural weight is scaled by `1 - weight`.
    Blend,
}

impl VrmEnum for ExpressionOverride {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("none", ExpressionOverride::None),
        ("block", ExpressionOverride::Block),
        ("blend", ExpressionOverride::Blend),
    ];
}

/// A morph-target weight an expression sets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MorphTargetBind {
    /// The glTF mesh whose morph target it is.
    pub mesh: usize,
    /// The node whose mesh instance it drives (1.0); `None` for every node of `mesh` (0.x).
    pub node: Option<usize>,
    /// Morph target index (below every primitive's target count, checked).
    pub index: usize,
    /// Weight at full expression, nominally 0..1 (0.x's 0..100 divided by 100).
    pub weight: f32,
}

/// Which material colour a [`MaterialColorBind`] sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MaterialColorType {
    /// `color`: the base colour factor.
    Color,
    /// `emissionColor`: the emissive factor.
    EmissionColor,
    /// `shadeColor`: MToon's shade colour.
    ShadeColor,
    /// `matcapColor`: MToon's matcap factor.
    MatcapColor,
    /// `rimColor`: MToon's parametric rim colour.
    RimColor,
    /// `outlineColor`: MToon's outline colour.
    OutlineColor,
}

impl VrmEnum for MaterialColorType {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("color", MaterialColorType::Color),
        ("emissionColor", MaterialColorType::EmissionColor),
        ("shadeColor", MaterialColorType::ShadeColor),
        ("matcapColor", MaterialColorType::MatcapColor),
        ("rimColor", MaterialColorType::RimColor),
        ("outlineColor", MaterialColorType::OutlineColor),
    ];
}

/// A material colour an expression sets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialColorBind {
    /// Index into the glTF materials (and `Scene::materials`).
    pub material: usize,
    /// Which colour.
    pub kind: MaterialColorType,
    /// The colour at full expression (the 4th value is ignored for RGB targets).
    pub target: Vec4,
}

/// A texture transform an expression sets on every UV-mapped texture of a material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextureTransformBind {
    /// Index into the glTF materials (and `Scene::materials`).
    pub material: usize,
    /// UV scale at full expression.
    pub scale: Vec2,
    /// UV offset at full expression.
    pub offset: Vec2,
}

/// One expression.
#[derive(Debug, Clone, PartialEq)]
pub struct Expression {
    /// The name in the file: the 1.0 preset or custom key, or the 0.x group's `name`.
    pub name: String,
    /// The preset it is, or `None` for a custom expression.
    pub preset: Option<ExpressionPreset>,
    /// Morph-target weights.
    pub morph_target_binds: Vec<MorphTargetBind>,
    /// Material colours.
    pub material_color_binds: Vec<MaterialColorBind>,
    /// Texture transforms.
    pub texture_transform_binds: Vec<TextureTransformBind>,
    /// `isBinary`: the weight snaps to 0 or 1 at 0.5.
    pub is_binary: bool,
    /// `overrideBlink`.
    pub override_blink: ExpressionOverride,
    /// `overrideLookAt`.
    pub override_look_at: ExpressionOverride,
    /// `overrideMouth`.
    pub override_mouth: ExpressionOverride,
}

impl Expression {
    /// An expression with no binds and no overrides.
    pub fn new(name: impl Into<String>, preset: Option<ExpressionPreset>) -> Expression {
        Expression {
            name: name.into(),
            preset,
            morph_target_binds: Vec::new(),
            material_color_binds: Vec::new(),
            texture_transform_binds: Vec::new(),
            is_binary: false,
            override_blink: ExpressionOverride::None,
            override_look_at: ExpressionOverride::None,
            override_mouth: ExpressionOverride::None,
        }
    }

    /// The VRM 1.0 name: the preset's name, or the custom name.
    pub fn key(&self) -> &str {
        self.preset.map_or(self.name.as_str(), |p| p.vrm_name())
    }

    /// All binds of the expression.
    pub fn bind_count(&self) -> usize {
        self.morph_target_binds.len()
            + self.material_color_binds.len()
            + self.texture_transform_binds.len()
    }
}
