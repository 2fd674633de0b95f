//! Which outlines a material gets: MToon's inverted-hull outline, sumi's post outlines, both
//! or none. The model's data gives the default (an MToon outline mode means a hull, a toon
//! material's `outline` means post outlines); a look file's `[[outlines]]` entry overrides
//! it (`docs/forward.md`).

use super::material::{Material, TextureRef};
use super::mtoon::OutlineWidthMode;
use glam::Vec3;

/// The outlines a material is drawn with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OutlineStyle {
    /// No outline.
    #[default]
    None,
    /// sumi's post outlines (outer, inner and colour lines from the G-buffer).
    Post,
    /// The inverted-hull outline drawn with the model (MToon's outline pass).
    Hull,
    /// Both.
    Both,
}

impl OutlineStyle {
    /// Whether the style draws a hull outline.
    pub fn hull(self) -> bool {
        matches!(self, OutlineStyle::Hull | OutlineStyle::Both)
    }

    /// Whether the style draws post outlines.
    pub fn post(self) -> bool {
        matches!(self, OutlineStyle::Post | OutlineStyle::Both)
    }

    /// The style's name in look files ("none", "post", "hull", "both").
    pub fn name(self) -> &'static str {
        match self {
            OutlineStyle::None => "none",
            OutlineStyle::Post => "post",
            OutlineStyle::Hull => "hull",
            OutlineStyle::Both => "both",
        }
    }
}

/// A look file's outline setting for a material: the style and, for hull outlines, the
/// values that replace the model's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OutlineOverride {
    /// The style.
    pub style: OutlineStyle,
    /// Hull width mode (the material's MToon mode when `None`; screen otherwise).
    pub width_mode: Option<OutlineWidthMode>,
    /// Hull width: metres in world mode, a fraction of the image height in screen mode.
    pub width: Option<f32>,
    /// Hull colour (linear).
    pub color: Option<Vec3>,
}

/// A material's hull outline, in MToon 1.0 terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullOutline {
    /// World (metres along the normal) or screen (fraction of the image height).
    pub mode: OutlineWidthMode,
    /// Width in the mode's unit.
    pub width: f32,
    /// Linear colour.
    pub color: Vec3,
    /// `outlineLightingMixFactor`: 0 = the colour as is, 1 = multiplied by the lit colour.
    pub lighting_mix: f32,
    /// `outlineWidthMultiplyTexture` (G scales the width).
    pub width_texture: Option<TextureRef>,
}

/// Hull width of a material that has neither MToon nor toon outline data: 2 pixels at 1080p,
/// sumi's default post-outline width.
const DEFAULT_HULL_SCREEN_WIDTH: f32 = 2.0 / 1080.0;

impl Material {
    /// The outlines this material is drawn with.
    pub fn outline_style(&self) -> OutlineStyle {
        if let Some(o) = &self.outline_override {
            return o.style;
        }
        match (&self.toon, &self.mtoon) {
            (Some(t), _) if t.outline => OutlineStyle::Post,
            (None, Some(m)) if m.outline_width_mode != OutlineWidthMode::None => {
                if m.outline_width > 0.0 {
                    OutlineStyle::Hull
                } else {
                    OutlineStyle::None
                }
            }
            _ => OutlineStyle::None,
        }
    }

    /// The hull outline this material draws, if its style has one and its width is not 0.
    /// Values come from the look's override, then the MToon data, then the toon data (its
    /// pixel width at 1080p as a screen fraction), then sumi's defaults.
    pub fn hull_outline(&self) -> Option<HullOutline> {
        if !self.outline_style().hull() {
            return None;
        }
        let mut hull = match (&self.toon, &self.mtoon) {
            (None, Some(m)) if m.outline_width_mode != OutlineWidthMode::None => HullOutline {
                mode: m.outline_width_mode,
                width: m.outline_width,
                color: m.outline_color,
                lighting_mix: m.outline_lighting_mix,
                width_texture: m.outline_width_texture,
            },
            (None, Some(m)) => HullOutline {
                mode: OutlineWidthMode::ScreenCoordinates,
                width: DEFAULT_HULL_SCREEN_WIDTH,
                color: m.outline_color,
                lighting_mix: m.outline_lighting_mix,
                width_texture: m.outline_width_texture,
            },
            (Some(t), _) => HullOutline {
                mode: OutlineWidthMode::ScreenCoordinates,
                width: t.outline_width / 1080.0,
                color: t.outline_color,
                lighting_mix: 0.0,
                width_texture: None,
            },
            (None, None) => HullOutline {
                mode: OutlineWidthMode::ScreenCoordinates,
                width: DEFAULT_HULL_SCREEN_WIDTH,
                color: Vec3::splat(0.05),
                lighting_mix: 0.0,
                width_texture: None,
            },
        };
        if let Some(o) = &self.outline_override {
            if let Some(mode) = o.width_mode {
                hull.mode = mode;
            }
            if let Some(width) = o.width {
                hull.width = width;
            }
            if let Some(color) = o.color {
                hull.color = color;
            }
        }
        (hull.mode != OutlineWidthMode::None && hull.width > 0.0).then_some(hull)
    }
}
