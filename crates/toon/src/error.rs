//! The error type of the lighting crate.

/// Why a lighting operation failed.
#[derive(Debug, thiserror::Error)]
pub enum ToonError {
    /// A Vulkan or resource operation failed.
    #[error(transparent)]
    Core(#[from] sumi_core::CoreError),
    /// A G-buffer operation failed.
    #[error(transparent)]
    GBuffer(#[from] sumi_gbuffer::error::GBufferError),
    /// A request that cannot be honoured.
    #[error("{0}")]
    Invalid(String),
}

/// Result alias of this crate.
pub type Result<T, E = ToonError> = std::result::Result<T, E>;
