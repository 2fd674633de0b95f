//! Mipmapped textures on lavapipe with validation: every level the CPU makes
//! (`sumi_core::mip_chain`) lands in its mip of the image, for sRGB and UNORM, square and
//! non-square, odd sizes included.

mod common;

use sumi_core::ash::vk;
use sumi_core::image::{Image, ImageDesc};
use sumi_core::mip_chain::mip_chain_rgba8;
use sumi_core::mipmap::mip_count;

const SHADER_READ: (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout) = (
    vk::PipelineStageFlags2::FRAGMENT_SHADER,
    vk::AccessFlags2::SHADER_SAMPLED_READ,
    vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
);

#[test]
fn every_mip_level_holds_the_cpu_chain() {
    let device = common::validated_device();
    for (w, h, format, srgb) in [
        (16, 8, vk::Format::R8G8B8A8_SRGB, true),
        (13, 5, vk::Format::R8G8B8A8_UNORM, false),
        (1, 7, vk::Format::R8G8B8A8_SRGB, true),
    ] {
        let data: Vec<u8> = (0..w * h * 4)
            .map(|i| ((i * 37 + i / 5) % 256) as u8)
            .collect();
        let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_SRC;
        let desc = ImageDesc::new(format, w, h, usage);
        let image = Image::with_mipmapped_data(&device, "mips", desc, &data).unwrap();
        let expected = mip_chain_rgba8(&data, w, h, mip_count(w, h), srgb);
        assert_eq!(expected.len() as u32, mip_count(w, h));
        for (mip, level) in expected.iter().enumerate() {
            let got = image
                .read_back_mip(&device, SHADER_READ, mip as u32)
                .unwrap();
            assert_eq!(&got, level, "{w}x{h} {format:?} mip {mip}");
        }
        assert!(image.read_back_mip(&device, SHADER_READ, 99).is_err());
    }
    common::drop_and_assert_clean(device);
}
