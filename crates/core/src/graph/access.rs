//! The closed set of ways a pass may use a resource, and what each implies for Vulkan.

use ash::vk;

/// How a pass uses a resource. Stages, access masks, layouts and usage flags are derived
/// from this, never written in a pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Access {
    /// Written as a colour attachment.
    ColorAttachment,
    /// Loaded and written as a colour attachment (`LoadOp::Load`).
    ColorAttachmentLoad,
    /// Depth/stencil attachment, tested and written.
    DepthAttachment,
    /// Depth/stencil attachment, tested and written on top of earlier content (`LoadOp::Load`).
    DepthAttachmentLoad,
    /// Depth/stencil attachment, tested only (read-only layout).
    DepthAttachmentReadOnly,
    /// Sampled in a vertex shader.
    SampledVertex,
    /// Sampled in a fragment shader.
    SampledFragment,
    /// Sampled in a compute shader.
    SampledCompute,
    /// Storage image / buffer read in a compute shader.
    StorageReadCompute,
    /// Storage image / buffer written (not read) in a compute shader.
    StorageWriteCompute,
    /// Storage image / buffer read and written in a compute shader.
    StorageReadWriteCompute,
    /// Storage image / buffer read in a fragment shader.
    StorageReadFragment,
    /// Uniform buffer read by vertex and fragment shaders.
    UniformGraphics,
    /// Uniform buffer read by a compute shader.
    UniformCompute,
    /// Storage buffer read by vertex and fragment shaders.
    StorageBufferGraphics,
    /// Vertex buffer.
    VertexBuffer,
    /// Index buffer.
    IndexBuffer,
    /// Copy source.
    TransferSrc,
    /// Copy destination.
    TransferDst,
    /// Read by the host after the frame, in place (a linear image in host-visible memory).
    HostRead,
}

/// What an [`Access`] means to Vulkan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AccessInfo {
    /// Pipeline stages that perform the access.
    pub stage: vk::PipelineStageFlags2,
    /// Memory accesses performed.
    pub access: vk::AccessFlags2,
    /// The image layout required (ignored for buffers).
    pub layout: vk::ImageLayout,
    /// Image usage the image must have been created with.
    pub image_usage: vk::ImageUsageFlags,
    /// Buffer usage the buffer must have been created with.
    pub buffer_usage: vk::BufferUsageFlags,
    /// Whether the previous content is read.
    pub reads: bool,
    /// Whether the content is written.
    pub writes: bool,
}

