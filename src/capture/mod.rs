//! Writing frames to disk: scene-linear OpenEXR and 8-bit PNG previews, atomically.
//!
//! Every file is written to a new temporary sibling (unique per process and per write)
//! first, synced and renamed into place, so a failed or interrupted write never leaves a
//! half-written file under the requested name, and two processes writing the same path
//! leave one of their complete files.

mod aov;
mod atomic;
mod courtesy;
pub mod cryptomatte;
mod data_window;
mod exr_header_order;
mod exr_layers;
mod exr_rle;
mod exr_stream;

pub use aov::{
    aov_layers, beauty_halves, bone_legend, downsample, gbuffer_targets, layers, linear_depth, Aov,
    Layer,
};
pub use atomic::{
    check_writable_folder, deferring_commits, write_atomically, write_pending, PendingFile,
};
pub use courtesy::yield_between_blocks;
pub use data_window::{DataWindow, Rect};
pub use exr_layers::{
    write_exr_layers, write_exr_with_halves, ExrCompression, ExrFormat, ExrHeader,
};
pub use exr_stream::{write_exr_streamed, StreamedExr};

use anyhow::{bail, Context, Result};
use std::path::Path;

/// A scene-linear RGBA image in host memory, rows top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct RgbaImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` RGBA pixels.
    pub pixels: Vec<[f32; 4]>,
}

impl RgbaImage {
    /// Decodes tightly packed `R16G16B16A16_SFLOAT` bytes.
    pub fn from_rgba16f(width: u32, height: u32, bytes: &[u8]) -> Result<RgbaImage> {
        let expected = width as usize * height as usize * 8;
        if bytes.len() != expected {
            bail!(
                "{} bytes of RGBA16F for a {width}x{height} image ({expected} expected)",
                bytes.len()
            );
        }
        let pixels = bytes
            .chunks_exact(8)
            .map(|p| {
                let c = |i: usize| half::f16::from_le_bytes([p[i * 2], p[i * 2 + 1]]).to_f32();
                [c(0), c(1), c(2), c(3)]
            })
            .collect();
        Ok(RgbaImage {
            width,
            height,
            pixels,
        })
    }
}

/// An EXR error as the error chain: an I/O error once ("No space left on device"), not
/// twice (the crate's error shows its I/O cause and also gives it as its source).
fn exr_error(e: exr::error::Error) -> anyhow::Error {
    match e {
        exr::error::Error::Io(io) => anyhow::Error::new(io),
        other => anyhow::Error::new(other),
    }
}

/// Writes `image` as a half-float RGBA OpenEXR file (scene-linear, ZIP compressed).
pub fn write_exr(path: &Path, image: &RgbaImage) -> Result<()> {
    use exr::prelude::*;
    let width = image.width as usize;
    let channels = SpecificChannels::rgba(|pos: Vec2<usize>| {
        let p = image.pixels[pos.y() * width + pos.x()];
        (
            f16::from_f32(p[0]),
            f16::from_f32(p[1]),
            f16::from_f32(p[2]),
            f16::from_f32(p[3]),
        )
    });
    let layer = Layer::new(
        (image.width as usize, image.height as usize),
        LayerAttributes::named("beauty"),
        Encoding::SMALL_LOSSLESS,
        channels,
    );
    write_atomically(path, |out| {
        exr::prelude::Image::from_layer(layer)
            .write()
            .to_buffered(out)
            .map_err(exr_error)
            .with_context(|| format!("{}: cannot write OpenEXR", path.display()))
    })
}

/// Writes 8-bit RGBA pixels as a PNG file.
pub fn write_png(path: &Path, width: u32, height: u32, rgba8: &[u8]) -> Result<()> {
    write_atomically(path, |out| {
        image::write_buffer_with_format(
            out,
            rgba8,
            width,
            height,
            image::ExtendedColorType::Rgba8,
            image::ImageFormat::Png,
        )
        .map_err(|e| match e {
            image::ImageError::IoError(io) => anyhow::Error::new(io),
            other => anyhow::Error::new(other),
        })
        .with_context(|| format!("{}: cannot write PNG", path.display()))
    })
}

/// The display transform of the PNG preview (until the post crate's GPU output transform
/// replaces it): exposure, clamp, sRGB encoding; alpha kept.
pub fn display_rgba8(pixels: &[[f32; 4]], exposure: f32) -> Vec<u8> {
    let scale = 2f32.powf(exposure);
    pixels
        .iter()
        .flat_map(|p| {
            let c = |v: f32| {
                (sumi_gbuffer::pack::srgb_encode((v * scale).clamp(0.0, 1.0)) * 255.0 + 0.5) as u8
            };
            [
                c(p[0]),
                c(p[1]),
                c(p[2]),
                (p[3].clamp(0.0, 1.0) * 255.0 + 0.5) as u8,
            ]
        })
        .collect()
}
