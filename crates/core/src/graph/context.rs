//! What a pass's record closure works with: the command buffer, resolved resources, and
//! pipeline binding that pushes the pass's declared descriptors.

use super::builder::{BoundDescriptor, DescriptorSource};
use super::execute::Physical;
use super::handle::{BufferHandle, ImageHandle};
use crate::device::Device;
use crate::error::{CoreError, Result};
use crate::pipeline::Pipeline;
use ash::vk;

/// What a static (non-graph) descriptor points at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StaticResource {
    /// An image view (in `layout`) and/or a sampler.
    Image {
        /// The view (null for a pure sampler).
        view: vk::ImageView,
        /// Its layout when read (`SHADER_READ_ONLY_OPTIMAL` for uploaded textures).
        layout: vk::ImageLayout,
        /// The sampler (null for a sampled image without one).
        sampler: vk::Sampler,
    },
    /// A buffer range.
    Buffer {
        /// The buffer.
        raw: vk::Buffer,
        /// Start of the range.
        offset: u64,
        /// Size of the range.
        range: u64,
    },
}

/// A descriptor of a host-owned resource that the graph does not track: uploaded scene
/// textures and tables, which no pass writes, so they need no barriers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StaticDescriptor {
    /// Binding number (use the generated constant of the shader module).
    pub binding: u32,
    /// Descriptor kind.
    pub kind: crate::shader::DescriptorKind,
    /// The resource.
    pub resource: StaticResource,
}

impl StaticDescriptor {
    /// A combined image sampler of an uploaded texture.
    pub fn texture(binding: u32, view: vk::ImageView, sampler: vk::Sampler) -> Self {
        StaticDescriptor {
            binding,
            kind: crate::shader::DescriptorKind::CombinedImageSampler,
            resource: StaticResource::Image {
                view,
                layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                sampler,
            },
        }
    }

    /// A whole buffer as a storage or uniform buffer.
    pub fn buffer(binding: u32, kind: crate::shader::DescriptorKind, raw: vk::Buffer) -> Self {
        StaticDescriptor {
            binding,
            kind,
            resource: StaticResource::Buffer {
                raw,
                offset: 0,
                range: vk::WHOLE_SIZE,
            },
        }
    }
}

/// What a pass's record closure gets: the command buffer and its resolved resources.
pub struct PassContext<'c> {
    /// The device.
    pub device: &'c Device,
    /// The command buffer being recorded.
    pub cmd: vk::CommandBuffer,
    physical: &'c [Physical],
    descriptors: &'c [BoundDescriptor],
    pass: &'c str,
    extent: Option<vk::Extent2D>,
}

impl<'c> PassContext<'c> {
    pub(crate) fn new(
        device: &'c Device,
        cmd: vk::CommandBuffer,
        physical: &'c [Physical],
        descriptors: &'c [BoundDescriptor],
        pass: &'c str,
        extent: Option<vk::Extent2D>,
    ) -> Self {
        PassContext {
            device,
            cmd,
            physical,
            descriptors,
            pass,
            extent,
        }
    }

    /// The render area of a raster pass.
    pub fn extent(&self) -> Option<vk::Extent2D> {
        self.extent
    }

    /// The raw image and view behind a graph image.
    pub fn image(&self, image: &ImageHandle) -> Option<(vk::Image, vk::ImageView)> {
        match self.physical.get(image.id.0 as usize) {
            Some(Physical::Image(img)) => Some((img.raw, img.view)),
            _ => None,
        }
    }

    /// The raw image and view behind the graph image `id` (for closures that keep ids
    /// rather than handles).
    pub fn image_by_id(&self, id: super::handle::ResourceId) -> Option<(vk::Image, vk::ImageView)> {
        match self.physical.get(id.0 as usize) {
            Some(Physical::Image(img)) => Some((img.raw, img.view)),
            _ => None,
        }
    }

    /// The raw buffer behind a graph buffer.
    pub fn buffer(&self, buffer: &BufferHandle) -> Option<vk::Buffer> {
        match self.physical.get(buffer.id.0 as usize) {
            Some(Physical::Buffer { raw, .. }) => Some(*raw),
            _ => None,
        }
    }

