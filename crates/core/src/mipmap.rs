//! Uploading a texture with a full mip chain, generated on the GPU by linear blits.

use crate::buffer::Buffer;
use crate::device::Device;
use crate::error::{CoreError, Result};
use crate::format;
use crate::image::{copy_region, Image, ImageDesc};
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
const TRANSFER_SRC: State = (
    vk::PipelineStageFlags2::ALL_TRANSFER,
    vk::AccessFlags2::TRANSFER_READ,
    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
);
const SHADER_READ: State = (
    vk::PipelineStageFlags2::from_raw(
        vk::PipelineStageFlags2::FRAGMENT_SHADER.as_raw()
            | vk::PipelineStageFlags2::COMPUTE_SHADER.as_raw(),
    ),
    vk::AccessFlags2::SHADER_SAMPLED_READ,
    vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
);

fn mip_barrier(
    image: &Image,
    mip: u32,
    src: State,
    dst: State,
) -> vk::ImageMemoryBarrier2<'static> {
    vk::ImageMemoryBarrier2::default()
        .src_stage_mask(src.0)
        .src_access_mask(src.1)
        .old_layout(src.2)
        .dst_stage_mask(dst.0)
        .dst_access_mask(dst.1)
        .new_layout(dst.2)
        .image(image.raw)
        .subresource_range(vk::ImageSubresourceRange {
            aspect_mask: format::primary_aspect(image.desc.format),
            base_mip_level: mip,
            level_count: 1,
            base_array_layer: 0,
            layer_count: 1,
        })
}

fn mip_extent(size: u32, mip: u32) -> i32 {
    (size >> mip).max(1) as i32
}

impl Image {
    /// Creates a sampled colour image from `data` (tightly packed mip 0) with a full mip
    /// chain made by linear blits, left in `SHADER_READ_ONLY_OPTIMAL`. The format must
    /// support linear blits (8-bit RGBA UNORM/SRGB do everywhere).
    pub fn with_mipmapped_data(
        device: &Device,
        name: &str,
        desc: ImageDesc,
        data: &[u8],
    ) -> Result<Image> {
        upload(device, name, desc, data, mip_count(desc.width, desc.height))
    }
}

/// Creates a sampled image from `data` (tightly packed mip 0) with `mip_levels` mips, the
/// ones past 0 made by linear blits, left in `SHADER_READ_ONLY_OPTIMAL` for fragment and
/// compute shaders. [`Image::with_data`] is the one-mip case.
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
    desc.usage |= vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::SAMPLED;
    if desc.mip_levels > 1 {
        desc.usage |= vk::ImageUsageFlags::TRANSFER_SRC;
    }
    let aspect = format::primary_aspect(desc.format);
    let image = Image::new(device, name, desc)?;
    let staging = Buffer::staging(device, &format!("{name} (staging)"), data)?;
    let undefined = (
        vk::PipelineStageFlags2::NONE,
        vk::AccessFlags2::NONE,
        vk::ImageLayout::UNDEFINED,
    );
    device.one_shot(|cmd| {
        image.barrier(cmd, undefined, TRANSFER_DST);
        let barrier = |b: &[vk::ImageMemoryBarrier2<'_>]| {
            let dep = vk::DependencyInfo::default().image_memory_barriers(b);
            // SAFETY: recording; the barriers name this image's mips.
            unsafe { device.raw.cmd_pipeline_barrier2(cmd, &dep) };
        };
        // SAFETY: the staging buffer holds the whole mip 0.
        unsafe {
            device.raw.cmd_copy_buffer_to_image(
                cmd,
                staging.raw,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[copy_region(&desc, aspect)],
            )
        };
        for mip in 1..desc.mip_levels {
            barrier(&[mip_barrier(&image, mip - 1, TRANSFER_DST, TRANSFER_SRC)]);
            let layers = |m: u32| vk::ImageSubresourceLayers {
                aspect_mask: aspect,
                mip_level: m,
                base_array_layer: 0,
                layer_count: 1,
            };
            let corner = |m: u32| vk::Offset3D {
                x: mip_extent(desc.width, m),
                y: mip_extent(desc.height, m),
                z: 1,
            };
            let blit = vk::ImageBlit {
                src_subresource: layers(mip - 1),
                src_offsets: [vk::Offset3D::default(), corner(mip - 1)],
                dst_subresource: layers(mip),
                dst_offsets: [vk::Offset3D::default(), corner(mip)],
            };
            // SAFETY: mip - 1 is TRANSFER_SRC, mip is TRANSFER_DST.
            unsafe {
                device.raw.cmd_blit_image(
                    cmd,
                    image.raw,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    image.raw,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[blit],
                    vk::Filter::LINEAR,
                )
            };
            barrier(&[mip_barrier(&image, mip - 1, TRANSFER_SRC, SHADER_READ)]);
        }
        barrier(&[mip_barrier(
            &image,
            desc.mip_levels - 1,
            TRANSFER_DST,
            SHADER_READ,
        )]);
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
