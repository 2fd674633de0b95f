//! Samplers, destroyed on drop.

use crate::device::{Device, DeviceShared};
use crate::error::{Result, VkContext};
use ash::vk;
use std::sync::Arc;

/// How a sampler filters and addresses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SamplerDesc {
    /// Magnification filter.
    pub mag_filter: vk::Filter,
    /// Minification filter.
    pub min_filter: vk::Filter,
    /// Mip filter.
    pub mipmap_mode: vk::SamplerMipmapMode,
    /// Addressing in U and V.
    pub address_mode: [vk::SamplerAddressMode; 2],
    /// Highest mip level sampled (0 = mip 0 only; `u8::MAX` = all).
    pub max_lod: u8,
}

impl SamplerDesc {
    /// Nearest filtering, clamped to the edge: for `texelFetch`-style reads.
    pub const NEAREST_CLAMP: SamplerDesc = SamplerDesc {
        mag_filter: vk::Filter::NEAREST,
        min_filter: vk::Filter::NEAREST,
        mipmap_mode: vk::SamplerMipmapMode::NEAREST,
        address_mode: [vk::SamplerAddressMode::CLAMP_TO_EDGE; 2],
        max_lod: u8::MAX,
    };
    /// Trilinear filtering, clamped to the edge.
    pub const LINEAR_CLAMP: SamplerDesc = SamplerDesc {
        mag_filter: vk::Filter::LINEAR,
        min_filter: vk::Filter::LINEAR,
        mipmap_mode: vk::SamplerMipmapMode::LINEAR,
        address_mode: [vk::SamplerAddressMode::CLAMP_TO_EDGE; 2],
        max_lod: u8::MAX,
    };
}

/// A sampler object.
pub struct Sampler {
    device: Arc<DeviceShared>,
    /// The raw sampler.
    pub raw: vk::Sampler,
    /// How it was created.
    pub desc: SamplerDesc,
}

impl Sampler {
    /// Creates a named sampler.
    pub fn new(device: &Device, name: &str, desc: SamplerDesc) -> Result<Sampler> {
        let max_lod = if desc.max_lod == u8::MAX {
            vk::LOD_CLAMP_NONE
        } else {
            f32::from(desc.max_lod)
        };
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(desc.mag_filter)
            .min_filter(desc.min_filter)
            .mipmap_mode(desc.mipmap_mode)
            .address_mode_u(desc.address_mode[0])
            .address_mode_v(desc.address_mode[1])
            .address_mode_w(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .max_lod(max_lod);
        // SAFETY: valid create info.
        let raw = unsafe { device.raw.create_sampler(&info, None) }.vk("vkCreateSampler")?;
        device.count_created();
        device.set_name(raw, name);
        Ok(Sampler {
            device: device.shared().clone(),
            raw,
            desc,
        })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        // SAFETY: the owner guarantees the GPU no longer uses the sampler.
        unsafe { self.device.raw.destroy_sampler(self.raw, None) };
        self.device.count_destroyed();
    }
}