    /// Binds `pipeline` and pushes this pass's descriptors into its set 0. Every binding of
    /// the pipeline must have been declared on the pass with the same kind, and the pass
    /// must declare nothing the pipeline does not use.
    pub fn bind_pipeline(&mut self, pipeline: &Pipeline) -> Result<()> {
        self.bind_pipeline_with(pipeline, &[])
    }

    /// Binds `pipeline` and pushes this pass's descriptors plus `per_draw` ones: static
    /// resources (scene textures, material tables) that change between draws. Together they
    /// must cover the pipeline's bindings exactly; [`PassContext::push_per_draw`] then
    /// replaces the per-draw ones before each draw.
    pub fn bind_pipeline_with(
        &mut self,
        pipeline: &Pipeline,
        per_draw: &[StaticDescriptor],
    ) -> Result<()> {
        self.check_bindings(pipeline, per_draw)?;
        // SAFETY: recording; the pipeline is live.
        unsafe {
            self.device
                .raw
                .cmd_bind_pipeline(self.cmd, pipeline.bind_point, pipeline.raw);
        }
        self.push(pipeline, self.descriptors.iter().map(|d| self.resolve(d)));
        self.push(pipeline, per_draw.iter().copied());
        Ok(())
    }

    /// Pushes `per_draw` descriptors of the bound `pipeline` (see
    /// [`PassContext::bind_pipeline_with`]); bindings not named keep their pushed value.
    pub fn push_per_draw(&self, pipeline: &Pipeline, per_draw: &[StaticDescriptor]) -> Result<()> {
        for d in per_draw {
            match pipeline.layout.binding(d.binding) {
                Some(b) if b.kind == d.kind => {}
                _ => {
                    return Err(CoreError::BindingMismatch {
                        pipeline: pipeline.name.clone(),
                        problem: format!(
                            "in pass {:?}: per-draw binding {} ({:?}) is not in the pipeline",
                            self.pass, d.binding, d.kind
                        ),
                    })
                }
            }
        }
        self.push(pipeline, per_draw.iter().copied());
        Ok(())
    }

    fn check_bindings(&self, pipeline: &Pipeline, per_draw: &[StaticDescriptor]) -> Result<()> {
        let mismatch = |problem: String| CoreError::BindingMismatch {
            pipeline: pipeline.name.clone(),
            problem: format!("in pass {:?}: {problem}", self.pass),
        };
        let declared = self
            .descriptors
            .iter()
            .map(|d| (d.binding, d.kind))
            .chain(per_draw.iter().map(|d| (d.binding, d.kind)));
        let mut seen = std::collections::BTreeSet::new();
        for (binding, kind) in declared {
            if !seen.insert(binding) {
                return Err(mismatch(format!("binding {binding} is bound twice")));
            }
            match pipeline.layout.binding(binding) {
                None => {
                    return Err(mismatch(format!(
                        "binding {binding} is bound but the pipeline does not use it"
                    )))
                }
                Some(b) if b.kind != kind => {
                    return Err(mismatch(format!(
                        "binding {binding} bound as {kind:?}, shader has {:?}",
                        b.kind
                    )))
                }
                Some(_) => {}
            }
        }
        if let Some(b) = pipeline
            .layout
            .bindings
            .iter()
            .find(|b| !seen.contains(&b.binding))
        {
            return Err(mismatch(format!(
                "binding {} ({:?}) is not bound",
                b.binding, b.kind
            )));
        }
        Ok(())
    }

