//! 2D images with a default view, backed by gpu-allocator memory, destroyed on drop.

use crate::buffer::{Buffer, BufferDesc, MemoryLocation};
use crate::device::{Device, DeviceShared};
use crate::error::{CoreError, Result, VkContext};
use crate::format;
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use std::sync::Arc;

/// Images of at least this many bytes get memory of their own, so that freeing one
/// returns its memory at once (on a CPU device: to the operating system) instead of leaving
/// a hole in one of the allocator's 64 MiB blocks. A frame that frees its images before
/// copying its readbacks relies on it for its peak memory; drivers prefer render targets
/// this way too.
pub const DEDICATED_MIN_BYTES: u64 = 4 << 20;

/// The shape of a 2D image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ImageDesc {
    /// Texel format.
    pub format: vk::Format,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Number of mip levels (at least 1).
    pub mip_levels: u32,
    /// Usage flags.
    pub usage: vk::ImageUsageFlags,
    /// Linear tiling in mapped host-visible memory, so the host reads the texels in place
    /// after a frame (a CPU device's in-place readback); else optimal tiling in device memory.
    pub host_readable: bool,
}

impl ImageDesc {
    /// A single-mip image.
    pub fn new(format: vk::Format, width: u32, height: u32, usage: vk::ImageUsageFlags) -> Self {
        ImageDesc {
            format,
            width,
            height,
            mip_levels: 1,
            usage,
            host_readable: false,
        }
    }

    /// The extent as a Vulkan 2D extent.
    pub fn extent(&self) -> vk::Extent2D {
        vk::Extent2D {
            width: self.width,
            height: self.height,
        }
    }

    /// Bytes of mip 0 when tightly packed.
    pub fn byte_size(&self) -> Result<u64> {
        let texel = format::texel_size(self.format)
            .ok_or_else(|| CoreError::Invalid(format!("unsupported format {:?}", self.format)))?;
        Ok(u64::from(self.width) * u64::from(self.height) * u64::from(texel))
    }
}

/// How errors name an image: its name, size and format.
pub(crate) fn described(name: &str, desc: &ImageDesc) -> String {
    format!(
        "image {name:?} ({}x{} {:?})",
        desc.width, desc.height, desc.format
    )
}

/// An error naming `name` when `size` bytes exceed the device's memory heap.
pub(crate) fn check_fits_heap(device: &Device, name: &str, size: u64) -> Result<()> {
    let heap = device.memory_heap_bytes();
    if size > heap {
        return Err(CoreError::Allocation {
            name: name.into(),
            reason: format!(
                "it needs {}, more than the device's {} heap",
                crate::budget::size_text(size),
                crate::budget::size_text(heap)
            ),
        });
    }
    Ok(())
}

/// An image, its memory and a view of all its mips.
pub struct Image {
    device: Arc<DeviceShared>,
    /// The raw image.
    pub raw: vk::Image,
    /// A view of the whole image (all aspects the shader may sample: depth for depth formats).
    pub view: vk::ImageView,
    allocation: Option<Allocation>,
    /// Where mip 0 lies in the mapped memory of a host-readable image.
    host_layout: Option<vk::SubresourceLayout>,
    /// How it was created.
    pub desc: ImageDesc,
}

impl Image {
    /// Creates a named image and its default view. Errors name the image, its size and
    /// format, and the Vulkan result or allocator message.
    pub fn new(device: &Device, name: &str, desc: ImageDesc) -> Result<Image> {
        Image::create(device, name, desc).map_err(|e| e.within(described(name, &desc)))
    }

    fn create(device: &Device, name: &str, desc: ImageDesc) -> Result<Image> {
        let mut image = Image::unbound(device, name, desc)?;
        let requirements = image.requirements();
        check_fits_heap(device, name, requirements.size)?;
        let allocation = device
            .allocator()
            .allocate(&AllocationCreateDesc {
                name,
                requirements,
                location: if desc.host_readable {
                    MemoryLocation::GpuToCpu
                } else {
                    MemoryLocation::GpuOnly
                },
                linear: desc.host_readable,
                allocation_scheme: if requirements.size >= DEDICATED_MIN_BYTES {
                    AllocationScheme::DedicatedImage(image.raw)
                } else {
                    AllocationScheme::GpuAllocatorManaged
                },
            })
            .map_err(|e| CoreError::Allocation {
                name: name.into(),
                reason: e.to_string(),
            })?;
        // SAFETY: the memory stays alive while the allocation is held (until drop).
        let (memory, offset) = (unsafe { allocation.memory() }, allocation.offset());
        device.count_allocated(allocation.size());
        image.allocation = Some(allocation);
        image.bind(device, name, memory, offset)?;
        Ok(image)
    }

