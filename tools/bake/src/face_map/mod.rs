//! The face shadow map baker: a threshold map built from N hand-painted lit masks.
//!
//! # Conventions
//!
//! - The light sweeps from sweep position 0 to 1. Mask `i` of `N` is the face's lit region
//!   with the light at position `s_i` ([`FaceMapOptions::sweep_positions`], by default
//!   `i / (N - 1)`): mask 0 is lit the least, mask `N - 1` the most, and each mask's lit
//!   region should contain the previous one's.
//! - Each baked texel holds `v` in `0..=1`: **the sweep position at which the texel becomes
//!   lit**. Texels lit in mask 0 read 0, texels lit in no mask read 1, a texel lit from mask
//!   `i + 1` on reads between `s_i` and `s_{i+1}`, following the boundary as it sweeps from
//!   mask `i`'s edge to mask `i + 1`'s. The shader lights a texel when `v <= sweep` (see
//!   [`face_lit_amount`]); texels that must never be lit belong in the shadow mask
//!   (feature 4's `shadowMask`), since `v = 1` is lit at the very end of the sweep.
//!
//! # Method
//!
//! The standard one: every mask's signed distance field `sdf_i` ([`signed_distance_field`]:
//! positive on lit texels, exact Euclidean distances, the edge half-way between texel
//! centres) is computed, the fields are resampled to the output size (bilinear), and at each
//! texel the field is interpolated linearly in the sweep between consecutive masks. The
//! texel is lit where the interpolated field is positive, and
//!
//! `v = sum over pairs of (s_{i+1} - s_i) * (the part of [s_i, s_{i+1}] where it is unlit)`.
//!
//! For a texel unlit in mask `i` and lit in `i + 1` the field crosses zero at
//! `t = d_i / (d_i + d_{i+1})`, where `d_i = -sdf_i` is its distance to mask `i`'s lit region
//! and `d_{i+1} = sdf_{i+1}` its distance to mask `i + 1`'s unlit region, so
//! `v = lerp(s_i, s_{i+1}, d_i / (d_i + d_{i+1}))`: the classic formula. With monotone masks
//! `v` is exactly the sweep position at which the texel becomes lit. With non-monotone masks
//! (a texel lit in mask `i` but not in `i + 1`) it is the total length of the sweep during
//! which the texel is unlit, so the texel is still lit for the right share of the sweep; such
//! texels are counted per pair in [`FaceMapReport::non_monotone`].
//!
//! An optional Gaussian blur ([`FaceMapOptions::blur_sigma`]) smooths the final map.

mod blur;
mod resample;
mod shading;

use std::path::Path;

use image::{ImageBuffer, Luma};

pub use crate::edt::{distance_transform, signed_distance_field};
pub use crate::mask::{load_masks, Mask};
pub use shading::{face_light, face_lit_amount, FaceLight};

use crate::atomic::write_atomically;
use crate::BakeError;
use resample::Plane;

/// The largest output side accepted.
pub const MAX_SIZE: u32 = 16384;

/// Stand-in for the infinite distances of an all-lit or all-unlit mask: large enough that
/// the blend formula gives 0 or 1 to f32 precision, small enough that bilinear weights and
/// sums stay finite.
const FAR: f32 = 1.0e30;

/// Options of [`bake_face_map`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaceMapOptions {
    /// The output size `(width, height)`; `None` keeps the masks' size. Another size
    /// resamples the masks' signed distance fields bilinearly (centres aligned), which
    /// gives smooth edges when upsampling.
    pub size: Option<(u32, u32)>,
    /// The standard deviation, in output texels, of a Gaussian blur applied to the final
    /// map (radius `ceil(3 sigma)`, mirrored edges, the mean is kept); 0 for none.
    pub blur_sigma: f32,
    /// The sweep position of each mask, strictly increasing from 0 (mask 0) to 1 (the last
    /// mask); `None` spaces them evenly, `i / (N - 1)`.
    pub sweep_positions: Option<Vec<f32>>,
}

