//! The push constants of the post passes, declared once for Rust and GLSL (the build writes
//! `post_types.glsl` from them), and the constants both sides share.
//!
//! Plain data with no dependencies so that `build.rs` can include it.

gpu_struct! {
    /// Push constants of the edge pass (`glsl/post/edges.frag`).
    EdgeConstants {
        /// Enabled segment kinds (`EDGE_*` bits), depth slope correction (0/1), unused, unused.
        flags: uvec4,
        /// Width multipliers of the material width for outer, inner and colour lines; eyebrow outline width in pixels at 1080p.
        widths: vec4,
        /// Relative depth threshold, cosine of the inner-line crease angle, colour-line mask threshold, eyebrow depth threshold (world units).
        thresholds: vec4,
    }
}

gpu_struct! {
    /// Push constants of the composite pass (`glsl/post/composite.frag`).
    CompositeConstants {
        /// Enabled features (`FEATURE_*` bits), line search reach in pixels, unused, unused.
        flags: uvec4,
        /// Unit direction towards the main light (xyz, world), hair-shadow offset (w, world units).
        light: vec4,
        /// Hair-shadow multiply colour (rgb), softness radius (w, world units).
        shadow: vec4,
        /// Eyebrow colour (rgb, linear), eyebrow opacity (w).
        brow: vec4,
        /// Eyebrow outline colour (rgb, linear), eyebrow depth threshold (w, world units).
        brow_line: vec4,
        /// Hair-shadow depth tolerance (world units), line opacity, unused, unused.
        misc: vec4,
    }
}

gpu_struct! {
    /// Push constants of the display (output transform) pass (`glsl/post/display.frag`).
    DisplayConstants {
        /// Tone-mapping curve (`TONEMAP_*`), unused, unused, unused.
        mode: uvec4,
        /// Exposure multiplier (2^EV), unused, unused, unused.
        params: vec4,
    }
}

/// Edge kind bit: outer outline (silhouette / outline ID / depth discontinuity).
pub const EDGE_OUTER: u32 = 1;
/// Edge kind bit: inner lines (normal creases).
pub const EDGE_INNER: u32 = 2;
/// Edge kind bit: colour lines (edges of the extra-lines mask).
pub const EDGE_LINES: u32 = 4;
/// Edge kind bit: the outline of eyebrows seen through hair.
pub const EDGE_EYEBROW: u32 = 8;

/// Segment kind codes stored in the edge image (bits 24..27 of a segment word).
pub const KIND_OUTER: u32 = 1;
/// Inner line segment.
pub const KIND_INNER: u32 = 2;
/// Colour line segment.
pub const KIND_LINES: u32 = 3;
/// Eyebrow outline segment.
pub const KIND_EYEBROW: u32 = 4;
/// Segment widths are stored in units of 1/`WIDTH_UNITS` pixel (8 bits).
pub const WIDTH_UNITS: u32 = 8;

/// Composite feature bit: draw the lines of the edge image.
pub const FEATURE_LINES: u32 = 1;
/// Composite feature bit: eyebrows through hair.
pub const FEATURE_EYEBROW: u32 = 2;
/// Composite feature bit: hair shadow on the face.
pub const FEATURE_HAIR_SHADOW: u32 = 4;

/// Display curve: clamp only.
pub const TONEMAP_NONE: u32 = 0;
/// Display curve: Stephen Hill's ACES fit (RRT + sRGB ODT).
pub const TONEMAP_ACES_FITTED: u32 = 1;
/// Display curve: AgX (Troy Sobotka's, as the minimal polynomial fit).
pub const TONEMAP_AGX: u32 = 2;

/// The constants written into `post_types.glsl`.
pub const GLSL_CONSTANTS: [(&str, u32); 15] = [
    ("EDGE_OUTER", EDGE_OUTER),
    ("EDGE_INNER", EDGE_INNER),
    ("EDGE_LINES", EDGE_LINES),
    ("EDGE_EYEBROW", EDGE_EYEBROW),
    ("KIND_OUTER", KIND_OUTER),
    ("KIND_INNER", KIND_INNER),
    ("KIND_LINES", KIND_LINES),
    ("KIND_EYEBROW", KIND_EYEBROW),
    ("WIDTH_UNITS", WIDTH_UNITS),
    ("FEATURE_LINES", FEATURE_LINES),
    ("FEATURE_EYEBROW", FEATURE_EYEBROW),
    ("FEATURE_HAIR_SHADOW", FEATURE_HAIR_SHADOW),
    ("TONEMAP_NONE", TONEMAP_NONE),
    ("TONEMAP_ACES_FITTED", TONEMAP_ACES_FITTED),
    ("TONEMAP_AGX", TONEMAP_AGX),
];
