//! Declaring a frame: resources, passes and what each pass reads and writes.

use super::access::{Access, ExternalState};
use super::context::PassContext;
use super::handle::{BufferHandle, ImageHandle, ReadbackId, ResourceId};
use super::GraphError;
use crate::error::Result;
use crate::image::ImageDesc;
use crate::shader::DescriptorKind;
use ash::vk;

/// The shape of a transient image (its usage is derived from how passes use it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TransientImage {
    /// Texel format.
    pub format: vk::Format,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
}

/// A host-owned image brought into the graph.
#[derive(Debug, Clone, Copy)]
pub struct ImportedImage {
    /// The image.
    pub raw: vk::Image,
    /// A view of it (for attachments and descriptors).
    pub view: vk::ImageView,
    /// Its shape and usage.
    pub desc: ImageDesc,
    /// The state it is in when the frame starts.
    pub initial: ExternalState,
}

/// How an attachment starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoadOp {
    /// Cleared to this value.
    Clear(ClearValue),
    /// Keeps the previous content (the pass then reads the resource).
    Load,
    /// Undefined start; the pass overwrites every pixel it cares about.
    DontCare,
}

/// A clear value for [`LoadOp::Clear`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClearValue {
    /// Float or normalised colour.
    Color([f32; 4]),
    /// Unsigned-integer colour.
    ColorUint([u32; 4]),
    /// Depth and stencil.
    DepthStencil(f32, u32),
}

impl ClearValue {
    pub(crate) fn vk(self) -> vk::ClearValue {
        match self {
            ClearValue::Color(float32) => vk::ClearValue {
                color: vk::ClearColorValue { float32 },
            },
            ClearValue::ColorUint(uint32) => vk::ClearValue {
                color: vk::ClearColorValue { uint32 },
            },
            ClearValue::DepthStencil(depth, stencil) => vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue { depth, stencil },
            },
        }
    }
}

/// What kind of work a pass records; it decides which shader stage reads are attributed to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassKind {
    /// Draws inside dynamic rendering with the declared attachments (begun by the graph).
    Raster,
    /// Dispatches compute work.
    Compute,
    /// Copies and clears.
    Transfer,
}

pub(crate) enum ResourceKind {
    TransientImage(TransientImage),
    ImportedImage(ImportedImage),
    TransientBuffer { size: u64 },
    ImportedBuffer { raw: vk::Buffer, size: u64 },
}

pub(crate) struct ResourceNode {
    pub name: String,
    pub kind: ResourceKind,
    /// The final state requested by [`RenderGraph::export_image`].
    pub export: Option<ExternalState>,
}

impl ResourceNode {
    pub fn is_image(&self) -> bool {
        matches!(
            self.kind,
            ResourceKind::TransientImage(_) | ResourceKind::ImportedImage(_)
        )
    }

    pub fn is_transient(&self) -> bool {
        matches!(
            self.kind,
            ResourceKind::TransientImage(_) | ResourceKind::TransientBuffer { .. }
        )
    }
}

/// One declared use of a resource by a pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Use {
    pub resource: ResourceId,
    pub access: Access,
    /// The version read (when the access reads).
    pub read_version: Option<u32>,
    /// The version produced (when the access writes).
    pub write_version: Option<u32>,
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct Attachment {
    pub resource: ResourceId,
    pub load: LoadOp,
}

/// Where a pushed descriptor comes from.
#[derive(Debug, Clone, Copy)]
pub(crate) enum DescriptorSource {
    GraphImage {
        resource: ResourceId,
        layout: vk::ImageLayout,
        sampler: vk::Sampler,
    },
    GraphBuffer {
        resource: ResourceId,
    },
    ExternalImage {
        view: vk::ImageView,
        layout: vk::ImageLayout,
        sampler: vk::Sampler,
    },
    ExternalBuffer {
        raw: vk::Buffer,
        offset: u64,
        range: u64,
    },
    Sampler(vk::Sampler),
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct BoundDescriptor {
    pub binding: u32,
    pub kind: DescriptorKind,
    pub source: DescriptorSource,
}

/// The closure that records a pass's commands.
pub type RecordFn<'a> = Box<dyn FnOnce(&mut PassContext<'_>) -> Result<()> + 'a>;