/// What the baker noticed about its input.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct FaceMapReport {
    /// For each consecutive pair `(i, i + 1)`, the number of texels lit in mask `i` but not in
    /// mask `i + 1` (at the masks' resolution). All zero for monotone masks.
    pub non_monotone: Vec<usize>,
}

impl FaceMapReport {
    /// The total number of non-monotone texels over all pairs.
    pub fn non_monotone_total(&self) -> usize {
        self.non_monotone.iter().sum()
    }

    /// Whether every mask's lit region contains the previous one's.
    pub fn is_monotone(&self) -> bool {
        self.non_monotone_total() == 0
    }
}

/// A baked face shadow map.
#[derive(Clone, Debug, PartialEq)]
pub struct FaceMap {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Row-major values in `0..=1`, `y = 0` the top row: the sweep position at which each
    /// texel becomes lit (see the [module docs](self)).
    pub values: Vec<f32>,
    /// What the baker noticed about the masks.
    pub report: FaceMapReport,
}

impl FaceMap {
    /// The value at `(x, y)`; `None` outside the map.
    pub fn get(&self, x: u32, y: u32) -> Option<f32> {
        (x < self.width && y < self.height)
            .then(|| self.values[y as usize * self.width as usize + x as usize])
    }

    /// The map as a 16-bit grayscale image: `round(v * 65535)`.
    ///
    /// # Panics
    ///
    /// If `values` does not hold `width * height` texels, which only happens when the
    /// fields were edited by hand.
    pub fn to_image16(&self) -> ImageBuffer<Luma<u16>, Vec<u16>> {
        let raw = self
            .values
            .iter()
            .map(|&v| (v.clamp(0.0, 1.0) * 65535.0).round() as u16)
            .collect();
        ImageBuffer::from_raw(self.width, self.height, raw)
            .expect("values hold width * height texels")
    }

    /// The map encoded as a 16-bit grayscale PNG (see [`to_image16`](Self::to_image16)), in
    /// memory: the bytes [`to_png16`](Self::to_png16) writes, for a caller that caches them.
    pub fn to_png16_bytes(&self) -> Result<Vec<u8>, BakeError> {
        crate::png::png_bytes(
            image::DynamicImage::ImageLuma16(self.to_image16()),
            "face map",
        )
    }

    /// Writes the map as a 16-bit grayscale PNG (see [`to_image16`](Self::to_image16)),
    /// atomically: a temporary file in the same folder, renamed over `path`.
    pub fn to_png16(&self, path: impl AsRef<Path>) -> Result<(), BakeError> {
        let path = path.as_ref();
        let image = self.to_image16();
        write_atomically(path, |out| {
            image
                .write_to(out, image::ImageFormat::Png)
                .map_err(|source| BakeError::Image {
                    path: path.to_path_buf(),
                    source,
                })
        })
    }
}

/// Loads the masks at `paths` ([`load_masks`]) and bakes them ([`bake_face_map`]).
pub fn bake_face_map_files<P: AsRef<Path>>(
    paths: &[P],
    opts: &FaceMapOptions,
) -> Result<FaceMap, BakeError> {
    bake_face_map(&load_masks(paths)?, opts)
}

