//! The ramp baker: a toon ramp atlas (the ramp texture of feature 2) from a TOML spec.
//!
//! Each row of the spec ([`RampSpec`]) is a list of colour stops evaluated by [`evaluate`]
//! (stepped, with optional feathered transitions blended in linear light). The atlas
//! ([`RampAtlas`]) stacks the rows top to bottom, each `row_height` texels tall (default 4),
//! as an RGBA8 sRGB PNG; texel `x` of a row holds the row's colour at the texel centre
//! `(x + 0.5) / width`, alpha 255. The renderer samples row `i` of `n` at
//! `v = (i + 0.5) / n`, the band's vertical centre, so filtering never mixes rows.
//! [`RampAtlas::write_png`] also writes the row names to the sidecar
//! [`sidecar_path`]`(atlas)` (`ramps.png` -> `ramps.rows.toml`, see [`RampRows`]).

mod color;
mod eval;
mod sidecar;
mod spec;

use std::path::Path;

use image::RgbaImage;

pub use color::{linear_to_srgb, linear_to_srgb8, srgb_to_linear, Srgb};
pub use eval::evaluate;
pub use sidecar::{sidecar_path, RampRows};
pub use spec::{RampRow, RampSpec, RampStop, MAX_ROW_HEIGHT, MAX_WIDTH};

use crate::atomic::write_atomically;
use crate::BakeError;

/// A baked ramp atlas.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RampAtlas {
    /// Texels per row.
    pub width: u32,
    /// Texel height of each row band.
    pub row_height: u32,
    /// The row names, top to bottom.
    pub names: Vec<String>,
    /// RGBA8 texels, sRGB-encoded, row-major from the top, `width * row_height *
    /// names.len()` texels.
    pub rgba8: Vec<u8>,
}

impl RampAtlas {
    /// The atlas height in texels: `row_height * names.len()`.
    pub fn height(&self) -> u32 {
        self.row_height * self.names.len() as u32
    }

    /// The index of the row called `name`.
    pub fn row_index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The texture coordinate `v` at which the renderer samples row `index`: the vertical
    /// centre of its band, `(index + 0.5) / rows`.
    pub fn row_v(&self, index: usize) -> f32 {
        (index as f32 + 0.5) / self.names.len() as f32
    }

    /// The sRGB texel of row `row` at column `x`; `None` outside the atlas.
    pub fn texel(&self, row: usize, x: u32) -> Option<[u8; 4]> {
        if row >= self.names.len() || x >= self.width {
            return None;
        }
        let i = 4 * (row * self.row_height as usize * self.width as usize + x as usize);
        self.rgba8.get(i..i + 4).map(|t| [t[0], t[1], t[2], t[3]])
    }

    /// The sidecar content for this atlas.
    pub fn rows(&self) -> RampRows {
        RampRows {
            width: self.width,
            row_height: self.row_height,
            rows: self.names.clone(),
        }
    }

    /// The atlas as an image; `None` if the fields were edited into an inconsistent state.
    pub fn to_image(&self) -> Option<RgbaImage> {
        RgbaImage::from_raw(self.width, self.height(), self.rgba8.clone())
    }

    /// Writes the atlas PNG to `path` and its sidecar to [`sidecar_path`]`(path)`, each
    /// atomically (a temporary file in the same folder, renamed over the target).
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), BakeError> {
        let path = path.as_ref();
        let image = self.to_image().ok_or_else(|| {
            BakeError::InvalidOptions(format!(
                "ramp atlas holds {} bytes, {}x{} RGBA needs {}",
                self.rgba8.len(),
                self.width,
                self.height(),
                4 * self.width as usize * self.height() as usize
            ))
        })?;
        write_atomically(path, |out| {
            image
                .write_to(out, image::ImageFormat::Png)
                .map_err(|source| BakeError::Image {
                    path: path.to_path_buf(),
                    source,
                })
        })?;
        let sidecar = sidecar_path(path);
        let text = self.rows().to_toml_string();
        write_atomically(&sidecar, |out| {
            std::io::Write::write_all(out, text.as_bytes()).map_err(|e| BakeError::io(&sidecar, e))
        })
    }
}

/// Bakes the atlas of `spec` (validated first, see [`RampSpec::validate`]).
pub fn bake_ramps(spec: &RampSpec) -> Result<RampAtlas, BakeError> {
    spec.validate()?;
    let width = spec.width as usize;
    let band = spec.row_height as usize;
    let mut rgba8 = Vec::with_capacity(4 * width * band * spec.rows.len());
    for row in &spec.rows {
        let mut line = Vec::with_capacity(4 * width);
        for x in 0..width {
            let [r, g, b] = evaluate(row, (x as f32 + 0.5) / width as f32);
            line.extend_from_slice(&[
                linear_to_srgb8(r),
                linear_to_srgb8(g),
                linear_to_srgb8(b),
                255,
            ]);
        }
        for _ in 0..band {
            rgba8.extend_from_slice(&line);
        }
    }
    Ok(RampAtlas {
        width: spec.width,
        row_height: spec.row_height,
        names: spec.rows.iter().map(|r| r.name.clone()).collect(),
        rgba8,
    })
}

/// Reads the spec at `spec_path`, bakes it and writes the atlas to `atlas_path` (and its
/// sidecar next to it).
pub fn bake_ramp_file(
    spec_path: impl AsRef<Path>,
    atlas_path: impl AsRef<Path>,
) -> Result<RampAtlas, BakeError> {
    let atlas = bake_ramps(&RampSpec::from_file(spec_path)?)?;
    atlas.write_png(atlas_path)?;
    Ok(atlas)
}
