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
    }
}
