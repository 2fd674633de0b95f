//! Packing and unpacking of G-buffer texels in Rust, driven by the same table as the GLSL.

use crate::layout::{FieldKind, TargetKind, FIELDS, TARGETS};
use sumi_core::vk;

/// One pixel's bytes in every target, in attachment order (RGBA8 each).
pub type Texels = [[u8; 4]; TARGETS.len()];

/// One value per entry of [`FIELDS`]: unorm fields as 0..1, integer fields as whole numbers.
pub type FieldValues = [f32; FIELDS.len()];

/// The Vulkan format of a target.
pub fn target_format(target: usize) -> vk::Format {
    match TARGETS[target].kind {
        TargetKind::Srgb8 => vk::Format::R8G8B8A8_SRGB,
        TargetKind::Packed32 => vk::Format::R8G8B8A8_UNORM,
    }
}

/// sRGB transfer function, linear -> encoded.
pub fn srgb_encode(linear: f32) -> f32 {
    let l = linear.clamp(0.0, 1.0);
    if l <= 0.003_130_8 {
        l * 12.92
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    }
}

/// sRGB transfer function, encoded -> linear.
pub fn srgb_decode(encoded: f32) -> f32 {
    if encoded <= 0.040_45 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}

fn mask(bits: u32) -> u32 {
    ((1u64 << bits) - 1) as u32
}

/// Packs field values the way `gbuffer_pack` in GLSL does.
pub fn pack(values: &FieldValues) -> Texels {
    let mut words = [0u32; TARGETS.len()];
    let mut texels = [[0u8; 4]; TARGETS.len()];
    for (f, &v) in FIELDS.iter().zip(values) {
        let m = mask(f.bits);
        match TARGETS[f.target].kind {
            TargetKind::Srgb8 => {
                let channel = (f.bit_offset / 8) as usize;
                let stored = if channel < 3 {
                    srgb_encode(v)
                } else {
                    v.clamp(0.0, 1.0)
                };
                texels[f.target][channel] = (stored * 255.0).round() as u8;
            }
            TargetKind::Packed32 => {
                let raw = match f.kind {
                    FieldKind::Unorm => (v.clamp(0.0, 1.0) * m as f32).round() as u32,
                    FieldKind::UInt => v as u32,
                };
                words[f.target] |= (raw & m) << f.bit_offset;
            }
        }
    }
    for (t, target) in TARGETS.iter().enumerate() {
        if target.kind == TargetKind::Packed32 {
            texels[t] = words[t].to_le_bytes();
        }
    }
    texels
}

/// Unpacks texels the way `gbuffer_unpack` in GLSL does (sRGB channels decoded to linear,
/// as sampling an `_SRGB` image does).
pub fn unpack(texels: &Texels) -> FieldValues {
    unpack_targets(texels, u32::MAX)
}

/// [`unpack`] of the targets in `targets` (bit i = target i) alone; the fields of the others
/// are 0, as zero texels unpack to.
pub fn unpack_targets(texels: &Texels, targets: u32) -> FieldValues {
    let mut values = [0.0; FIELDS.len()];
    for (f, v) in FIELDS.iter().zip(values.iter_mut()) {
        if targets & (1 << f.target) == 0 {
            continue;
        }
        let m = mask(f.bits);
        *v = match TARGETS[f.target].kind {
            TargetKind::Srgb8 => {
                let channel = (f.bit_offset / 8) as usize;
                let stored = f32::from(texels[f.target][channel]) / 255.0;
                if channel < 3 {
                    srgb_decode(stored)
                } else {
                    stored
                }
            }
            TargetKind::Packed32 => {
                let raw = (u32::from_le_bytes(texels[f.target]) >> f.bit_offset) & m;
                match f.kind {
                    FieldKind::Unorm => raw as f32 / m as f32,
                    FieldKind::UInt => raw as f32,
                }
            }
        };
    }
    values
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_is_consistent() {
        for (t, target) in TARGETS.iter().enumerate() {
            let mut used = 0u64;
            for f in FIELDS.iter().filter(|f| f.target == t) {
                let m = (u64::from(mask(f.bits))) << f.bit_offset;
                assert_eq!(used & m, 0, "{} overlaps", f.name);
                assert!(f.bit_offset + f.bits <= 32, "{} overflows", f.name);
                if target.kind == TargetKind::Srgb8 {
                    assert!(f.bits == 8 && f.bit_offset % 8 == 0, "{}", f.name);
                }
                used |= m;
            }
            assert_eq!(
                used, 0xFFFF_FFFF,
                "target {} has unassigned bits",
                TARGETS[t].name
            );
        }
        assert_eq!(TARGETS.len() * 4, 24, "24 bytes per pixel");
    }

    #[test]
    fn integer_fields_round_trip_exactly() {
        let mut v = [0.0; FIELDS.len()];
        for (i, f) in FIELDS.iter().enumerate() {
            v[i] = if f.kind == FieldKind::UInt {
                mask(f.bits) as f32
            } else {
                0.5
            };
        }
        let back = unpack(&pack(&v));
        for (i, f) in FIELDS.iter().enumerate() {
            if f.kind == FieldKind::UInt {
                assert_eq!(back[i], v[i], "{}", f.name);
            }
        }
    }
}
