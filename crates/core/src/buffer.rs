//! Buffers backed by gpu-allocator memory, destroyed on drop.

use crate::device::{Device, DeviceShared};
use crate::error::{CoreError, Result, VkContext};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
pub use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// What a buffer is for and where its memory lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BufferDesc {
    /// Size in bytes (at least 1).
    pub size: u64,
    /// How it is used.
    pub usage: vk::BufferUsageFlags,
    /// GPU-only, CPU-to-GPU (upload) or GPU-to-CPU (readback).
    pub location: MemoryLocation,
}

/// A buffer and its memory.
pub struct Buffer {
    device: Arc<DeviceShared>,
    /// The raw buffer.
    pub raw: vk::Buffer,
    allocation: Option<Allocation>,
    /// How it was created.
    pub desc: BufferDesc,
}

impl Buffer {
    /// Creates a named buffer. Errors name the buffer, its size, and the Vulkan result or
    /// allocator message.
    pub fn new(device: &Device, name: &str, desc: BufferDesc) -> Result<Buffer> {
        if desc.size == 0 {
            return Err(CoreError::Invalid(format!("buffer {name:?} has size 0")));
        }
        Buffer::create(device, name, desc).map_err(|e| {
            e.within(format!(
                "buffer {name:?} ({})",
                crate::budget::size_text(desc.size)
            ))
        })
    }

    fn create(device: &Device, name: &str, desc: BufferDesc) -> Result<Buffer> {
        let info = vk::BufferCreateInfo::default()
            .size(desc.size)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: valid create info.
        let raw = unsafe { device.raw.create_buffer(&info, None) }.vk("vkCreateBuffer")?;
        device.count_created();
        device.set_name(raw, name);
        // SAFETY: `raw` was just created on this device.
        let requirements = unsafe { device.raw.get_buffer_memory_requirements(raw) };
        let allocation = device.allocator().allocate(&AllocationCreateDesc {
            name,
            requirements,
            location: desc.location,
            linear: true,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        });
        let allocation = match allocation {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: unbound, unused buffer.
                unsafe { device.raw.destroy_buffer(raw, None) };
                device.count_destroyed();
                return Err(CoreError::Allocation {
                    name: name.into(),
                    reason: e.to_string(),
                });
            }
        };
        device.count_allocated(allocation.size());
        let buffer = Buffer {
            device: device.shared().clone(),
            raw,
            allocation: Some(allocation),
            desc,
        };
        let alloc = buffer.allocation()?;
        // SAFETY: memory and offset come from an allocation made for these requirements.
        unsafe {
            device
                .raw
                .bind_buffer_memory(raw, alloc.memory(), alloc.offset())
        }
        .vk("vkBindBufferMemory")?;
        Ok(buffer)
    }

    /// Creates a GPU buffer holding `data` (through a staging copy when the memory is not
    /// host-visible).
    pub fn with_data(
        device: &Device,
        name: &str,
        usage: vk::BufferUsageFlags,
        data: &[u8],
    ) -> Result<Buffer> {
        let desc = BufferDesc {
            size: data.len().max(1) as u64,
            usage: usage | vk::BufferUsageFlags::TRANSFER_DST,
            location: MemoryLocation::GpuOnly,
        };
        let mut buffer = Buffer::new(device, name, desc)?;
        if buffer.write(0, data).is_ok() {
            return Ok(buffer);
        }
        let staging = Buffer::staging(device, &format!("{name} (staging)"), data)?;
        device.one_shot(|cmd| {
            let region = vk::BufferCopy::default().size(data.len() as u64);
            // SAFETY: both buffers are valid and large enough.
            unsafe {
                device
                    .raw
                    .cmd_copy_buffer(cmd, staging.raw, buffer.raw, &[region])
            };
        })?;
        Ok(buffer)
    }

    /// A host-visible transfer-source buffer holding `data`.
    pub fn staging(device: &Device, name: &str, data: &[u8]) -> Result<Buffer> {
        let mut staging = Buffer::new(
            device,
            name,
            BufferDesc {
                size: data.len().max(1) as u64,
                usage: vk::BufferUsageFlags::TRANSFER_SRC,
                location: MemoryLocation::CpuToGpu,
            },
        )?;
        staging.write(0, data)?;
        Ok(staging)
    }

    /// The mapped bytes, when the memory is host-visible.
    pub fn mapped(&self) -> Option<&[u8]> {
        self.allocation
            .as_ref()?
            .mapped_slice()
            .map(|s| &s[..self.desc.size as usize])
    }

    /// Copies `data` into the mapped memory at `offset`.
    pub fn write(&mut self, offset: u64, data: &[u8]) -> Result<()> {
        let size = self.desc.size;
        let end = offset
            .checked_add(data.len() as u64)
            .filter(|&end| end <= size)
            .ok_or_else(|| {
                CoreError::Invalid(format!(
                    "write of {} bytes at {offset} past a {size}-byte buffer",
                    data.len()
                ))
            })?;
        let slice = self
            .allocation
            .as_mut()
            .and_then(|a| a.mapped_slice_mut())
            .ok_or_else(|| CoreError::Invalid("buffer memory is not host-visible".into()))?;
        slice[offset as usize..end as usize].copy_from_slice(data);
        Ok(())
    }

    /// Bytes of device memory bound to the buffer.
    pub fn memory_size(&self) -> u64 {
        self.allocation.as_ref().map_or(0, Allocation::size)
    }

    fn allocation(&self) -> Result<&Allocation> {
        self.allocation
            .as_ref()
            .ok_or_else(|| CoreError::Invalid("buffer has no memory".into()))
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        // SAFETY: the owner guarantees the GPU no longer uses the buffer.
        unsafe { self.device.raw.destroy_buffer(self.raw, None) };
        self.device.count_destroyed();
        if let Some(a) = self.allocation.take() {
            self.device.count_freed(a.size());
            let _ = self.device.allocator().free(a);
        }
    }
}
