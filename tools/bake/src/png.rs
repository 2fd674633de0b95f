//! PNG encoding into memory and into files (written atomically).

use std::io::{Cursor, Write};
use std::path::Path;

use image::{DynamicImage, ImageFormat};

use crate::atomic::write_atomically;
use crate::BakeError;

/// `image` encoded as a PNG; `name` says what it is in the error.
pub(crate) fn png_bytes(image: DynamicImage, name: &str) -> Result<Vec<u8>, BakeError> {
    let mut out = Cursor::new(Vec::new());
    image
        .write_to(&mut out, ImageFormat::Png)
        .map_err(|source| BakeError::Encode {
            name: name.to_owned(),
            source,
        })?;
    Ok(out.into_inner())
}

/// Writes `image` as a PNG to `path`, atomically (a temporary file in the same folder,
/// renamed over `path`).
pub(crate) fn write_png(image: DynamicImage, path: &Path) -> Result<(), BakeError> {
    let mut out = Cursor::new(Vec::new());
    image
        .write_to(&mut out, ImageFormat::Png)
        .map_err(|source| BakeError::Image {
            path: path.to_path_buf(),
            source,
        })?;
    let bytes = out.into_inner();
    write_atomically(path, |file| {
        file.write_all(&bytes).map_err(|e| BakeError::io(path, e))
    })
}
