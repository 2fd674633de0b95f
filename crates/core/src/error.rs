//! The error type of `sumi-core`.

use ash::vk;

/// Everything that can go wrong in the Vulkan core and the render graph.
#[derive(Debug, thiserror::Error)]
pub enum CoreError {
    /// The Vulkan loader (`libvulkan.so.1`) could not be loaded.
    #[error("cannot load the Vulkan loader (is libvulkan1 installed?): {0}")]
    Loader(String),
    /// No physical device offers what sumi needs.
    #[error("no usable Vulkan device: {0}")]
    NoDevice(String),
    /// A device was forced (env var or option) but none matches.
    #[error("no Vulkan device matches {wanted:?}; available: {available}")]
    ForcedDeviceMissing {
        /// The requested name fragment or index.
        wanted: String,
        /// The devices that exist, comma separated.
        available: String,
    },
    /// A Vulkan call failed.
    #[error("{call} failed: {result}")]
    Vulkan {
        /// The Vulkan function that failed.
        call: &'static str,
        /// The result code it returned.
        result: vk::Result,
    },
    /// gpu-allocator could not allocate or free memory.
    #[error("memory allocation for {name:?} failed: {reason}")]
    Allocation {
        /// The debug name of the resource.
        name: String,
        /// gpu-allocator's message.
        reason: String,
    },
    /// A pipeline's declared bindings do not match what its shaders use.
    #[error("pipeline {pipeline:?}: {problem}")]
    BindingMismatch {
        /// The pipeline's debug name.
        pipeline: String,
        /// What does not match.
        problem: String,
    },
    /// A shader module's SPIR-V is malformed.
    #[error("shader {name}: {reason}")]
    Shader {
        /// The shader's source name.
        name: String,
        /// Why it is unusable.
        reason: String,
    },
    /// The render graph is inconsistent.
    #[error("render graph: {0}")]
    Graph(#[from] crate::graph::GraphError),
    /// A request that the API does not support (bad size, format, range...).
    #[error("invalid request: {0}")]
    Invalid(String),
    /// An error of a named resource or pass (`image "gbuffer color" (1920x1080 ...)`,
    /// `pass "base pass"`, `the frame's submission`).
    #[error("{what}: {inner}")]
    Within {
        /// The resource, pass or step that failed.
        what: String,
        /// What went wrong there.
        inner: Box<CoreError>,
    },
}

impl CoreError {
    /// This error, said to have happened in `what` (a resource or pass).
    pub fn within(self, what: impl Into<String>) -> CoreError {
        CoreError::Within {
            what: what.into(),
            inner: Box::new(self),
        }
    }

    /// The Vulkan result behind this error, if a Vulkan call failed.
    pub fn vk_result(&self) -> Option<vk::Result> {
        match self {
            CoreError::Vulkan { result, .. } => Some(*result),
            CoreError::Within { inner, .. } => inner.vk_result(),
            _ => None,
        }
    }
}

/// Result alias for `sumi-core`.
pub type Result<T, E = CoreError> = std::result::Result<T, E>;

/// Adds the name of the failing Vulkan call to an `ash` result.
pub(crate) trait VkContext<T> {
    /// Maps a `vk::Result` error to [`CoreError::Vulkan`] naming `call`.
    fn vk(self, call: &'static str) -> Result<T>;
}

impl<T> VkContext<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T> {
        self.map_err(|result| CoreError::Vulkan { call, result })
    }
}
