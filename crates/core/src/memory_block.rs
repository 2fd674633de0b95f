//! Device memory of its own, outside the allocator's blocks: freed, and on a CPU device
//! returned to the operating system, as soon as it is dropped (memory that several images
//! share, whose owner frees it after them).

use crate::device::{Device, DeviceShared};
use crate::error::{CoreError, Result, VkContext};
use ash::vk;
use std::sync::Arc;

/// A `vkAllocateMemory` allocation, freed on drop.
pub(crate) struct MemoryBlock {
    device: Arc<DeviceShared>,
    /// The memory.
    pub raw: vk::DeviceMemory,
    /// Its size in bytes.
    pub size: u64,
}

impl MemoryBlock {
    /// Allocates `requirements.size` bytes of a device-local memory type among
    /// `requirements.memory_type_bits` (any allowed type where none is device-local).
    pub(crate) fn new(
        device: &Device,
        name: &str,
        requirements: vk::MemoryRequirements,
    ) -> Result<MemoryBlock> {
        // SAFETY: the physical device comes from this instance.
        let properties = unsafe {
            device
                .instance()
                .get_physical_device_memory_properties(device.physical)
        };
        let types = &properties.memory_types[..properties.memory_type_count as usize];
        let allowed = |i: usize| requirements.memory_type_bits & (1 << i) != 0;
        let index = (0..types.len())
            .find(|&i| {
                allowed(i)
                    && types[i]
                        .property_flags
                        .contains(vk::MemoryPropertyFlags::DEVICE_LOCAL)
            })
            .or_else(|| (0..types.len()).find(|&i| allowed(i)))
            .ok_or_else(|| CoreError::Allocation {
                name: name.into(),
                reason: format!(
                    "no memory type among bits {:#x}",
                    requirements.memory_type_bits
                ),
            })?;
        let info = vk::MemoryAllocateInfo::default()
            .allocation_size(requirements.size)
            .memory_type_index(index as u32);
        // SAFETY: valid allocate info for this device.
        let raw = unsafe { device.raw.allocate_memory(&info, None) }
            .vk("vkAllocateMemory")
            .map_err(|e| e.within(format!("{name} ({} bytes)", requirements.size)))?;
        device.count_created();
        device.count_allocated(requirements.size);
        device.set_name(raw, name);
        Ok(MemoryBlock {
            device: device.shared().clone(),
            raw,
            size: requirements.size,
        })
    }
}

impl Drop for MemoryBlock {
    fn drop(&mut self) {
        // SAFETY: the owner destroyed everything bound to this memory first.
        unsafe { self.device.raw.free_memory(self.raw, None) };
        self.device.count_destroyed();
        self.device.count_freed(self.size);
    }
}