    /// Creates a named image with no memory yet: [`Image::bind`] gives it memory that its
    /// owner keeps alive for as long as the image (memory shared by several images).
    pub(crate) fn unbound(device: &Device, name: &str, desc: ImageDesc) -> Result<Image> {
        let limit = device.properties.limits.max_image_dimension2_d;
        if desc.width == 0 || desc.height == 0 || desc.width > limit || desc.height > limit {
            return Err(CoreError::Invalid(format!(
                "size outside 1..={limit} (maxImageDimension2D)"
            )));
        }
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(desc.format)
            .extent(vk::Extent3D {
                width: desc.width,
                height: desc.height,
                depth: 1,
            })
            .mip_levels(desc.mip_levels.max(1))
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(if desc.host_readable {
                vk::ImageTiling::LINEAR
            } else {
                vk::ImageTiling::OPTIMAL
            })
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid create info.
        let raw = unsafe { device.raw.create_image(&info, None) }.vk("vkCreateImage")?;
        device.count_created();
        device.set_name(raw, name);
        Ok(Image {
            device: device.shared().clone(),
            raw,
            view: vk::ImageView::null(),
            allocation: None,
            host_layout: None,
            desc,
        })
    }

    /// The memory the image needs.
    pub(crate) fn requirements(&self) -> vk::MemoryRequirements {
        // SAFETY: `raw` is a live image of this device.
        unsafe { self.device.raw.get_image_memory_requirements(self.raw) }
    }

    /// Binds the image to `memory` at `offset` (memory that satisfies its requirements and
    /// outlives it) and makes its default view.
    pub(crate) fn bind(
        &mut self,
        device: &Device,
        name: &str,
        memory: vk::DeviceMemory,
        offset: u64,
    ) -> Result<()> {
        let (raw, desc) = (self.raw, self.desc);
        // SAFETY: memory made for these requirements, bound once.
        unsafe { device.raw.bind_image_memory(raw, memory, offset) }.vk("vkBindImageMemory")?;
        if desc.host_readable {
            let subresource = vk::ImageSubresource {
                aspect_mask: format::primary_aspect(desc.format),
                mip_level: 0,
                array_layer: 0,
            };
            // SAFETY: a linear image with bound memory.
            self.host_layout =
                Some(unsafe { device.raw.get_image_subresource_layout(raw, subresource) });
        }
        let view_info = vk::ImageViewCreateInfo::default()
            .image(raw)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(desc.format)
            .subresource_range(vk::ImageSubresourceRange {
                aspect_mask: format::primary_aspect(desc.format),
                base_mip_level: 0,
                level_count: desc.mip_levels.max(1),
                base_array_layer: 0,
                layer_count: 1,
            });
        // SAFETY: valid image and create info.
        self.view =
            unsafe { device.raw.create_image_view(&view_info, None) }.vk("vkCreateImageView")?;
        device.count_created();
        device.set_name(self.view, &format!("{name} view"));
        Ok(())
    }

    /// Creates a sampled image holding `data` (tightly packed mip 0), left in
    /// `SHADER_READ_ONLY_OPTIMAL` for fragment and compute shaders.
    pub fn with_data(device: &Device, name: &str, desc: ImageDesc, data: &[u8]) -> Result<Image> {
        crate::mipmap::upload(device, name, desc, data, 1)
    }

    /// Reads mip 0 back to the host (one-shot submit), the image being in `layout` and last
    /// written at `stage`/`access`; it is returned to `layout` afterwards.
    pub fn read_back(
        &self,
        device: &Device,
        state: (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout),
    ) -> Result<Vec<u8>> {
        self.read_back_mip(device, state, 0)
    }