pub(crate) struct PassNode<'a> {
    pub name: String,
    pub kind: PassKind,
    pub uses: Vec<Use>,
    pub colors: Vec<Attachment>,
    pub depth: Option<Attachment>,
    pub descriptors: Vec<BoundDescriptor>,
    pub side_effect: bool,
    pub readback: Option<ReadbackId>,
    pub record: Option<RecordFn<'a>>,
}

/// A rectangle of one aspect of mip 0, for [`RenderGraph::readback_region`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReadbackRegion {
    /// The aspect copied (COLOR, DEPTH or STENCIL).
    pub aspect: vk::ImageAspectFlags,
    /// Top-left texel.
    pub offset: [u32; 2],
    /// Size in texels.
    pub extent: [u32; 2],
}

/// A frame's worth of passes and resources. Built every frame (cheap), compiled, executed.
pub struct RenderGraph<'a> {
    pub(crate) id: u32,
    pub(crate) resources: Vec<ResourceNode>,
    pub(crate) passes: Vec<PassNode<'a>>,
    pub(crate) readbacks: Vec<(ResourceId, Option<ReadbackRegion>)>,
    pub(crate) errors: Vec<GraphError>,
}

impl Default for RenderGraph<'_> {
    fn default() -> Self {
        Self::new()
    }
}

static NEXT_GRAPH_ID: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(1);

impl<'a> RenderGraph<'a> {
    /// An empty graph.
    pub fn new() -> Self {
        RenderGraph {
            id: NEXT_GRAPH_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            resources: Vec::new(),
            passes: Vec::new(),
            readbacks: Vec::new(),
            errors: Vec::new(),
        }
    }

    fn add_resource(&mut self, name: &str, kind: ResourceKind) -> ResourceId {
        let id = ResourceId(self.resources.len() as u32);
        self.resources.push(ResourceNode {
            name: name.to_string(),
            kind,
            export: None,
        });
        id
    }

    /// Declares a transient image, allocated from the pool for this frame.
    pub fn create_image(&mut self, name: &str, desc: TransientImage) -> ImageHandle {
        ImageHandle {
            id: self.add_resource(name, ResourceKind::TransientImage(desc)),
            version: 0,
            graph: self.id,
        }
    }

    /// Brings a host-owned image into the graph.
    pub fn import_image(&mut self, name: &str, image: ImportedImage) -> ImageHandle {
        ImageHandle {
            id: self.add_resource(name, ResourceKind::ImportedImage(image)),
            version: 0,
            graph: self.id,
        }
    }

    /// Declares a transient buffer of `size` bytes.
    pub fn create_buffer(&mut self, name: &str, size: u64) -> BufferHandle {
        BufferHandle {
            id: self.add_resource(name, ResourceKind::TransientBuffer { size }),
            version: 0,
            graph: self.id,
        }
    }

    /// Brings a host-owned buffer into the graph.
    pub fn import_buffer(&mut self, name: &str, raw: vk::Buffer, size: u64) -> BufferHandle {
        BufferHandle {
            id: self.add_resource(name, ResourceKind::ImportedBuffer { raw, size }),
            version: 0,
            graph: self.id,
        }
    }

    /// Marks an imported image as a root of the frame and leaves it in `final_state`.
    pub fn export_image(&mut self, image: &ImageHandle, final_state: ExternalState) {
        if self.check_graph(image.graph, image.id) {
            self.resources[image.id.0 as usize].export = Some(final_state);
        }
    }

    /// Copies the current content of `image` to host memory after the frame; the bytes are
    /// in the frame output under the returned id. Marks a root of the frame.
    pub fn readback(&mut self, image: &ImageHandle) -> ReadbackId {
        self.readback_inner(image, None)
    }

