//! Uploading a texture with a full mip chain (made on the CPU, `crate::mip_chain`).

use crate::buffer::Buffer;
use crate::device::Device;
use crate::error::{CoreError, Result};
use crate::format;
use crate::image::{Image, ImageDesc};
use crate::mip_chain::mip_chain_rgba8;
use ash::vk;

/// Number of mips of a full chain for a `width` x `height` image.
pub fn mip_count(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

type State = (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout);

const TRANSFER_DST: State = (
    vk::PipelineStageFlags2::ALL_TRANSFER,
    vk::AccessFlags2::TRANSFER_WRITE,
    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
);
const SHADER_READ: State = (
    vk::PipelineStageFlags2::from_raw(
        vk::PipelineStageFlags2::FRAGMENT_SHADER.as_raw()
            | vk::PipelineStageFlags2::COMPUTE_SHADER.as_raw(),
    ),
    vk::AccessFlags2::SHADER_SAMPLED_READ,
    vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
);

fn mip_extent(size: u32, mip: u32) -> u32 {
    (size >> mip).max(1)
}

impl Image {
    /// Creates a sampled colour image from `data` (tightly packed mip 0) with a full mip
    /// chain made on the CPU by the filter of a linear blit ([`crate::mip_chain`]), left in
    /// `SHADER_READ_ONLY_OPTIMAL`. The format must be 8-bit RGBA, UNORM or SRGB.
    pub fn with_mipmapped_data(
        device: &Device,
        name: &str,
        desc: ImageDesc,
        data: &[u8],
    ) -> Result<Image> {
        upload(device, name, desc, data, mip_count(desc.width, desc.height))
    }
}

/// Creates a sampled image from `data` (tightly packed mip 0) with `mip_levels` mips (the
/// ones past 0 made on the CPU: 8-bit RGBA formats only), left in `SHADER_READ_ONLY_OPTIMAL`
/// for fragment and compute shaders. [`Image::with_data`] is the one-mip case. One staging
/// buffer holds every level; one submission copies them.
pub(crate) fn upload(
    device: &Device,
    name: &str,
    mut desc: ImageDesc,
    data: &[u8],
    mip_levels: u32,
) -> Result<Image> {
    let expected = desc.byte_size()?;
    if data.len() as u64 != expected {
        return Err(CoreError::Invalid(format!(
            "image {name:?}: {} bytes of data for {expected} expected",
            data.len()
        )));
    }
    desc.mip_levels = mip_levels.max(1);
    let levels = if desc.mip_levels > 1 {
        let srgb = match desc.format {
            vk::Format::R8G8B8A8_SRGB => true,
            vk::Format::R8G8B8A8_UNORM => false,
            other => {
                return Err(CoreError::Invalid(format!(
                    "image {name:?}: mips are made for 8-bit RGBA images, not {other:?}"
                )))
            }
        };
        mip_chain_rgba8(data, desc.width, desc.height, desc.mip_levels, srgb)
    } else {
        vec![data.to_vec()]
    };
    desc.usage |= vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::SAMPLED;
    let aspect = format::primary_aspect(desc.format);
    let image = Image::new(device, name, desc)?;
    let staging = Buffer::staging(device, &format!("{name} (staging)"), &levels.concat())?;
    let mut offset = 0u64;
    let regions: Vec<vk::BufferImageCopy> = levels
        .iter()
        .enumerate()
        .map(|(mip, bytes)| {
            let mip = mip as u32;
            let region = vk::BufferImageCopy::default()
                .buffer_offset(offset)
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: aspect,
                    mip_level: mip,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_extent(vk::Extent3D {
                    width: mip_extent(desc.width, mip),
                    height: mip_extent(desc.height, mip),
                    depth: 1,
                });
            offset += bytes.len() as u64;
            region
        })
        .collect();
    let undefined = (
        vk::PipelineStageFlags2::NONE,
        vk::AccessFlags2::NONE,
        vk::ImageLayout::UNDEFINED,
    );
    device.one_shot(|cmd| {
        image.barrier(cmd, undefined, TRANSFER_DST);
        // SAFETY: the staging buffer holds every level, tightly packed, at these offsets.
        unsafe {
            device.raw.cmd_copy_buffer_to_image(
                cmd,
                staging.raw,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &regions,
            )
        };
        image.barrier(cmd, TRANSFER_DST, SHADER_READ);
    })?;
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::mip_count;

    #[test]
    fn mip_counts() {
        assert_eq!(mip_count(1, 1), 1);
        assert_eq!(mip_count(2, 1), 2);
        assert_eq!(mip_count(256, 256), 9);
        assert_eq!(mip_count(300, 20), 9);
        assert_eq!(mip_count(1024, 512), 11);
    }
}
