//! What a pass's record closure works with: the command buffer, resolved resources, and
//! pipeline binding that pushes the pass's declared descriptors.

use super::builder::{BoundDescriptor, DescriptorSource};
use super::execute::Physical;
use super::handle::{BufferHandle, ImageHandle};
use crate::device::Device;
use crate::error::{CoreError, Result};
use crate::pipeline::Pipeline;
use ash::vk;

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
        let mismatch = |problem: String| CoreError::BindingMismatch {
            pipeline: pipeline.name.clone(),
            problem: format!("in pass {:?}: {problem}", self.pass),
        };
        for b in &pipeline.layout.bindings {
            match self.descriptors.iter().find(|d| d.binding == b.binding) {
                None => {
                    return Err(mismatch(format!(
                        "binding {} ({:?}) is not bound",
                        b.binding, b.kind
                    )))
                }
                Some(d) if d.kind != b.kind => {
                    return Err(mismatch(format!(
                        "binding {} bound as {:?}, shader has {:?}",
                        b.binding, d.kind, b.kind
                    )))
                }
                Some(_) => {}
            }
        }
        if let Some(d) = self
            .descriptors
            .iter()
            .find(|d| pipeline.layout.binding(d.binding).is_none())
        {
            return Err(mismatch(format!(
                "binding {} is bound but the pipeline does not use it",
                d.binding
            )));
        }
        let mut image_infos = Vec::with_capacity(self.descriptors.len());
        let mut buffer_infos = Vec::with_capacity(self.descriptors.len());
        for d in self.descriptors {
            match d.source {
                DescriptorSource::GraphImage {
                    resource,
                    layout,
                    sampler,
                } => {
                    let view = match self.physical[resource.0 as usize] {
                        Physical::Image(img) => img.view,
                        _ => vk::ImageView::null(),
                    };
                    image_infos.push(vk::DescriptorImageInfo {
                        sampler,
                        image_view: view,
                        image_layout: layout,
                    });
                }
                DescriptorSource::ExternalImage {
                    view,
                    layout,
                    sampler,
                } => image_infos.push(vk::DescriptorImageInfo {
                    sampler,
                    image_view: view,
                    image_layout: layout,
                }),
                DescriptorSource::Sampler(sampler) => image_infos.push(vk::DescriptorImageInfo {
                    sampler,
                    ..Default::default()
                }),
                DescriptorSource::GraphBuffer { resource } => {
                    let (buffer, range) = match self.physical[resource.0 as usize] {
                        Physical::Buffer { raw, size } => (raw, size),
                        _ => (vk::Buffer::null(), vk::WHOLE_SIZE),
                    };
                    buffer_infos.push(vk::DescriptorBufferInfo {
                        buffer,
                        offset: 0,
                        range,
                    });
                }
                DescriptorSource::ExternalBuffer { raw, offset, range } => {
                    buffer_infos.push(vk::DescriptorBufferInfo {
                        buffer: raw,
                        offset,
                        range,
                    })
                }
            }
        }
        let (mut next_image, mut next_buffer) = (0, 0);
        let writes: Vec<_> = self
            .descriptors
            .iter()
            .map(|d| {
                let write = vk::WriteDescriptorSet::default()
                    .dst_binding(d.binding)
                    .descriptor_type(d.kind.vk());
                match d.source {
                    DescriptorSource::GraphBuffer { .. }
                    | DescriptorSource::ExternalBuffer { .. } => {
                        next_buffer += 1;
                        write.buffer_info(std::slice::from_ref(&buffer_infos[next_buffer - 1]))
                    }
                    _ => {
                        next_image += 1;
                        write.image_info(std::slice::from_ref(&image_infos[next_image - 1]))
                    }
                }
            })
            .collect();
        // SAFETY: recording; the descriptors refer to live resources in the declared layouts.
        unsafe {
            self.device
                .raw
                .cmd_bind_pipeline(self.cmd, pipeline.bind_point, pipeline.raw);
            if !writes.is_empty() {
                self.device.push_descriptor.cmd_push_descriptor_set(
                    self.cmd,
                    pipeline.bind_point,
                    pipeline.layout.raw,
                    0,
                    &writes,
                );
            }
        }
        Ok(())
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
