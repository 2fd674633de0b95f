//! The `<atlas stem>.rows.toml` sidecar: the row names of a ramp atlas, in order.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::BakeError;

/// The content of a ramp atlas's sidecar file:
///
/// ```toml
/// width = 256
/// row_height = 4
/// rows = ["skin", "hair"]
/// ```
///
/// Row `i` of the atlas is the band of texels `i * row_height .. (i + 1) * row_height`
/// from the top; a look file that names a row finds its index as the name's position in
/// `rows`, and `rows.len()` is the row count.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RampRows {
    /// Texels per row.
    pub width: u32,
    /// Texel height of each row band.
    pub row_height: u32,
    /// The row names, top to bottom.
    pub rows: Vec<String>,
}

impl RampRows {
    /// Reads a sidecar file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, BakeError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| BakeError::io(path, e))?;
        toml::from_str(&text).map_err(|e| BakeError::RampParse {
            file: path.display().to_string(),
            message: e.to_string().trim_end().to_owned(),
        })
    }

    /// The sidecar as TOML text.
    pub fn to_toml_string(&self) -> String {
        // Serialising three plain fields cannot fail.
        let body = toml::to_string(self).unwrap_or_default();
        format!("# Row names of the ramp atlas, top to bottom (written by sumi-bake).\n{body}")
    }

    /// The index of the row called `name`.
    pub fn row_index(&self, name: &str) -> Option<usize> {
        self.rows.iter().position(|r| r == name)
    }
}

/// The sidecar path of an atlas image: the extension replaced by `rows.toml`
/// (`ramps.png` -> `ramps.rows.toml`).
pub fn sidecar_path(atlas: impl AsRef<Path>) -> PathBuf {
    atlas.as_ref().with_extension("rows.toml")
}
