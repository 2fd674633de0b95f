//! Fences, owned and destroyed with the device handle they came from.

use crate::device::{Device, DeviceShared};
use crate::error::{Result, VkContext};
use ash::vk;
use std::sync::Arc;

/// A fence that destroys itself.
pub struct Fence {
    device: Arc<DeviceShared>,
    /// The raw fence.
    pub raw: vk::Fence,
}

impl Fence {
    /// Creates an unsignalled fence.
    pub fn new(device: &Device, name: &str) -> Result<Fence> {
        // SAFETY: valid device.
        let raw = unsafe {
            device
                .raw
                .create_fence(&vk::FenceCreateInfo::default(), None)
        }
        .vk("vkCreateFence")?;
        device.count_created();
        device.set_name(raw, name);
        Ok(Fence {
            device: device.shared().clone(),
            raw,
        })
    }

    /// Waits until the fence is signalled.
    pub fn wait(&self) -> Result<()> {
        // SAFETY: the fence belongs to this device.
        unsafe { self.device.raw.wait_for_fences(&[self.raw], true, u64::MAX) }
            .vk("vkWaitForFences")
    }

    /// Resets the fence to unsignalled.
    pub fn reset(&self) -> Result<()> {
        // SAFETY: the fence is not in use by a pending submission.
        unsafe { self.device.raw.reset_fences(&[self.raw]) }.vk("vkResetFences")
    }
}

impl Drop for Fence {
    fn drop(&mut self) {
        // SAFETY: nothing waits on the fence any more.
        unsafe { self.device.raw.destroy_fence(self.raw, None) };
        self.device.count_destroyed();
    }
}

/// Records a barrier that makes transfer writes visible to host reads (before readback).
pub fn transfer_to_host_barrier(device: &ash::Device, cmd: vk::CommandBuffer) {
    let to_host = vk::MemoryBarrier2::default()
        .src_stage_mask(vk::PipelineStageFlags2::COPY)
        .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
        .dst_stage_mask(vk::PipelineStageFlags2::HOST)
        .dst_access_mask(vk::AccessFlags2::HOST_READ);
    let dep = vk::DependencyInfo::default().memory_barriers(std::slice::from_ref(&to_host));
    // SAFETY: `cmd` is recording on `device`.
    unsafe { device.cmd_pipeline_barrier2(cmd, &dep) };
}
