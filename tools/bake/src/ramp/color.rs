//! sRGB colours: parsing (`"#rrggbb"` or `[r, g, b]`) and the sRGB transfer function.

use std::fmt;

use glam::Vec3;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;

/// An sRGB-encoded colour, each channel in `0..=1`.
///
/// In TOML it is written `"#rrggbb"` (hex digits, either case) or `[r, g, b]` (sRGB-encoded
/// numbers in `0..=1`, integers allowed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Srgb(pub [f32; 3]);

impl Srgb {
    /// Parses `"#rrggbb"`.
    pub fn from_hex(text: &str) -> Option<Self> {
        let digits = text.strip_prefix('#')?;
        if digits.len() != 6 || !digits.bytes().all(|b| b.is_ascii_hexdigit()) {
            return None;
        }
        let channel = |i: usize| {
            u8::from_str_radix(&digits[2 * i..2 * i + 2], 16)
                .ok()
                .map(|v| f32::from(v) / 255.0)
        };
        Some(Self([channel(0)?, channel(1)?, channel(2)?]))
    }

    /// The colour in linear light (see [`srgb_to_linear`]).
    pub fn to_linear(self) -> [f32; 3] {
        self.0.map(srgb_to_linear)
    }

    pub(crate) fn linear_vec(self) -> Vec3 {
        Vec3::from_array(self.to_linear())
    }
}

/// The sRGB decoding function (IEC 61966-2-1): an sRGB-encoded value in `0..=1` to linear
/// light.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The sRGB encoding function (IEC 61966-2-1): linear light in `0..=1` to sRGB-encoded.
pub fn linear_to_srgb(l: f32) -> f32 {
    let l = l.clamp(0.0, 1.0);
    if l <= 0.003_130_8 {
        l * 12.92
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    }
}

/// Linear light to an 8-bit sRGB value: `round(linear_to_srgb(l) * 255)`.
pub fn linear_to_srgb8(l: f32) -> u8 {
    (linear_to_srgb(l) * 255.0).round() as u8
}

const EXPECTED: &str = "\"#rrggbb\" or [r, g, b] with each channel in 0..1";

impl<'de> Deserialize<'de> for Srgb {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(SrgbVisitor)
    }
}

struct SrgbVisitor;

impl<'de> Visitor<'de> for SrgbVisitor {
    type Value = Srgb;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(EXPECTED)
    }

    fn visit_str<E: de::Error>(self, text: &str) -> Result<Srgb, E> {
        Srgb::from_hex(text)
            .ok_or_else(|| E::custom(format!("bad colour {text:?}: expected {EXPECTED}")))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Srgb, A::Error> {
        let mut channels = Vec::with_capacity(3);
        while let Some(c) = seq.next_element::<f64>()? {
            channels.push(c);
        }
        match channels[..] {
            [r, g, b] if channels.iter().all(|c| (0.0..=1.0).contains(c)) => {
                Ok(Srgb([r as f32, g as f32, b as f32]))
            }
            _ => Err(de::Error::custom(format!(
                "bad colour {channels:?}: expected {EXPECTED}"
            ))),
        }
    }
}