    /// Like [`RenderGraph::readback`], but copies only `region` of one aspect of mip 0
    /// (e.g. one texel of the stencil of a depth-stencil image, for a pixel inspector).
    pub fn readback_region(&mut self, image: &ImageHandle, region: ReadbackRegion) -> ReadbackId {
        self.readback_inner(image, Some(region))
    }

    fn readback_inner(
        &mut self,
        image: &ImageHandle,
        region: Option<ReadbackRegion>,
    ) -> ReadbackId {
        let id = ReadbackId(self.readbacks.len());
        self.readbacks.push((image.id, region));
        let name = format!("readback {}", self.resource_name(image.id));
        let mut pass = self.add_pass(&name, PassKind::Transfer);
        pass.read(image, Access::TransferSrc).side_effect();
        pass.node().readback = Some(id);
        id
    }

    /// Starts declaring a pass.
    pub fn add_pass<'g>(&'g mut self, name: &str, kind: PassKind) -> PassBuilder<'g, 'a> {
        self.passes.push(PassNode {
            name: name.to_string(),
            kind,
            uses: Vec::new(),
            colors: Vec::new(),
            depth: None,
            descriptors: Vec::new(),
            side_effect: false,
            readback: None,
            record: None,
        });
        PassBuilder {
            index: self.passes.len() - 1,
            graph: self,
        }
    }

    /// Number of passes declared so far (including readbacks).
    pub fn pass_count(&self) -> usize {
        self.passes.len()
    }

    /// The name of a pass by declaration index.
    pub fn pass_name(&self, index: usize) -> &str {
        &self.passes[index].name
    }

    /// The name of a resource.
    pub fn resource_name(&self, id: ResourceId) -> &str {
        self.resources
            .get(id.0 as usize)
            .map_or("<unknown>", |r| r.name.as_str())
    }

    fn check_graph(&mut self, graph: u32, id: ResourceId) -> bool {
        if graph != self.id || id.0 as usize >= self.resources.len() {
            self.errors
                .push(GraphError::ForeignHandle { resource: id.0 });
            false
        } else {
            true
        }
    }
}

/// Declares one pass: each call both declares a use and (for `bind_*`) the descriptor that
/// carries it, so declaration and binding cannot drift apart.
///
/// The pass is part of the graph from [`RenderGraph::add_pass`] on; the builder only adds
/// to it.
pub struct PassBuilder<'g, 'a> {
    graph: &'g mut RenderGraph<'a>,
    index: usize,
}

