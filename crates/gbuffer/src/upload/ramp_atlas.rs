//! The ramp atlas: every toon material's ramp gathered into one texture, one row each,
//! row 0 being the built-in two-step ramp. The lighting pass samples the material's row.

use crate::pack::srgb_decode;
use crate::scene::{RampRef, Scene};
use glam::Vec3;

/// Width of every atlas row in texels.
pub const RAMP_WIDTH: u32 = 256;

/// The built-in ramp of materials that name none: a hard step at 0.5 from a cool shade to
/// full light (linear colours).
pub const DEFAULT_RAMP: [(f32, Vec3); 2] = [(0.0, Vec3::new(0.45, 0.42, 0.5)), (0.5, Vec3::ONE)];

/// The atlas on the CPU: RGBA8 sRGB rows of [`RAMP_WIDTH`] texels.
#[derive(Debug, Clone, PartialEq)]
pub struct RampAtlas {
    /// Number of rows.
    pub rows: u32,
    /// `RAMP_WIDTH * rows * 4` bytes, sRGB-encoded RGB, alpha 255.
    pub rgba8: Vec<u8>,
    sources: Vec<RampRef>,
}

fn default_row() -> Vec<u8> {
    (0..RAMP_WIDTH)
        .flat_map(|x| {
            let t = (x as f32 + 0.5) / RAMP_WIDTH as f32;
            let c = DEFAULT_RAMP
                .iter()
                .rev()
                .find(|(pos, _)| t >= *pos)
                .map_or(DEFAULT_RAMP[0].1, |(_, c)| *c);
            let e = |v: f32| (crate::pack::srgb_encode(v) * 255.0 + 0.5) as u8;
            [e(c.x), e(c.y), e(c.z), 255]
        })
        .collect()
}

fn source_row(scene: &Scene, r: &RampRef) -> Option<Vec<u8>> {
    let texture = scene.textures.get(r.texture)?;
    let image = scene.images.get(texture.image)?;
    let rows = r.rows.max(1);
    let y = (((r.row.min(rows - 1) as f32 + 0.5) / rows as f32) * image.height as f32) as u32;
    let y = y.min(image.height.saturating_sub(1));
    let mut out = Vec::with_capacity(RAMP_WIDTH as usize * 4);
    for x in 0..RAMP_WIDTH {
        let sx = (((x as f32 + 0.5) / RAMP_WIDTH as f32) * image.width as f32) as u32;
        let i = ((y * image.width + sx.min(image.width.saturating_sub(1))) * 4) as usize;
        let texel = image.rgba8.get(i..i + 3)?;
        out.extend_from_slice(&[texel[0], texel[1], texel[2], 255]);
    }
    Some(out)
}

impl RampAtlas {
    /// Builds the atlas of `scene`'s toon materials (each distinct ramp once).
    pub fn build(scene: &Scene) -> RampAtlas {
        let mut atlas = RampAtlas {
            rows: 1,
            rgba8: default_row(),
            sources: Vec::new(),
        };
        for m in &scene.materials {
            let Some(r) = m.toon.as_ref().and_then(|t| t.ramp) else {
                continue;
            };
            if atlas.sources.contains(&r) {
                continue;
            }
            if let Some(row) = source_row(scene, &r) {
                atlas.sources.push(r);
                atlas.rgba8.extend_from_slice(&row);
                atlas.rows += 1;
            }
        }
        atlas
    }

    /// The atlas row of `ramp` (0 = the built-in ramp).
    pub fn row_of(&self, ramp: Option<&RampRef>) -> u32 {
        ramp.and_then(|r| self.sources.iter().position(|s| s == r))
            .map_or(0, |i| i as u32 + 1)
    }

    /// The texture v coordinate of the centre of `row`.
    pub fn row_v(&self, row: u32) -> f32 {
        (row as f32 + 0.5) / self.rows as f32
    }

    /// The linear colour of `row` at shading value `x` (0..1), filtered like the GPU's
    /// linear clamp-to-edge sampler along the row. Rust twin of the lighting's ramp lookup.
    pub fn sample(&self, row: u32, x: f32) -> Vec3 {
        let texel = |i: i64| -> Vec3 {
            let i = i.clamp(0, RAMP_WIDTH as i64 - 1) as usize;
            let o = (row.min(self.rows - 1) as usize * RAMP_WIDTH as usize + i) * 4;
            let c = |k: usize| srgb_decode(f32::from(self.rgba8[o + k]) / 255.0);
            Vec3::new(c(0), c(1), c(2))
        };
        let p = x.clamp(0.0, 1.0) * RAMP_WIDTH as f32 - 0.5;
        let i = p.floor();
        let f = p - i;
        texel(i as i64).lerp(texel(i as i64 + 1), f)
    }
}
