//! Errors of scene loading: each names the file and the problem.

use std::path::PathBuf;

/// Why a scene or look file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid glTF/GLB (JSON syntax, GLB framing, schema validation).
    #[error("{}: not a valid glTF file: {problem}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// The file is valid glTF but its content is unusable (bad range, index, mode...).
    #[error("{}: {problem}", path.display())]
    Content {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the glTF object (e.g. "mesh 2 primitive 0: ...").
        problem: String,
    },
    /// A URI points outside the model's folder or is not a relative file path.
    #[error("{}: URI {uri:?} is not allowed: {problem}", path.display())]
    Uri {
        /// The file that holds the URI.
        path: PathBuf,
        /// The URI as written.
        uri: String,
        /// Why it is refused.
        problem: String,
    },
    /// A size cap of [`super::Limits`] was exceeded.
    #[error("{}: too large: {problem}", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Which cap and by how much.
        problem: String,
    },
    /// An image could not be decoded.
    #[error("{}: {what}: {problem}", path.display())]
    Image {
        /// The file that holds or names the image.
        path: PathBuf,
        /// Which image ("image 3 (face.png)").
        what: String,
        /// The decoder's message.
        problem: String,
    },
    /// The look file is wrong (syntax, unknown key, a glob matching nothing...).
    #[error("{}: {problem}", path.display())]
    Look {
        /// The look file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
}
