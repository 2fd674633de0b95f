//! Facts about the image formats sumi uses: texel size and aspect.

use ash::vk;

/// Bytes per texel of an uncompressed format, or `None` for formats sumi does not handle.
/// For combined depth/stencil formats this is the depth plane's copy size.
pub fn texel_size(format: vk::Format) -> Option<u32> {
    use vk::Format as F;
    Some(match format {
        F::R8_UNORM | F::R8_UINT | F::R8_SRGB | F::S8_UINT => 1,
        F::R8G8_UNORM
        | F::R8G8_UINT
        | F::R16_SFLOAT
        | F::R16_UNORM
        | F::R16_UINT
        | F::D16_UNORM => 2,
        F::R8G8B8A8_UNORM
        | F::R8G8B8A8_SRGB
        | F::B8G8R8A8_UNORM
        | F::B8G8R8A8_SRGB
        | F::R8G8B8A8_UINT
        | F::A2B10G10R10_UNORM_PACK32
        | F::A2R10G10B10_UNORM_PACK32
        | F::B10G11R11_UFLOAT_PACK32
        | F::R16G16_SFLOAT
        | F::R16G16_UNORM
        | F::R16G16_UINT
        | F::R32_SFLOAT
        | F::R32_UINT
        | F::D32_SFLOAT
        | F::D24_UNORM_S8_UINT
        | F::D32_SFLOAT_S8_UINT
        | F::X8_D24_UNORM_PACK32 => 4,
        F::R16G16B16A16_SFLOAT | F::R16G16B16A16_UNORM | F::R32G32_SFLOAT | F::R32G32_UINT => 8,
        F::R32G32B32A32_SFLOAT | F::R32G32B32A32_UINT => 16,
        _ => return None,
    })
}

/// Whether the format has a depth component.
pub fn has_depth(format: vk::Format) -> bool {
    use vk::Format as F;
    matches!(
        format,
        F::D16_UNORM
            | F::D32_SFLOAT
            | F::D24_UNORM_S8_UINT
            | F::D32_SFLOAT_S8_UINT
            | F::X8_D24_UNORM_PACK32
            | F::D16_UNORM_S8_UINT
    )
}

/// Whether the format has a stencil component.
pub fn has_stencil(format: vk::Format) -> bool {
    use vk::Format as F;
    matches!(
        format,
        F::S8_UINT | F::D24_UNORM_S8_UINT | F::D32_SFLOAT_S8_UINT | F::D16_UNORM_S8_UINT
    )
}

/// The full aspect mask of an image of this format.
pub fn aspect(format: vk::Format) -> vk::ImageAspectFlags {
    let mut a = vk::ImageAspectFlags::empty();
    if has_depth(format) {
        a |= vk::ImageAspectFlags::DEPTH;
    }
    if has_stencil(format) {
        a |= vk::ImageAspectFlags::STENCIL;
    }
    if a.is_empty() {
        vk::ImageAspectFlags::COLOR
    } else {
        a
    }
}

/// The aspect a shader samples or a copy reads: depth for depth formats, else colour.
pub fn primary_aspect(format: vk::Format) -> vk::ImageAspectFlags {
    if has_depth(format) {
        vk::ImageAspectFlags::DEPTH
    } else if has_stencil(format) {
        vk::ImageAspectFlags::STENCIL
    } else {
        vk::ImageAspectFlags::COLOR
    }
}

/// Bytes per texel of one `aspect` of `format` as a buffer copy lays it out (depth of
/// D32_SFLOAT_S8_UINT: 4, its stencil: 1), or `None` when the format lacks the aspect.
pub fn aspect_texel_size(format: vk::Format, aspect: vk::ImageAspectFlags) -> Option<u32> {
    use vk::Format as F;
    if aspect == vk::ImageAspectFlags::STENCIL {
        return has_stencil(format).then_some(1);
    }
    if aspect == vk::ImageAspectFlags::DEPTH {
        return match format {
            F::D16_UNORM | F::D16_UNORM_S8_UINT => Some(2),
            F::D32_SFLOAT
            | F::D32_SFLOAT_S8_UINT
            | F::X8_D24_UNORM_PACK32
            | F::D24_UNORM_S8_UINT => Some(4),
            _ => None,
        };
    }
    if aspect == vk::ImageAspectFlags::COLOR && !has_depth(format) && !has_stencil(format) {
        return texel_size(format);
    }
    None
}
