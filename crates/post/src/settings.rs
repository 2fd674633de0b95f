//! The tunable parameters of every post pass, each with an `enabled` switch, gathered in
//! [`PostSettings`]. Per-material line colour and width come from the material table
//! (`MaterialParams::outline`: linear colour and width in pixels at 1080p).

use glam::Vec3;

/// One kind of line of the outline pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineKind {
    /// Whether this kind of line is drawn.
    pub enabled: bool,
    /// Multiplier of the owning material's outline width.
    pub width_scale: f32,
}

/// The outline pass: outer outline, inner (crease) lines, colour lines (SPEC 8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutlineParams {
    /// Whether the outline pass runs.
    pub enabled: bool,
    /// Outer outline: where the outline ID differs, against the background, and at depth
    /// discontinuities. Drawn for materials with the outline flag.
    pub outer: LineKind,
    /// Inner lines: where the normals of neighbouring pixels differ by more than
    /// [`OutlineParams::crease_angle`]. Drawn for materials with the outline flag.
    pub inner: LineKind,
    /// Colour lines: the edges of the extra-lines mask (any material with a lines mask).
    pub color_lines: LineKind,
    /// Depth discontinuity threshold, relative to the nearer linear depth (0.01 = 1 %).
    pub depth_threshold: f32,
    /// Corrects the depth test for the surface's slope (no false lines on planes seen at
    /// grazing angles). Off = the plain relative depth difference, for comparison.
    pub depth_slope_correction: bool,
    /// Smallest angle between neighbouring normals that draws an inner line, in degrees.
    pub crease_angle: f32,
    /// Difference of the lines mask that draws a colour line.
    pub lines_mask_threshold: f32,
    /// Opacity of every line (0..1).
    pub opacity: f32,
}

impl Default for OutlineParams {
    fn default() -> Self {
        OutlineParams {
            enabled: true,
            outer: LineKind {
                enabled: true,
                width_scale: 1.0,
            },
            inner: LineKind {
                enabled: true,
                width_scale: 0.5,
            },
            color_lines: LineKind {
                enabled: true,
                width_scale: 0.75,
            },
            depth_threshold: 0.01,
            depth_slope_correction: true,
            crease_angle: 60.0,
            lines_mask_threshold: 0.5,
            opacity: 1.0,
        }
    }
}

/// Eyebrows through hair (SPEC 7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EyebrowParams {
    /// Whether the pass runs.
    pub enabled: bool,
    /// Eyebrow pixels whose custom depth and scene depth differ by at least this much (linear
    /// depth, world units) are covered (by hair) and drawn through it.
    pub threshold: f32,
    /// Colour drawn over covered eyebrow pixels (linear, unlit).
    pub color: Vec3,
    /// Opacity of that colour (0..1).
    pub opacity: f32,
    /// Whether the covered eyebrow gets its outline.
    pub outline: bool,
    /// Width of that outline in pixels at 1080p.
    pub outline_width: f32,
    /// Colour of that outline (linear).
    pub outline_color: Vec3,
}

impl Default for EyebrowParams {
    fn default() -> Self {
        EyebrowParams {
            enabled: true,
            threshold: 0.01,
            color: Vec3::new(0.16, 0.09, 0.07),
            opacity: 0.85,
            outline: true,
            outline_width: 1.5,
            outline_color: Vec3::new(0.04, 0.02, 0.02),
        }
    }
}

/// Hair shadow on the face (SPEC 9, the screen-space form with a depth compare).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HairShadowParams {
    /// Whether the pass runs.
    pub enabled: bool,
    /// The direction the main light travels (world space, as `RigLight::direction` of
    /// sumi-toon); the hair is looked up towards the opposite direction.
    pub light_direction: Vec3,
    /// Multiply colour of the shadow (linear).
    pub color: Vec3,
    /// How far towards the light the hair is looked up, in world units (so the shadow's
    /// size on screen follows the depth).
    pub offset: f32,
    /// Radius of the look-up disc in world units (soft edge); at least half a pixel.
    pub softness: f32,
    /// Hair more than this far behind the receiving pixel (linear depth, world units)
    /// casts nothing.
    pub depth_tolerance: f32,
}

impl Default for HairShadowParams {
    fn default() -> Self {
        HairShadowParams {
            enabled: true,
            light_direction: Vec3::new(0.5, -0.55, -0.65),
            color: Vec3::new(0.72, 0.56, 0.58),
            offset: 0.03,
            softness: 0.004,
            depth_tolerance: 0.05,
        }
    }
}

/// The display curve of the output transform.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tonemap {
    /// Clamp to 0..1 (flat toon colours stay exact).
    #[default]
    None,
    /// Stephen Hill's fit of the ACES RRT + sRGB ODT.
    AcesFitted,
    /// AgX (base look), minimal polynomial form.
    AgX,
}

/// The output transform: scene-linear HDR to display sRGB (RGBA8), for PNG and previews.
/// EXR output stays the scene-linear HDR image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputParams {
    /// Whether the display image is made.
    pub enabled: bool,
    /// Exposure in stops (the HDR colour is multiplied by 2^exposure).
    pub exposure: f32,
    /// Display curve.
    pub tonemap: Tonemap,
    /// Composite over this colour (linear, display-referred) after the curve, alpha 1;
    /// `None` keeps the alpha (transparent background).
    pub background: Option<Vec3>,
}

impl Default for OutputParams {
    fn default() -> Self {
        OutputParams {
            enabled: true,
            exposure: 0.0,
            tonemap: Tonemap::None,
            background: None,
        }
    }
}

/// Every post pass's settings.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PostSettings {
    /// Outlines.
    pub outline: OutlineParams,
    /// Eyebrows through hair.
    pub eyebrow: EyebrowParams,
    /// Hair shadow on the face.
    pub hair_shadow: HairShadowParams,
    /// Output transform.
    pub output: OutputParams,
}

impl PostSettings {
    /// Every pass off (the HDR image passes through, no display image).
    pub fn none() -> PostSettings {
        let mut s = PostSettings::default();
        s.outline.enabled = false;
        s.eyebrow.enabled = false;
        s.hair_shadow.enabled = false;
        s.output.enabled = false;
        s
    }
}