impl<'a> PassBuilder<'_, 'a> {
    fn node(&mut self) -> &mut PassNode<'a> {
        &mut self.graph.passes[self.index]
    }

    fn kind(&self) -> PassKind {
        self.graph.passes[self.index].kind
    }

    fn stage_sampled(&self) -> Access {
        match self.kind() {
            PassKind::Compute => Access::SampledCompute,
            _ => Access::SampledFragment,
        }
    }

    fn use_read(&mut self, graph_id: u32, id: ResourceId, version: u32, access: Access) {
        if self.graph.check_graph(graph_id, id) {
            self.node().uses.push(Use {
                resource: id,
                access,
                read_version: Some(version),
                write_version: None,
            });
        }
    }

    fn use_write(&mut self, graph_id: u32, id: ResourceId, version: &mut u32, access: Access) {
        if !self.graph.check_graph(graph_id, id) {
            return;
        }
        let read_version = access.info().reads.then_some(*version);
        *version += 1;
        self.node().uses.push(Use {
            resource: id,
            access,
            read_version,
            write_version: Some(*version),
        });
    }

    /// Declares a read of `image` with `access` (no descriptor).
    pub fn read(&mut self, image: &ImageHandle, access: Access) -> &mut Self {
        self.use_read(image.graph, image.id, image.version, access);
        self
    }

    /// Declares a write of `image` with `access` (no descriptor).
    pub fn write(&mut self, image: &mut ImageHandle, access: Access) -> &mut Self {
        self.use_write(image.graph, image.id, &mut image.version, access);
        self
    }

    /// Declares a read of `buffer` with `access` (no descriptor).
    pub fn read_buffer(&mut self, buffer: &BufferHandle, access: Access) -> &mut Self {
        self.use_read(buffer.graph, buffer.id, buffer.version, access);
        self
    }

    /// Declares a write of `buffer` with `access` (no descriptor).
    pub fn write_buffer(&mut self, buffer: &mut BufferHandle, access: Access) -> &mut Self {
        self.use_write(buffer.graph, buffer.id, &mut buffer.version, access);
        self
    }

    /// Renders into `image` as colour attachment number `self.colors.len()`.
    pub fn color(&mut self, image: &mut ImageHandle, load: LoadOp) -> &mut Self {
        let access = if load == LoadOp::Load {
            Access::ColorAttachmentLoad
        } else {
            Access::ColorAttachment
        };
        self.write(image, access);
        self.node().colors.push(Attachment {
            resource: image.id,
            load,
        });
        self
    }

    /// Uses `image` as the depth(/stencil) attachment, tested and written.
    pub fn depth(&mut self, image: &mut ImageHandle, load: LoadOp) -> &mut Self {
        let access = if load == LoadOp::Load {
            Access::DepthAttachmentLoad
        } else {
            Access::DepthAttachment
        };
        self.write(image, access);
        self.node().depth = Some(Attachment {
            resource: image.id,
            load,
        });
        self
    }

    /// Uses `image` as a read-only depth(/stencil) attachment.
    pub fn depth_read_only(&mut self, image: &ImageHandle) -> &mut Self {
        self.read(image, Access::DepthAttachmentReadOnly);
        self.node().depth = Some(Attachment {
            resource: image.id,
            load: LoadOp::Load,
        });
        self
    }

    fn descriptor(
        &mut self,
        binding: u32,
        kind: DescriptorKind,
        source: DescriptorSource,
    ) -> &mut Self {
        self.node().descriptors.push(BoundDescriptor {
            binding,
            kind,
            source,
        });
        self
    }

    /// Binds `image` as a sampled image (`texture2D`) at `binding`.
    pub fn bind_sampled(&mut self, binding: u32, image: &ImageHandle) -> &mut Self {
        let access = self.stage_sampled();
        self.read(image, access);
        let source = DescriptorSource::GraphImage {
            resource: image.id,
            layout: access.info().layout,
            sampler: vk::Sampler::null(),
        };
        self.descriptor(binding, DescriptorKind::SampledImage, source)
    }

    /// Binds `image` with `sampler` as a combined image sampler (`sampler2D`) at `binding`.
    pub fn bind_sampled_with(
        &mut self,
        binding: u32,
        image: &ImageHandle,
        sampler: vk::Sampler,
    ) -> &mut Self {
        let access = self.stage_sampled();
        self.read(image, access);
        let source = DescriptorSource::GraphImage {
            resource: image.id,
            layout: access.info().layout,
            sampler,
        };
        self.descriptor(binding, DescriptorKind::CombinedImageSampler, source)
    }

    /// Binds `image` as a read-only storage image at `binding`.
    pub fn bind_storage_read(&mut self, binding: u32, image: &ImageHandle) -> &mut Self {
        let access = match self.kind() {
            PassKind::Compute => Access::StorageReadCompute,
            _ => Access::StorageReadFragment,
        };
        self.read(image, access);
        self.storage_descriptor(binding, image.id)
    }

    /// Binds `image` as a write-only storage image at `binding` (compute passes).
    pub fn bind_storage_write(&mut self, binding: u32, image: &mut ImageHandle) -> &mut Self {
        self.write(image, Access::StorageWriteCompute);
        self.storage_descriptor(binding, image.id)
    }

    /// Binds `image` as a read-write storage image at `binding` (compute passes).
    pub fn bind_storage_read_write(&mut self, binding: u32, image: &mut ImageHandle) -> &mut Self {
        self.write(image, Access::StorageReadWriteCompute);
        self.storage_descriptor(binding, image.id)
    }

    fn storage_descriptor(&mut self, binding: u32, resource: ResourceId) -> &mut Self {
        let source = DescriptorSource::GraphImage {
            resource,
            layout: vk::ImageLayout::GENERAL,
            sampler: vk::Sampler::null(),
        };
        self.descriptor(binding, DescriptorKind::StorageImage, source)
    }

    /// Binds a graph buffer as a uniform buffer at `binding`.
    pub fn bind_uniform(&mut self, binding: u32, buffer: &BufferHandle) -> &mut Self {
        let access = match self.kind() {
            PassKind::Compute => Access::UniformCompute,
            _ => Access::UniformGraphics,
        };
        self.read_buffer(buffer, access);
        let source = DescriptorSource::GraphBuffer {
            resource: buffer.id,
        };
        self.descriptor(binding, DescriptorKind::UniformBuffer, source)
    }

    /// Binds a graph buffer as a storage buffer written by a compute pass at `binding`.
    pub fn bind_storage_buffer_write(
        &mut self,
        binding: u32,
        buffer: &mut BufferHandle,
    ) -> &mut Self {
        self.write_buffer(buffer, Access::StorageReadWriteCompute);
        let source = DescriptorSource::GraphBuffer {
            resource: buffer.id,
        };
        self.descriptor(binding, DescriptorKind::StorageBuffer, source)
    }

    /// Binds a graph buffer as a read-only storage buffer at `binding`.
    pub fn bind_storage_buffer_read(&mut self, binding: u32, buffer: &BufferHandle) -> &mut Self {
        let access = match self.kind() {
            PassKind::Compute => Access::StorageReadCompute,
            _ => Access::StorageBufferGraphics,
        };
        self.read_buffer(buffer, access);
        let source = DescriptorSource::GraphBuffer {
            resource: buffer.id,
        };
        self.descriptor(binding, DescriptorKind::StorageBuffer, source)
    }

    /// Binds a static, host-owned image (already in `SHADER_READ_ONLY_OPTIMAL`) at
    /// `binding`: a combined image sampler when `sampler` is given, else a sampled image.
    pub fn bind_static_image(
        &mut self,
        binding: u32,
        view: vk::ImageView,
        sampler: Option<vk::Sampler>,
    ) -> &mut Self {
        let kind = if sampler.is_some() {
            DescriptorKind::CombinedImageSampler
        } else {
            DescriptorKind::SampledImage
        };
        let source = DescriptorSource::ExternalImage {
            view,
            layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            sampler: sampler.unwrap_or_default(),
        };
        self.descriptor(binding, kind, source)
    }

    /// Binds a static, host-owned buffer range at `binding` (uniform or storage, read-only).
    pub fn bind_static_buffer(
        &mut self,
        binding: u32,
        kind: DescriptorKind,
        raw: vk::Buffer,
        offset: u64,
        range: u64,
    ) -> &mut Self {
        self.descriptor(
            binding,
            kind,
            DescriptorSource::ExternalBuffer { raw, offset, range },
        )
    }

    /// Binds a sampler (`sampler`) at `binding`.
    pub fn bind_sampler(&mut self, binding: u32, sampler: vk::Sampler) -> &mut Self {
        self.descriptor(
            binding,
            DescriptorKind::Sampler,
            DescriptorSource::Sampler(sampler),
        )
    }

    /// Keeps the pass even if no root needs its outputs.
    pub fn side_effect(&mut self) -> &mut Self {
        self.node().side_effect = true;
        self
    }

    /// Sets the closure that records the pass's commands. A pass without one records
    /// nothing itself (the graph still begins and ends its rendering, which clears its
    /// attachments).
    pub fn execute(&mut self, record: impl FnOnce(&mut PassContext<'_>) -> Result<()> + 'a) {
        self.node().record = Some(Box::new(record));
    }
}
