//! The error type of the G-buffer crate.

use crate::scene::SceneError;
use sumi_core::CoreError;

/// Why a G-buffer operation failed.
#[derive(Debug, thiserror::Error)]
pub enum GBufferError {
    /// Loading the scene or look failed.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A Vulkan or resource operation failed.
    #[error(transparent)]
    Core(#[from] CoreError),
    /// A request that cannot be honoured (e.g. a pixel outside the image).
    #[error("{0}")]
    Invalid(String),
}

/// Result alias of this crate.
pub type Result<T, E = GBufferError> = std::result::Result<T, E>;
