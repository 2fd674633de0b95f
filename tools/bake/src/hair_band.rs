//! The angel-ring highlight mask baked from the hair meshes.
//!
//! The "angel ring" of anime hair is a bright band that circles the head at a fixed
//! latitude. This baker marks it in the hair's UV space: every texel a hair triangle covers
//! gets the band's profile at the polar angle `theta` of its position `p` seen from the
//! head's centre, `theta = angle between p - proxy.centre and +y` (0 at the crown, 90° at
//! the equator), so the band follows the head's latitude whatever the UV layout.
//!
//! The profile ([`HairBandOptions::value_at`]) is 1 within `band_half_width_deg` of
//! `band_centre_deg` and falls to 0 over `feather_deg` outside, along a smoothstep. The texels
//! no triangle covers take the value of the nearest covered texel (as in the
//! [face-mesh baker](crate::face_mesh)), so bilinear sampling across UV seams does not
//! bleed. Rasterisation and the UV convention (`v = 0` the top row; UVs outside `0..=1`
//! skipped, not wrapped) are those of the face-mesh baker.

use std::path::Path;

use image::{DynamicImage, GrayImage};

pub use crate::head_mesh::{HeadProxy, HeadSpaceMesh};

use crate::gutter::Gutter;
use crate::head_mesh::{check_mesh, dvec};
use crate::mask::Mask;
use crate::png::{png_bytes, write_png};
use crate::uv_raster::{rasterise, MAX_SIZE};
use crate::BakeError;

/// The mesh's name in error messages.
const HAIR: &str = "hair mesh";

/// Options of [`bake_hair_band`].
#[derive(Clone, Debug, PartialEq)]
pub struct HairBandOptions {
    /// The mask's side in texels (the mask is square), `1..=4096`; default 512.
    pub size: u32,
    /// The polar angle from up (`+y`) of the band's centre, degrees, `0..=180`; default 38.
    pub band_centre_deg: f32,
    /// Half the width of the band's fully bright part, degrees, `>= 0`; default 9.
    pub band_half_width_deg: f32,
    /// The width of the smooth falloff on either side of the band, degrees, `>= 0`
    /// (0 for a hard edge); default 4.
    pub feather_deg: f32,
}

impl Default for HairBandOptions {
    fn default() -> Self {
        Self {
            size: 512,
            band_centre_deg: 38.0,
            band_half_width_deg: 9.0,
            feather_deg: 4.0,
        }
    }
}

impl HairBandOptions {
    /// The band's profile at the polar angle `theta_deg` (degrees from up): with
    /// `d = |theta - band_centre| - band_half_width`, 1 where `d <= 0`, else
    /// `1 - smoothstep(0, feather, d)` (0 where `d >= feather`, or anywhere outside when the
    /// feather is 0).
    pub fn value_at(&self, theta_deg: f32) -> f32 {
        let d = (theta_deg - self.band_centre_deg).abs() - self.band_half_width_deg;
        if d <= 0.0 {
            return 1.0;
        }
        if d >= self.feather_deg {
            return 0.0;
        }
        let t = d / self.feather_deg;
        1.0 - t * t * (3.0 - 2.0 * t)
    }

    fn check(&self) -> Result<(), BakeError> {
        let bad = |message: String| Err(BakeError::InvalidOptions(message));
        if self.size == 0 || self.size > MAX_SIZE {
            return bad(format!(
                "size {}: the hair band's side must be 1..={MAX_SIZE}",
                self.size
            ));
        }
        if !(self.band_centre_deg.is_finite() && (0.0..=180.0).contains(&self.band_centre_deg)) {
            return bad(format!(
                "band_centre_deg {}: must be a number of degrees in 0..=180",
                self.band_centre_deg
            ));
        }
        for (name, value) in [
            ("band_half_width_deg", self.band_half_width_deg),
            ("feather_deg", self.feather_deg),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return bad(format!("{name} {value}: must be a finite number >= 0"));
            }
        }
        Ok(())
    }
}

/// A baked highlight band mask.
#[derive(Clone, Debug, PartialEq)]
pub struct HairBand {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Row-major values in `0..=1`, `y = 0` the top row (`v = 0`): 1 on the band.
    pub values: Vec<f32>,
    /// Texels covered by a hair triangle (the rest is gutter, filled from them).
    pub covered_texels: usize,
}

impl HairBand {
    /// The mask as an 8-bit grayscale image, `round(value * 255)`, linear (not sRGB).
    ///
    /// # Panics
    ///
    /// If `values` does not hold `width * height` texels, which only happens when the
    /// fields were edited by hand.
    pub fn to_image8(&self) -> GrayImage {
        let raw = self
            .values
            .iter()
            .map(|&v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
            .collect();
        GrayImage::from_raw(self.width, self.height, raw).expect("values hold width * height")
    }

    /// The mask encoded as an 8-bit grayscale PNG (see [`to_image8`](Self::to_image8)), in
    /// memory: the bytes [`to_png`](Self::to_png) writes, for a caller that caches them.
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, BakeError> {
        png_bytes(DynamicImage::ImageLuma8(self.to_image8()), "hair band")
    }

    /// Writes the mask as an 8-bit grayscale PNG (see [`to_image8`](Self::to_image8)),
    /// atomically: a temporary file in the same folder, renamed over `path`.
    pub fn to_png(&self, path: impl AsRef<Path>) -> Result<(), BakeError> {
        write_png(DynamicImage::ImageLuma8(self.to_image8()), path.as_ref())
    }
}

/// Bakes the highlight band of the hair `mesh` around `proxy`'s centre (the radii are
/// checked but not used). See the [module docs](self).
///
/// Errors ([`BakeError::Mesh`] or [`BakeError::InvalidOptions`], naming the field): those
/// of [`bake_face_from_mesh`](crate::face_mesh::bake_face_from_mesh) (normals or uvs not one
/// per position, bad index count or index, a number that is not finite, a bad proxy, a mesh
/// that covers no texel), and options out of range.
pub fn bake_hair_band(
    mesh: &HeadSpaceMesh,
    proxy: &HeadProxy,
    opts: &HairBandOptions,
) -> Result<HairBand, BakeError> {
    opts.check()?;
    check_mesh(mesh, HAIR)?;
    proxy.check()?;
    let size = opts.size;
    let centre = dvec(proxy.centre);
    let raster = rasterise(&mesh.uvs, &mesh.indices, size, |hit| {
        let d = hit.interpolate(&mesh.positions) - centre;
        // atan2 is exact near the poles, where acos is not; a texel at the centre itself
        // counts as at the crown.
        let theta = d.x.hypot(d.z).atan2(d.y).to_degrees();
        opts.value_at(theta as f32)
    });
    let covered = raster.texels.iter().map(Option::is_some).collect();
    let coverage = Mask::new(size, size, covered, "hair mesh coverage")?;
    let gutter = Gutter::new(&coverage).ok_or_else(|| {
        BakeError::mesh(
            HAIR,
            format!(
                "covers no texel of the {size}x{size} mask ({} triangles; \
                 are its uvs inside 0..1?)",
                mesh.indices.len() / 3
            ),
        )
    })?;
    let mut values: Vec<f32> = raster.texels.iter().map(|v| v.unwrap_or(0.0)).collect();
    gutter.fill(&mut values);
    Ok(HairBand {
        width: size,
        height: size,
        values,
        covered_texels: raster.covered,
    })
}
