//! `sumi-core`: the Vulkan device, memory, resources, shaders, pipelines and the render graph
//! that the rest of sumi builds on.
#![warn(missing_docs)]

pub mod budget;
pub mod buffer;
pub mod demo;
pub mod device;
pub mod error;
pub mod format;
pub mod gpu_struct;
pub mod graph;
pub mod image;
mod instance;
mod memory_block;
pub mod mip_chain;
pub mod mipmap;
pub mod physical;
pub mod pipeline;
pub mod sampler;
pub mod shader;
pub mod sync;
pub mod validation;

/// The shaders of this crate, compiled from `glsl/core` at build time.
pub mod shaders {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

pub use ash;
pub use ash::vk;
pub use budget::{check_budget, BudgetError, MemoryEstimate, MemoryLimits};
pub use buffer::{Buffer, BufferDesc, MemoryLocation};
pub use device::{Device, DeviceOptions, ExternalDevice};
pub use error::{CoreError, Result};
pub use image::{Image, ImageDesc};
pub use pipeline::{BindingDecl, BlendMode, GraphicsPipelineDesc, LazyPipeline, Pipeline};
pub use sampler::{Sampler, SamplerDesc};
pub use shader::{DescriptorKind, ShaderSource, ShaderStage};