    fn resolve(&self, d: &BoundDescriptor) -> StaticDescriptor {
        let resource = match d.source {
            DescriptorSource::GraphImage {
                resource,
                layout,
                sampler,
            } => {
                let view = match self.physical[resource.0 as usize] {
                    Physical::Image(img) => img.view,
                    _ => vk::ImageView::null(),
                };
                StaticResource::Image {
                    view,
                    layout,
                    sampler,
                }
            }
            DescriptorSource::ExternalImage {
                view,
                layout,
                sampler,
            } => StaticResource::Image {
                view,
                layout,
                sampler,
            },
            DescriptorSource::Sampler(sampler) => StaticResource::Image {
                view: vk::ImageView::null(),
                layout: vk::ImageLayout::UNDEFINED,
                sampler,
            },
            DescriptorSource::GraphBuffer { resource } => {
                let (raw, range) = match self.physical[resource.0 as usize] {
                    Physical::Buffer { raw, size } => (raw, size),
                    _ => (vk::Buffer::null(), vk::WHOLE_SIZE),
                };
                StaticResource::Buffer {
                    raw,
                    offset: 0,
                    range,
                }
            }
            DescriptorSource::ExternalBuffer { raw, offset, range } => {
                StaticResource::Buffer { raw, offset, range }
            }
        };
        StaticDescriptor {
            binding: d.binding,
            kind: d.kind,
            resource,
        }
    }

    fn push(&self, pipeline: &Pipeline, descriptors: impl Iterator<Item = StaticDescriptor>) {
        let descriptors: Vec<StaticDescriptor> = descriptors.collect();
        if descriptors.is_empty() {
            return;
        }
        let image_infos: Vec<_> = descriptors
            .iter()
            .map(|d| match d.resource {
                StaticResource::Image {
                    view,
                    layout,
                    sampler,
                } => vk::DescriptorImageInfo {
                    sampler,
                    image_view: view,
                    image_layout: layout,
                },
                StaticResource::Buffer { .. } => vk::DescriptorImageInfo::default(),
            })
            .collect();
        let buffer_infos: Vec<_> = descriptors
            .iter()
            .map(|d| match d.resource {
                StaticResource::Buffer { raw, offset, range } => vk::DescriptorBufferInfo {
                    buffer: raw,
                    offset,
                    range,
                },
                StaticResource::Image { .. } => vk::DescriptorBufferInfo::default(),
            })
            .collect();
        let writes: Vec<_> = descriptors
            .iter()
            .enumerate()
            .map(|(i, d)| {
                let write = vk::WriteDescriptorSet::default()
                    .dst_binding(d.binding)
                    .descriptor_type(d.kind.vk());
                match d.resource {
                    StaticResource::Buffer { .. } => {
                        write.buffer_info(std::slice::from_ref(&buffer_infos[i]))
                    }
                    StaticResource::Image { .. } => {
                        write.image_info(std::slice::from_ref(&image_infos[i]))
                    }
                }
            })
            .collect();
        // SAFETY: recording; the descriptors refer to live resources in the declared layouts.
        unsafe {
            self.device.push_descriptor.cmd_push_descriptor_set(
                self.cmd,
                pipeline.bind_point,
                pipeline.layout.raw,
                0,
                &writes,
            );
        }
    }

    /// Pushes `data` as the pipeline's push constants.
    pub fn push_constants(&self, pipeline: &Pipeline, data: &[u8]) -> Result<()> {
        if data.len() as u32 != pipeline.layout.push_constant_size {
            return Err(CoreError::BindingMismatch {
                pipeline: pipeline.name.clone(),
                problem: format!(
                    "{} bytes of push constants for a {}-byte block",
                    data.len(),
                    pipeline.layout.push_constant_size
                ),
            });
        }
        // SAFETY: recording; size checked against the layout.
        unsafe {
            self.device.raw.cmd_push_constants(
                self.cmd,
                pipeline.layout.raw,
                pipeline.layout.push_constant_stages,
                0,
                data,
            )
        };
        Ok(())
    }

    /// Draws `vertices` vertices of one instance.
    pub fn draw(&self, vertices: u32) {
        // SAFETY: recording inside the pass's rendering with a bound graphics pipeline.
        unsafe { self.device.raw.cmd_draw(self.cmd, vertices, 1, 0, 0) };
    }

    /// Binds `buffer` as vertex buffer 0 at `offset`.
    pub fn bind_vertex_buffer(&self, buffer: vk::Buffer, offset: u64) {
        // SAFETY: recording; the buffer is live and has VERTEX_BUFFER usage.
        unsafe {
            self.device
                .raw
                .cmd_bind_vertex_buffers(self.cmd, 0, &[buffer], &[offset])
        };
    }