/// Bakes a face shadow map from `masks`, ordered from the least lit (sweep position 0) to
/// the most lit (sweep position 1). See the [module docs](self) for the method and the
/// meaning of the values.
///
/// Errors: fewer than 2 masks, an empty mask, a mask whose size differs from the first's
/// (naming it), or invalid options.
pub fn bake_face_map(masks: &[Mask], opts: &FaceMapOptions) -> Result<FaceMap, BakeError> {
    let (width, height) = check_masks(masks)?;
    let positions = sweep_positions(masks.len(), opts)?;
    let (out_w, out_h) = output_size(opts, width, height)?;
    if !(opts.blur_sigma.is_finite() && opts.blur_sigma >= 0.0) {
        return Err(BakeError::InvalidOptions(format!(
            "blur sigma must be a finite number >= 0, got {}",
            opts.blur_sigma
        )));
    }

    let report = FaceMapReport {
        non_monotone: masks
            .windows(2)
            .map(|pair| {
                let (a, b) = (pair[0].lit(), pair[1].lit());
                a.iter().zip(b).filter(|&(&a, &b)| a && !b).count()
            })
            .collect(),
    };

    let field = |mask: &Mask| {
        let values = signed_distance_field(mask)
            .into_iter()
            .map(|d| d.clamp(-FAR, FAR))
            .collect();
        Plane {
            width: width as usize,
            height: height as usize,
            values,
        }
        .resized(out_w as usize, out_h as usize)
    };

    let mut values = vec![0.0f32; out_w as usize * out_h as usize];
    let mut prev = field(&masks[0]);
    for (i, mask) in masks.iter().enumerate().skip(1) {
        let next = field(mask);
        let span = positions[i] - positions[i - 1];
        for ((v, &a), &b) in values.iter_mut().zip(&prev.values).zip(&next.values) {
            *v += span * unlit_share(a, b);
        }
        prev = next;
    }

    let mut plane = Plane {
        width: out_w as usize,
        height: out_h as usize,
        values,
    };
    blur::gaussian_blur(&mut plane, opts.blur_sigma);
    for v in &mut plane.values {
        *v = v.clamp(0.0, 1.0);
    }
    Ok(FaceMap {
        width: out_w,
        height: out_h,
        values: plane.values,
        report,
    })
}

/// The share of a pair's sweep interval during which a texel is unlit, when its signed
/// distance goes linearly from `a` (at the pair's first mask) to `b` (at the second) and
/// the texel is lit where it is positive.
fn unlit_share(a: f32, b: f32) -> f32 {
    match (a > 0.0, b > 0.0) {
        (true, true) => 0.0,
        (false, false) => 1.0,
        // Unlit, then lit from the crossing on.
        (false, true) => (a / (a - b)).clamp(0.0, 1.0),
        // Lit, then unlit from the crossing on.
        (true, false) => (1.0 - a / (a - b)).clamp(0.0, 1.0),
    }
}

fn check_masks(masks: &[Mask]) -> Result<(u32, u32), BakeError> {
    let first = match masks {
        [first, _, ..] => first,
        _ => return Err(BakeError::TooFewMasks { count: masks.len() }),
    };
    let (width, height) = (first.width(), first.height());
    for mask in masks {
        if mask.width() == 0 || mask.height() == 0 {
            return Err(BakeError::EmptyMask {
                name: mask.name().to_owned(),
                width: mask.width(),
                height: mask.height(),
            });
        }
        if (mask.width(), mask.height()) != (width, height) {
            return Err(BakeError::MaskSizeMismatch {
                name: mask.name().to_owned(),
                width: mask.width(),
                height: mask.height(),
                first: first.name().to_owned(),
                expected_width: width,
                expected_height: height,
            });
        }
    }
    Ok((width, height))
}

fn sweep_positions(count: usize, opts: &FaceMapOptions) -> Result<Vec<f32>, BakeError> {
    let Some(positions) = &opts.sweep_positions else {
        return Ok((0..count).map(|i| i as f32 / (count - 1) as f32).collect());
    };
    let bad = |why: &str| {
        Err(BakeError::InvalidOptions(format!(
            "sweep positions {positions:?}: {why}"
        )))
    };
    if positions.len() != count {
        return bad(&format!("need one per mask ({count})"));
    }
    if positions.first() != Some(&0.0) || positions.last() != Some(&1.0) {
        return bad("must start at 0 and end at 1");
    }
    if positions
        .windows(2)
        .any(|w| w[0].partial_cmp(&w[1]) != Some(std::cmp::Ordering::Less))
    {
        return bad("must be strictly increasing");
    }
    Ok(positions.clone())
}

fn output_size(opts: &FaceMapOptions, width: u32, height: u32) -> Result<(u32, u32), BakeError> {
    let (w, h) = opts.size.unwrap_or((width, height));
    if w == 0 || h == 0 || w > MAX_SIZE || h > MAX_SIZE {
        return Err(BakeError::InvalidOptions(format!(
            "output size {w}x{h}: each side must be 1..={MAX_SIZE}"
        )));
    }
    Ok((w, h))
}
