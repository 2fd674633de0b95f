//! The G-buffer layout table: the single source of truth for targets and field packing.
//!
//! This file is plain data with no dependencies so that `build.rs` can include it to
//! generate the GLSL header (`gbuffer_layout.glsl`) from the very same table.

/// How a target's channels hold fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetKind {
    /// `R8G8B8A8_SRGB`: four 8-bit channels, RGB sRGB-encoded by the hardware, A linear.
    /// Fields are whole channels (offset a multiple of 8, 8 bits).
    Srgb8,
    /// `R8G8B8A8_UNORM` read as one 32-bit word: fields are bit ranges of that word.
    Packed32,
}

/// One colour target of the G-buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Target {
    /// Name (also the GLSL output/binding suffix).
    pub name: &'static str,
    /// How fields are stored.
    pub kind: TargetKind,
    /// Why it exists.
    pub meaning: &'static str,
}

/// How a field's value is represented.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldKind {
    /// A 0..1 float quantised to `bits` bits.
    Unorm,
    /// An unsigned integer of `bits` bits.
    UInt,
}

/// One field of the G-buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Field {
    /// Name (the GLSL struct member).
    pub name: &'static str,
    /// Index into [`TARGETS`].
    pub target: usize,
    /// First bit in the target's 32-bit word (R = bits 0..8, G = 8..16, ...).
    pub bit_offset: u32,
    /// Width in bits.
    pub bits: u32,
    /// Representation.
    pub kind: FieldKind,
    /// What it holds.
    pub meaning: &'static str,
}

/// The colour targets, in attachment order. 4 bytes each: 24 bytes per pixel in all.
///
/// MToon pixels reinterpret the channels that only the toon and PBR models use (as UE's
/// custom data does per shading model): see the `MToon:` part of each field's meaning and
/// docs/vrm.md.
pub const TARGETS: [Target; 6] = [
    Target {
        name: "color",
        kind: TargetKind::Srgb8,
        meaning: "base colour (sRGB) and ambient occlusion",
    },
    Target {
        name: "normal",
        kind: TargetKind::Packed32,
        meaning: "octahedral normal 2x12 bits, shading model and flags",
    },
    Target {
        name: "surface",
        kind: TargetKind::Packed32,
        meaning: "PBR roughness and metallic, material index",
    },
    Target {
        name: "toon",
        kind: TargetKind::Packed32,
        meaning: "per-texel toon inputs: shadow mask, face SDF samples, hair highlight mask",
    },
    Target {
        name: "masks",
        kind: TargetKind::Packed32,
        meaning: "line and hair masks for post passes",
    },
    Target {
        name: "emission",
        kind: TargetKind::Srgb8,
        meaning: "emissive texture sample (times the material's emissive factor in lighting)",
    },
];

/// Every field, grouped by target.
pub const FIELDS: [Field; 23] = [
    Field {
        name: "base_color_r",
        target: 0,
        bit_offset: 0,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "base colour red (linear value, stored sRGB)",
    },
    Field {
        name: "base_color_g",
        target: 0,
        bit_offset: 8,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "base colour green",
    },
    Field {
        name: "base_color_b",
        target: 0,
        bit_offset: 16,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "base colour blue",
    },
    Field {
        name: "ao",
        target: 0,
        bit_offset: 24,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "ambient occlusion after intensity (1 = unoccluded); MToon: rim blue",
    },
    Field {
        name: "normal_oct_x",
        target: 1,
        bit_offset: 0,
        bits: 12,
        kind: FieldKind::Unorm,
        meaning: "octahedral normal u, remapped to 0..1",
    },
    Field {
        name: "normal_oct_y",
        target: 1,
        bit_offset: 12,
        bits: 12,
        kind: FieldKind::Unorm,
        meaning: "octahedral normal v, remapped to 0..1",
    },
    Field {
        name: "shading_model",
        target: 1,
        bit_offset: 24,
        bits: 4,
        kind: FieldKind::UInt,
        meaning: "shading-model ID",
    },
    Field {
        name: "flags",
        target: 1,
        bit_offset: 28,
        bits: 4,
        kind: FieldKind::UInt,
        meaning: "shading-model flags (eyebrow, receives / casts hair shadow, outline)",
    },
    Field {
        name: "roughness",
        target: 2,
        bit_offset: 0,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "perceptual roughness (default lit); MToon: rim red",
    },
    Field {
        name: "metallic",
        target: 2,
        bit_offset: 8,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "metallic (default lit); MToon: rim green",
    },
    Field {
        name: "material_index",
        target: 2,
        bit_offset: 16,
        bits: 16,
        kind: FieldKind::UInt,
        meaning: "row of the material table",
    },
    Field {
        name: "shadow_mask",
        target: 3,
        bit_offset: 0,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "shadow-mask texture sample; MToon: shade colour red",
    },
    Field {
        name: "face_sdf",
        target: 3,
        bit_offset: 8,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "face shadow map sampled at u; MToon: shade colour green",
    },
    Field {
        name: "face_sdf_mirrored",
        target: 3,
        bit_offset: 16,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "face shadow map sampled at 1 - u; MToon: shade colour blue",
    },
    Field {
        name: "highlight_mask",
        target: 3,
        bit_offset: 24,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "hair highlight (angel ring) mask; MToon: shading-shift texture sample",
    },
    Field {
        name: "outline_id",
        target: 4,
        bit_offset: 0,
        bits: 8,
        kind: FieldKind::UInt,
        meaning: "silhouette / outline ID (0 = none)",
    },
    Field {
        name: "lines_mask",
        target: 4,
        bit_offset: 8,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "extra-lines mask (colour lines)",
    },
    Field {
        name: "hair_mask",
        target: 4,
        bit_offset: 16,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "hair mask (1 on hair)",
    },
    Field {
        name: "spare",
        target: 4,
        bit_offset: 24,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "reserved",
    },
    Field {
        name: "emission_r",
        target: 5,
        bit_offset: 0,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "emissive texture red (linear value, stored sRGB)",
    },
    Field {
        name: "emission_g",
        target: 5,
        bit_offset: 8,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "emissive texture green",
    },
    Field {
        name: "emission_b",
        target: 5,
        bit_offset: 16,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "emissive texture blue",
    },
    Field {
        name: "emission_spare",
        target: 5,
        bit_offset: 24,
        bits: 8,
        kind: FieldKind::Unorm,
        meaning: "reserved",
    },
];

/// Shading-model IDs (4 bits).
pub const SHADING_MODELS: [(&str, u32); 6] = [
    ("UNLIT", 0),
    ("DEFAULT_LIT", 1),
    ("TOON_BODY", 2),
    ("TOON_FACE", 3),
    ("TOON_HAIR", 4),
    ("MTOON", 5),
];

/// Shading-model flags (4 bits, in the `flags` field).
pub const FLAGS: [(&str, u32); 4] = [
    ("EYEBROW", 1),
    ("RECEIVES_HAIR_SHADOW", 2),
    ("CASTS_HAIR_SHADOW", 4),
    ("OUTLINE", 8),
];
