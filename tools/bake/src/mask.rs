//! Binary masks: the lit masks the face-map baker reads.

use std::path::Path;

use image::GrayImage;

use crate::BakeError;

/// A binary image: each texel is lit (inside) or unlit (outside). Row-major, `y = 0` is the
/// top row, as in the image files.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mask {
    width: u32,
    height: u32,
    lit: Vec<bool>,
    name: String,
}

impl Mask {
    /// A mask from a row-major plane of lit flags. `name` is used in error messages.
    pub fn new(
        width: u32,
        height: u32,
        lit: Vec<bool>,
        name: impl Into<String>,
    ) -> Result<Self, BakeError> {
        let name = name.into();
        let expected = width as usize * height as usize;
        if lit.len() != expected {
            return Err(BakeError::PlaneLength {
                name,
                width,
                height,
                expected,
                found: lit.len(),
            });
        }
        Ok(Self {
            width,
            height,
            lit,
            name,
        })
    }

    /// A mask from a function of the texel coordinates.
    pub fn from_fn(
        width: u32,
        height: u32,
        name: impl Into<String>,
        mut lit: impl FnMut(u32, u32) -> bool,
    ) -> Self {
        let mut plane = Vec::with_capacity(width as usize * height as usize);
        for y in 0..height {
            for x in 0..width {
                plane.push(lit(x, y));
            }
        }
        Self {
            width,
            height,
            lit: plane,
            name: name.into(),
        }
    }

    /// A mask from an 8-bit grayscale image: lit where the value is at least 0.5 (128 of
    /// 255).
    pub fn from_gray(image: &GrayImage, name: impl Into<String>) -> Self {
        let lit = image.as_raw().iter().map(|&v| v >= 128).collect();
        Self {
            width: image.width(),
            height: image.height(),
            lit,
            name: name.into(),
        }
    }

    /// A mask from a row-major plane of values in 0..1: lit where the value is at least 0.5.
    pub fn from_plane(
        width: u32,
        height: u32,
        values: &[f32],
        name: impl Into<String>,
    ) -> Result<Self, BakeError> {
        Self::new(
            width,
            height,
            values.iter().map(|&v| v >= 0.5).collect(),
            name,
        )
    }

    /// Loads a mask from an image file (PNG or JPEG, any channel layout or bit depth).
    ///
    /// The image is converted to luminance with alpha; a texel is lit where
    /// `luminance * alpha >= 0.5`, i.e. the image is composited over black first, so a mask
    /// painted white on a transparent layer works as well as one painted on black. The
    /// mask's name is the path.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, BakeError> {
        let path = path.as_ref();
        let image = image::open(path).map_err(|source| BakeError::Image {
            path: path.to_path_buf(),
            source,
        })?;
        let la = image.to_luma_alpha16();
        let lit = la
            .pixels()
            .map(|p| {
                let [l, a] = p.0;
                // l * a >= 0.5 * 65535^2, exactly, in integers.
                2 * u64::from(l) * u64::from(a) >= 65535 * 65535
            })
            .collect();
        Ok(Self {
            width: la.width(),
            height: la.height(),
            lit,
            name: path.display().to_string(),
        })
    }

    /// The width in texels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// The height in texels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The name used in error messages (the path for a loaded mask).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The row-major lit flags.
    pub fn lit(&self) -> &[bool] {
        &self.lit
    }

    /// Whether the texel at `(x, y)` is lit; `false` outside the mask.
    pub fn is_lit(&self, x: u32, y: u32) -> bool {
        x < self.width && y < self.height && self.lit[y as usize * self.width as usize + x as usize]
    }

    /// How many texels are lit.
    pub fn lit_count(&self) -> usize {
        self.lit.iter().filter(|&&l| l).count()
    }

    /// The complement: lit where this mask is unlit.
    pub fn inverted(&self) -> Self {
        Self {
            width: self.width,
            height: self.height,
            lit: self.lit.iter().map(|&l| !l).collect(),
            name: self.name.clone(),
        }
    }
}

/// Loads lit masks from image files, in the given order (see [`Mask::load`]). A file that
/// cannot be read or decoded is named in the error. Sizes are checked by the baker.
pub fn load_masks<P: AsRef<Path>>(paths: &[P]) -> Result<Vec<Mask>, BakeError> {
    paths.iter().map(Mask::load).collect()
}