impl Access {
    /// The Vulkan meaning of this access.
    pub fn info(self) -> AccessInfo {
        use vk::AccessFlags2 as A;
        use vk::BufferUsageFlags as B;
        use vk::ImageLayout as L;
        use vk::ImageUsageFlags as U;
        use vk::PipelineStageFlags2 as S;
        let depth_stages = S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS;
        let depth_rw = A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE;
        let graphics = S::VERTEX_SHADER | S::FRAGMENT_SHADER;
        let (stage, access, layout, image_usage, buffer_usage, reads, writes) = match self {
            Access::ColorAttachment => (
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_WRITE,
                L::ATTACHMENT_OPTIMAL,
                U::COLOR_ATTACHMENT,
                B::empty(),
                false,
                true,
            ),
            Access::ColorAttachmentLoad => (
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
                L::ATTACHMENT_OPTIMAL,
                U::COLOR_ATTACHMENT,
                B::empty(),
                true,
                true,
            ),
            // Clearing a depth attachment still reads it during the test, so the access
            // includes READ; the previous content is not needed.
            Access::DepthAttachment => (
                depth_stages,
                depth_rw,
                L::ATTACHMENT_OPTIMAL,
                U::DEPTH_STENCIL_ATTACHMENT,
                B::empty(),
                false,
                true,
            ),
            Access::DepthAttachmentLoad => (
                depth_stages,
                depth_rw,
                L::ATTACHMENT_OPTIMAL,
                U::DEPTH_STENCIL_ATTACHMENT,
                B::empty(),
                true,
                true,
            ),
            Access::DepthAttachmentReadOnly => (
                depth_stages,
                A::DEPTH_STENCIL_ATTACHMENT_READ,
                L::READ_ONLY_OPTIMAL,
                U::DEPTH_STENCIL_ATTACHMENT,
                B::empty(),
                true,
                false,
            ),
            Access::SampledVertex => (
                S::VERTEX_SHADER,
                A::SHADER_SAMPLED_READ,
                L::READ_ONLY_OPTIMAL,
                U::SAMPLED,
                B::empty(),
                true,
                false,
            ),
            Access::SampledFragment => (
                S::FRAGMENT_SHADER,
                A::SHADER_SAMPLED_READ,
                L::READ_ONLY_OPTIMAL,
                U::SAMPLED,
                B::empty(),
                true,
                false,
            ),
            Access::SampledCompute => (
                S::COMPUTE_SHADER,
                A::SHADER_SAMPLED_READ,
                L::READ_ONLY_OPTIMAL,
                U::SAMPLED,
                B::empty(),
                true,
                false,
            ),
            Access::StorageReadCompute => (
                S::COMPUTE_SHADER,
                A::SHADER_STORAGE_READ,
                L::GENERAL,
                U::STORAGE,
                B::STORAGE_BUFFER,
                true,
                false,
            ),
            Access::StorageWriteCompute => (
                S::COMPUTE_SHADER,
                A::SHADER_STORAGE_WRITE,
                L::GENERAL,
                U::STORAGE,
                B::STORAGE_BUFFER,
                false,
                true,
            ),
            Access::StorageReadWriteCompute => (
                S::COMPUTE_SHADER,
                A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE,
                L::GENERAL,
                U::STORAGE,
                B::STORAGE_BUFFER,
                true,
                true,
            ),
            Access::StorageReadFragment => (
                S::FRAGMENT_SHADER,
                A::SHADER_STORAGE_READ,
                L::GENERAL,
                U::STORAGE,
                B::STORAGE_BUFFER,
                true,
                false,
            ),
            Access::UniformGraphics => (
                graphics,
                A::UNIFORM_READ,
                L::UNDEFINED,
                U::empty(),
                B::UNIFORM_BUFFER,
                true,
                false,
            ),
            Access::UniformCompute => (
                S::COMPUTE_SHADER,
                A::UNIFORM_READ,
                L::UNDEFINED,
                U::empty(),
                B::UNIFORM_BUFFER,
                true,
                false,
            ),
            Access::StorageBufferGraphics => (
                graphics,
                A::SHADER_STORAGE_READ,
                L::UNDEFINED,
                U::empty(),
                B::STORAGE_BUFFER,
                true,
                false,
            ),
            Access::VertexBuffer => (
                S::VERTEX_ATTRIBUTE_INPUT,
                A::VERTEX_ATTRIBUTE_READ,
                L::UNDEFINED,
                U::empty(),
                B::VERTEX_BUFFER,
                true,
                false,
            ),
            Access::IndexBuffer => (
                S::INDEX_INPUT,
                A::INDEX_READ,
                L::UNDEFINED,
                U::empty(),
                B::INDEX_BUFFER,
                true,
                false,
            ),
            Access::TransferSrc => (
                S::ALL_TRANSFER,
                A::TRANSFER_READ,
                L::TRANSFER_SRC_OPTIMAL,
                U::TRANSFER_SRC,
                B::TRANSFER_SRC,
                true,
                false,
            ),
            Access::TransferDst => (
                S::ALL_TRANSFER,
                A::TRANSFER_WRITE,
                L::TRANSFER_DST_OPTIMAL,
                U::TRANSFER_DST,
                B::TRANSFER_DST,
                false,
                true,
            ),
            Access::HostRead => (
                S::HOST,
                A::HOST_READ,
                L::GENERAL,
                U::empty(),
                B::empty(),
                true,
                false,
            ),
        };
        AccessInfo {
            stage,
            access,
            layout,
            image_usage,
            buffer_usage,
            reads,
            writes,
        }
    }
}

/// The state a host-owned image is in when it enters or leaves the graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExternalState {
    /// Stages of the host's last (or next) use.
    pub stage: vk::PipelineStageFlags2,
    /// Accesses of the host's last (or next) use.
    pub access: vk::AccessFlags2,
    /// The layout the image is (or must be left) in.
    pub layout: vk::ImageLayout,
}

impl ExternalState {
    /// Nothing to wait for, content undefined.
    pub const UNDEFINED: ExternalState = ExternalState {
        stage: vk::PipelineStageFlags2::NONE,
        access: vk::AccessFlags2::NONE,
        layout: vk::ImageLayout::UNDEFINED,
    };

    /// The state a use by `access` leaves the image in.
    pub fn after(access: Access) -> ExternalState {
        let info = access.info();
        ExternalState {
            stage: info.stage,
            access: info.access,
            layout: info.layout,
        }
    }
}
