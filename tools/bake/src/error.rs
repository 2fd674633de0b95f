//! The error type of the bakers.

use std::io;
use std::path::PathBuf;

/// Why a bake failed. Every variant that concerns an input names it (a path, or the name a
/// caller gave an in-memory input).
#[derive(Debug, thiserror::Error)]
pub enum BakeError {
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file involved.
        path: PathBuf,
        /// The underlying error.
        source: io::Error,
    },
    /// An image could not be decoded or encoded.
    #[error("{}: {source}", path.display())]
    Image {
        /// The image file involved.
        path: PathBuf,
        /// The underlying error.
        source: image::ImageError,
    },
    /// The face-map baker needs at least two masks.
    #[error("the face-map baker needs at least 2 lit masks, got {count}")]
    TooFewMasks {
        /// How many masks were given.
        count: usize,
    },
    /// A mask has no texels (zero width or height).
    #[error("{name}: the mask is empty ({width}x{height})")]
    EmptyMask {
        /// The mask's name (its path when loaded from a file).
        name: String,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
    },
    /// A mask's size differs from the first mask's.
    #[error(
        "{name}: the mask is {width}x{height} but {first} is {expected_width}x{expected_height}; \
         all masks must have the same size"
    )]
    MaskSizeMismatch {
        /// The offending mask's name (its path when loaded from a file).
        name: String,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// The first mask's name, whose size is the reference.
        first: String,
        /// The first mask's width.
        expected_width: u32,
        /// The first mask's height.
        expected_height: u32,
    },
    /// An in-memory mask plane's length does not match its stated size.
    #[error("{name}: {width}x{height} needs {expected} texels, got {found}")]
    PlaneLength {
        /// The mask's name.
        name: String,
        /// The stated width.
        width: u32,
        /// The stated height.
        height: u32,
        /// `width * height`.
        expected: usize,
        /// The length actually given.
        found: usize,
    },
    /// An image could not be encoded in memory (no file involved).
    #[error("{name}: encoding the PNG failed: {source}")]
    Encode {
        /// What was being encoded.
        name: String,
        /// The underlying error.
        source: image::ImageError,
    },
    /// A mesh given to a mesh baker (or the head proxy that goes with it) is invalid: counts
    /// that do not match, an index out of range, a number that is not finite, or a mesh
    /// that covers no texel. The message names the field and the element.
    #[error("{name}: {message}")]
    Mesh {
        /// The input: "face mesh", "hair mesh" or "head proxy".
        name: String,
        /// What is wrong.
        message: String,
    },
    /// A baker option is out of range.
    #[error("invalid option: {0}")]
    InvalidOptions(String),
    /// A ramp TOML file could not be parsed (bad syntax, an unknown key, a wrong type, a bad
    /// colour string). The message carries the line and column.
    #[error("{file}: {message}")]
    RampParse {
        /// The file (or the name given to an in-memory string).
        file: String,
        /// The parser's message.
        message: String,
    },
    /// A ramp spec parsed but breaks a rule (stops out of order or outside 0..1, no rows, a
    /// row without stops, a duplicate row name, a bad size or feather).
    #[error("{file}: {message}")]
    RampInvalid {
        /// The file (or the name given to an in-memory spec).
        file: String,
        /// What is wrong, naming the row and stop.
        message: String,
    },
}

impl BakeError {
    pub(crate) fn mesh(name: &str, message: impl Into<String>) -> Self {
        Self::Mesh {
            name: name.to_owned(),
            message: message.into(),
        }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, source: io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}
