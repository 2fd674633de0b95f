//! Errors of motion input: pose files and expression names.

use std::path::PathBuf;

/// Why a pose file or an expression request could not be used.
#[derive(Debug, thiserror::Error)]
pub enum MotionError {
    /// The pose file could not be read.
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The pose file is wrong (syntax, unknown key, bad number...).
    #[error("{}: {problem}", path.display())]
    PoseFile {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the key.
        problem: String,
    },
    /// An expression name the avatar does not have.
    #[error("unknown expression {name:?}; the avatar has: {}", available.join(", "))]
    UnknownExpression {
        /// The name asked for.
        name: String,
        /// The avatar's expression names (VRM 1.0 keys).
        available: Vec<String>,
    },
    /// Expressions were asked of a scene that is not a VRM avatar.
    #[error("{}: not a VRM avatar, so it has no expressions", path.display())]
    NotAnAvatar {
        /// The scene's file.
        path: PathBuf,
    },
}