    /// Binds `buffer` as a `u32` index buffer.
    pub fn bind_index_buffer_u32(&self, buffer: vk::Buffer) {
        // SAFETY: recording; the buffer is live and has INDEX_BUFFER usage.
        unsafe {
            self.device
                .raw
                .cmd_bind_index_buffer(self.cmd, buffer, 0, vk::IndexType::UINT32)
        };
    }

    /// Draws `index_count` indices from `first_index`, adding `vertex_offset` to each.
    pub fn draw_indexed(&self, index_count: u32, first_index: u32, vertex_offset: i32) {
        // SAFETY: recording inside the pass's rendering with bound pipeline and buffers.
        unsafe {
            self.device.raw.cmd_draw_indexed(
                self.cmd,
                index_count,
                1,
                first_index,
                vertex_offset,
                0,
            )
        };
    }

    /// Sets the stencil reference of both faces (pipelines with a stencil state have it
    /// dynamic).
    pub fn set_stencil_reference(&self, reference: u32) {
        // SAFETY: recording with a pipeline whose stencil reference is dynamic.
        unsafe {
            self.device.raw.cmd_set_stencil_reference(
                self.cmd,
                vk::StencilFaceFlags::FRONT_AND_BACK,
                reference,
            )
        };
    }

    /// Limits the following draws of this raster pass to `x, y, width, height` (clamped to
    /// the render area); the graph sets the whole area at the start of the pass.
    pub fn set_scissor(&self, x: u32, y: u32, width: u32, height: u32) {
        let Some(area) = self.extent else {
            return;
        };
        let x0 = x.min(area.width);
        let y0 = y.min(area.height);
        let rect = vk::Rect2D {
            offset: vk::Offset2D {
                x: x0 as i32,
                y: y0 as i32,
            },
            extent: vk::Extent2D {
                width: width.min(area.width - x0),
                height: height.min(area.height - y0),
            },
        };
        // SAFETY: recording inside the pass's rendering; scissor is dynamic in every pipeline.
        unsafe { self.device.raw.cmd_set_scissor(self.cmd, 0, &[rect]) };
    }

    /// Clears the rectangle `x, y, width, height` (clamped to the render area) of this
    /// raster pass's colour attachment `attachment` (its index in the pass's colour list) to
    /// `value`: a partial clear for a pass that loads its target with `LoadOp::DontCare` and
    /// needs defined content only there.
    pub fn clear_color_rect(
        &self,
        attachment: u32,
        (x, y, width, height): (u32, u32, u32, u32),
        value: super::ClearValue,
    ) {
        let Some(area) = self.extent else {
            return;
        };
        let x0 = x.min(area.width);
        let y0 = y.min(area.height);
        let (w, h) = (width.min(area.width - x0), height.min(area.height - y0));
        if w == 0 || h == 0 {
            return;
        }
        let clear = vk::ClearAttachment {
            aspect_mask: vk::ImageAspectFlags::COLOR,
            color_attachment: attachment,
            clear_value: value.vk(),
        };
        let rect = vk::ClearRect {
            rect: vk::Rect2D {
                offset: vk::Offset2D {
                    x: x0 as i32,
                    y: y0 as i32,
                },
                extent: vk::Extent2D {
                    width: w,
                    height: h,
                },
            },
            base_array_layer: 0,
            layer_count: 1,
        };
        // SAFETY: recording inside the pass's rendering, `attachment` one of its colour
        // attachments, the rectangle inside the render area.
        unsafe {
            self.device
                .raw
                .cmd_clear_attachments(self.cmd, &[clear], &[rect])
        };
    }

    /// Dispatches enough `local`-sized workgroups to cover `width` x `height`.
    pub fn dispatch_2d(&self, width: u32, height: u32, local: [u32; 2]) {
        // SAFETY: recording with a bound compute pipeline.
        unsafe {
            self.device.raw.cmd_dispatch(
                self.cmd,
                width.div_ceil(local[0]),
                height.div_ceil(local[1]),
                1,
            )
        };
    }
}