    /// [`Image::read_back`] of mip `mip` (tightly packed, its extent halved `mip` times).
    pub fn read_back_mip(
        &self,
        device: &Device,
        state: (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout),
        mip: u32,
    ) -> Result<Vec<u8>> {
        if mip >= self.desc.mip_levels.max(1) {
            return Err(CoreError::Invalid(format!(
                "mip {mip} of an image with {} mips",
                self.desc.mip_levels
            )));
        }
        let level = ImageDesc {
            width: (self.desc.width >> mip).max(1),
            height: (self.desc.height >> mip).max(1),
            mip_levels: 1,
            ..self.desc
        };
        let size = level.byte_size()?;
        let buffer = Buffer::new(
            device,
            "image readback",
            BufferDesc {
                size,
                usage: vk::BufferUsageFlags::TRANSFER_DST,
                location: MemoryLocation::GpuToCpu,
            },
        )?;
        let aspect = format::primary_aspect(self.desc.format);
        let copy_state = (
            vk::PipelineStageFlags2::COPY,
            vk::AccessFlags2::TRANSFER_READ,
            vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
        );
        device.one_shot(|cmd| {
            self.barrier(cmd, state, copy_state);
            // SAFETY: buffer is large enough for the mip.
            unsafe {
                device.raw.cmd_copy_image_to_buffer(
                    cmd,
                    self.raw,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    buffer.raw,
                    &[
                        copy_region(&level, aspect).image_subresource(vk::ImageSubresourceLayers {
                            aspect_mask: aspect,
                            mip_level: mip,
                            base_array_layer: 0,
                            layer_count: 1,
                        }),
                    ],
                )
            };
            self.barrier(cmd, copy_state, (state.0, state.1, state.2));
            crate::sync::transfer_to_host_barrier(&device.raw, cmd);
        })?;
        buffer
            .mapped()
            .map(|m| m.to_vec())
            .ok_or_else(|| CoreError::Invalid("readback memory is not host-visible".into()))
    }

    /// Records a whole-image layout transition / memory barrier from `src` to `dst`
    /// (stage, access, layout).
    pub fn barrier(
        &self,
        cmd: vk::CommandBuffer,
        src: (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout),
        dst: (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout),
    ) {
        let b = vk::ImageMemoryBarrier2::default()
            .src_stage_mask(src.0)
            .src_access_mask(src.1)
            .old_layout(src.2)
            .dst_stage_mask(dst.0)
            .dst_access_mask(dst.1)
            .new_layout(dst.2)
            .image(self.raw)
            .subresource_range(self.full_range());
        let dep = vk::DependencyInfo::default().image_memory_barriers(std::slice::from_ref(&b));
        // SAFETY: `cmd` is recording and the image belongs to this device.
        unsafe { self.device.raw.cmd_pipeline_barrier2(cmd, &dep) };
    }

    /// The mapped bytes of mip 0 of a host-readable image and their row pitch; `None` for an
    /// optimally tiled image. Read them only after the GPU finished writing and a barrier
    /// made the writes visible to the host in the `GENERAL` layout.
    pub fn host_texels(&self) -> Option<(&[u8], usize)> {
        let layout = self.host_layout?;
        let mapped = self.allocation.as_ref()?.mapped_slice()?;
        let start = usize::try_from(layout.offset).ok()?;
        let end = start.checked_add(usize::try_from(layout.size).ok()?)?;
        Some((
            mapped.get(start..end)?,
            usize::try_from(layout.row_pitch).ok()?,
        ))
    }

    /// Bytes of device memory bound to the image.
    pub fn memory_size(&self) -> u64 {
        self.allocation.as_ref().map_or(0, Allocation::size)
    }

    /// The subresource range of every aspect and mip.
    pub fn full_range(&self) -> vk::ImageSubresourceRange {
        full_range(&self.desc)
    }
}

/// The subresource range of every aspect and mip of an image of this shape.
pub fn full_range(desc: &ImageDesc) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: format::aspect(desc.format),
        base_mip_level: 0,
        level_count: desc.mip_levels.max(1),
        base_array_layer: 0,
        layer_count: 1,
    }
}

/// A buffer/image copy of all of mip 0, tightly packed.
pub fn copy_region(desc: &ImageDesc, aspect: vk::ImageAspectFlags) -> vk::BufferImageCopy {
    vk::BufferImageCopy::default()
        .image_subresource(vk::ImageSubresourceLayers {
            aspect_mask: aspect,
            mip_level: 0,
            base_array_layer: 0,
            layer_count: 1,
        })
        .image_extent(vk::Extent3D {
            width: desc.width,
            height: desc.height,
            depth: 1,
        })
}

impl Drop for Image {
    fn drop(&mut self) {
        // SAFETY: the owner guarantees the GPU no longer uses the image.
        unsafe {
            if self.view != vk::ImageView::null() {
                self.device.raw.destroy_image_view(self.view, None);
                self.device.count_destroyed();
            }
            self.device.raw.destroy_image(self.raw, None);
        }
        self.device.count_destroyed();
        if let Some(a) = self.allocation.take() {
            self.device.count_freed(a.size());
            let _ = self.device.allocator().free(a);
        }
    }
}
