//! Shader modules compiled at build time and the binding information reflected from them.
//!
//! `build.rs` of each crate that owns GLSL runs [`sumi-shader-build`], which compiles every
//! shader with shaderc and writes a Rust file of [`ShaderSource`] constants (SPIR-V plus the
//! descriptor bindings and push-constant size reflected from that SPIR-V).

use ash::vk;

/// The pipeline stage a shader module runs in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShaderStage {
    /// A vertex shader (`.vert`).
    Vertex,
    /// A fragment shader (`.frag`).
    Fragment,
    /// A compute shader (`.comp`).
    Compute,
}

impl ShaderStage {
    /// The Vulkan stage flag of this stage.
    pub fn vk(self) -> vk::ShaderStageFlags {
        match self {
            ShaderStage::Vertex => vk::ShaderStageFlags::VERTEX,
            ShaderStage::Fragment => vk::ShaderStageFlags::FRAGMENT,
            ShaderStage::Compute => vk::ShaderStageFlags::COMPUTE,
        }
    }
}

/// The kind of resource a descriptor binding holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DescriptorKind {
    /// `texture2D` etc. (`VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE`).
    SampledImage,
    /// `sampler2D` etc. (`VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER`).
    CombinedImageSampler,
    /// `sampler` (`VK_DESCRIPTOR_TYPE_SAMPLER`).
    Sampler,
    /// `image2D` etc. (`VK_DESCRIPTOR_TYPE_STORAGE_IMAGE`).
    StorageImage,
    /// `uniform` block (`VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER`).
    UniformBuffer,
    /// `buffer` block (`VK_DESCRIPTOR_TYPE_STORAGE_BUFFER`).
    StorageBuffer,
}

impl DescriptorKind {
    /// The Vulkan descriptor type of this kind.
    pub fn vk(self) -> vk::DescriptorType {
        match self {
            DescriptorKind::SampledImage => vk::DescriptorType::SAMPLED_IMAGE,
            DescriptorKind::CombinedImageSampler => vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
            DescriptorKind::Sampler => vk::DescriptorType::SAMPLER,
            DescriptorKind::StorageImage => vk::DescriptorType::STORAGE_IMAGE,
            DescriptorKind::UniformBuffer => vk::DescriptorType::UNIFORM_BUFFER,
            DescriptorKind::StorageBuffer => vk::DescriptorType::STORAGE_BUFFER,
        }
    }
}

/// One descriptor binding as reflected from a shader's SPIR-V.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ReflectedBinding {
    /// Descriptor set number (`layout(set = ...)`).
    pub set: u32,
    /// Binding number (`layout(binding = ...)`).
    pub binding: u32,
    /// What kind of descriptor it is.
    pub kind: DescriptorKind,
    /// Array size (1 for a non-array binding).
    pub count: u32,
    /// The variable name in GLSL (for error messages).
    pub name: &'static str,
}

/// A compiled shader embedded in the binary.
#[derive(Debug, Clone, Copy)]
pub struct ShaderSource {
    /// The source path relative to `glsl/`, e.g. `core/demo_gbuffer.frag`.
    pub name: &'static str,
    /// The stage it was compiled for.
    pub stage: ShaderStage,
    /// SPIR-V bytes (little-endian words).
    pub spirv: &'static [u8],
    /// Every descriptor binding the shader statically uses.
    pub bindings: &'static [ReflectedBinding],
    /// Size in bytes of the push-constant block (0 if none).
    pub push_constant_size: u32,
}
