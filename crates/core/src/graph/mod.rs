//! The render graph: passes declare what they read and write; order, culling, usage flags,
//! layouts and barriers follow from that (see `docs/architecture.md`).

mod access;
mod aliasing;
mod arena;
mod builder;
mod compile;
mod context;
mod estimate;
mod execute;
mod handle;
mod host_readback;
mod pool;

pub use access::{Access, AccessInfo, ExternalState};
pub use builder::{
    ClearValue, ImportedImage, LoadOp, PassBuilder, PassKind, ReadbackRegion, RecordFn,
    RenderGraph, TransientImage,
};
pub use compile::{compile, Barrier, CompiledGraph, CompiledPass};
pub use context::{PassContext, StaticDescriptor, StaticResource};
pub use execute::{FrameCpuTimes, FrameOutput, GraphExecutor, PassTiming};
pub use handle::{BufferHandle, ImageHandle, ReadbackId, ResourceId};
pub use pool::TransientPool;

/// What can be wrong with a graph.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GraphError {
    /// A pass reads a transient resource before any pass wrote it.
    #[error("pass {pass:?} reads {resource:?}, which nothing wrote before")]
    ReadBeforeWrite {
        /// The reading pass.
        pass: String,
        /// The resource.
        resource: String,
    },
    /// A pass uses one resource in two ways that need different layouts.
    #[error("pass {pass:?} uses {resource:?} in two ways that need different layouts")]
    ConflictingUses {
        /// The pass.
        pass: String,
        /// The resource.
        resource: String,
    },
    /// A handle from another graph (or a stale frame) was used.
    #[error("resource #{resource} does not belong to this graph")]
    ForeignHandle {
        /// The resource index in the handle.
        resource: u32,
    },
    /// A raster pass has no attachment to take its render area from.
    #[error("raster pass {pass:?} has no attachment")]
    NoAttachments {
        /// The pass.
        pass: String,
    },
    /// An image use names a buffer.
    #[error("resource #{resource} is not an image")]
    NotAnImage {
        /// The resource index.
        resource: u32,
    },
}

#[cfg(test)]
mod failure_tests;
#[cfg(test)]
mod tests;
