//! The push constants of the post passes, declared once for Rust and GLSL (the build writes
//! `post_types.glsl` from them), and the constants both sides share.
//!
//! Plain data with no dependencies so that `build.rs` can include it.

gpu_struct! {
    /// Push constants of the edge pass (`glsl/post/edges.frag`).
    EdgeConstants {
        /// Enabled segment kinds (`EDGE_*` bits), depth slope correction (0/1), unused, unused.
        flags: uvec4,
        /// Width multipliers of the material width for outer, inner and colour lines; unused.
        widths: vec4,
        /// Relative depth threshold, cosine of the inner-line crease angle, colour-line mask threshold, eyebrow depth threshold (world units).
        thresholds: vec4,
        /// A, B of q = A d + B (1 / linear depth for a perspective projection, linear depth for an orthographic one), unused, unused.
        depth: vec4,
    }
}

gpu_struct! {
    /// Push constants of the line pass (`glsl/post/tile_quads.vert` + `lines.frag`).
    LineConstants {
        /// Enabled features (`FEATURE_*` bits), line search reach in pixels, the first drawn tile
        /// (x | y << 16), drawn tiles per row.
        flags: uvec4,
        /// Render width, render height, eyebrow outline width (pixels at the output resolution), line opacity.
        size: vec4,
        /// Covered-eyebrow colour (rgb, linear), its opacity (w).
        brow: vec4,
        /// Eyebrow outline colour (rgb, linear), unused (w).
        brow_line: vec4,
    }
}

gpu_struct! {
    /// Push constants of the hair-shadow pass (`glsl/post/hair_shadow.frag`).
    HairShadowConstants {
        /// Unit direction towards the main light (xyz, world), look-up offset (w, world units).
        light: vec4,
        /// Multiply colour (rgb), softness radius (w, world units).
        shadow: vec4,
        /// Depth tolerance (world units), unused, unused, unused.
        misc: vec4,
    }
}

gpu_struct! {
    /// Push constants of the line-tile pass (`glsl/post/line_tiles.frag`).
    TileConstants {
        /// Line search reach in pixels, render width, render height, unused.
        params: uvec4,
    }
}

gpu_struct! {
    /// Push constants of the display (output transform) pass (`glsl/post/display.frag`).
    DisplayConstants {
        /// Tone-mapping curve (`TONEMAP_*`, informative: each curve is its own pipeline), 1 = composite over the background colour, unused, unused.
        mode: uvec4,
        /// Exposure multiplier (2^EV), background colour (linear display rgb).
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

/// Segment kind codes stored in the edge image (3 bits per direction).
pub const KIND_OUTER: u32 = 1;
/// Inner line segment.
pub const KIND_INNER: u32 = 2;
/// Colour line segment.
pub const KIND_LINES: u32 = 3;
/// Eyebrow outline segment.
pub const KIND_EYEBROW: u32 = 4;
/// Segment widths are stored in units of 1/`WIDTH_UNITS` pixel (8 bits).
pub const WIDTH_UNITS: u32 = 8;

/// Side of the square tiles of the line-tile image, in pixels: a tile is 1 when a segment
/// lies within the line search reach of one of its pixels.
pub const TILE_SIZE: u32 = 8;

/// Line-pass feature bit: draw the lines of the edge image.
pub const FEATURE_LINES: u32 = 1;
/// Line-pass feature bit: the colour of covered eyebrows.
pub const FEATURE_EYEBROW: u32 = 2;
/// Bit of a segment word set on covered-eyebrow pixels.
pub const SEGMENT_HIDDEN_BROW: u32 = 1 << 28;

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
    ("TILE_SIZE", TILE_SIZE),
    ("FEATURE_LINES", FEATURE_LINES),
    ("FEATURE_EYEBROW", FEATURE_EYEBROW),
    ("TONEMAP_NONE", TONEMAP_NONE),
    ("TONEMAP_ACES_FITTED", TONEMAP_ACES_FITTED),
    ("TONEMAP_AGX", TONEMAP_AGX),
];
