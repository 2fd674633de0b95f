//! Scene textures on the GPU: images uploaded once per colour space with mips, samplers
//! deduplicated by description, and a 1x1 white fallback for empty slots.

use crate::error::Result;
use crate::scene::{Filter, ImageData, SamplerInfo, Scene, TextureRef, Wrap};
use std::collections::HashMap;
use sumi_core::vk;
use sumi_core::{Device, Image, ImageDesc, Sampler, SamplerDesc};

/// Uploaded images and samplers of a scene.
pub struct GpuTextures {
    images: HashMap<(usize, bool), Image>,
    samplers: HashMap<SamplerInfo, Sampler>,
    white: Image,
    fallback_sampler: Sampler,
}

fn vk_filter(f: Filter) -> vk::Filter {
    match f {
        Filter::Nearest => vk::Filter::NEAREST,
        Filter::Linear => vk::Filter::LINEAR,
    }
}

fn vk_wrap(w: Wrap) -> vk::SamplerAddressMode {
    match w {
        Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
        Wrap::MirroredRepeat => vk::SamplerAddressMode::MIRRORED_REPEAT,
        Wrap::ClampToEdge => vk::SamplerAddressMode::CLAMP_TO_EDGE,
    }
}

/// The sampler description of a glTF sampler.
pub fn sampler_desc(info: &SamplerInfo) -> SamplerDesc {
    SamplerDesc {
        mag_filter: vk_filter(info.mag),
        min_filter: vk_filter(info.min),
        mipmap_mode: match info.mipmap {
            Some(Filter::Nearest) => vk::SamplerMipmapMode::NEAREST,
            _ => vk::SamplerMipmapMode::LINEAR,
        },
        address_mode: [vk_wrap(info.wrap_u), vk_wrap(info.wrap_v)],
        max_lod: if info.mipmap.is_some() { u8::MAX } else { 0 },
    }
}

fn upload(device: &Device, image: &ImageData, srgb: bool) -> Result<Image> {
    let format = if srgb {
        vk::Format::R8G8B8A8_SRGB
    } else {
        vk::Format::R8G8B8A8_UNORM
    };
    let desc = ImageDesc::new(
        format,
        image.width,
        image.height,
        vk::ImageUsageFlags::SAMPLED,
    );
    let space = if srgb { "sRGB" } else { "linear" };
    Ok(Image::with_mipmapped_data(
        device,
        &format!("{} ({space})", image.name),
        desc,
        &image.rgba8,
    )?)
}

impl GpuTextures {
    /// Uploads every (image, colour space) that `uses` names, once.
    pub fn new(
        device: &Device,
        scene: &Scene,
        uses: impl IntoIterator<Item = (TextureRef, bool)>,
    ) -> Result<GpuTextures> {
        let mut images = HashMap::new();
        let mut samplers = HashMap::new();
        for (r, srgb) in uses {
            let Some(texture) = scene.textures.get(r.texture) else {
                continue;
            };
            let key = (texture.image, srgb);
            if let (std::collections::hash_map::Entry::Vacant(slot), Some(data)) =
                (images.entry(key), scene.images.get(texture.image))
            {
                slot.insert(upload(device, data, srgb)?);
            }
            if !samplers.contains_key(&texture.sampler) {
                let name = format!("scene sampler {}", samplers.len());
                let sampler = Sampler::new(device, &name, sampler_desc(&texture.sampler))?;
                samplers.insert(texture.sampler, sampler);
            }
        }
        let white_desc = ImageDesc::new(
            vk::Format::R8G8B8A8_UNORM,
            1,
            1,
            vk::ImageUsageFlags::SAMPLED,
        );
        Ok(GpuTextures {
            images,
            samplers,
            white: Image::with_data(device, "white 1x1", white_desc, &[255; 4])?,
            fallback_sampler: Sampler::new(device, "fallback sampler", SamplerDesc::NEAREST_CLAMP)?,
        })
    }

    /// The view and sampler of `r` in the given colour space, or the white fallback.
    pub fn get(
        &self,
        scene: &Scene,
        r: Option<&TextureRef>,
        srgb: bool,
    ) -> (vk::ImageView, vk::Sampler) {
        let found = r.and_then(|r| scene.textures.get(r.texture)).and_then(|t| {
            let image = self.images.get(&(t.image, srgb))?;
            let sampler = self.samplers.get(&t.sampler)?;
            Some((image.view, sampler.raw))
        });
        found.unwrap_or((self.white.view, self.fallback_sampler.raw))
    }

    /// Number of uploaded images (each colour space counts once).
    pub fn image_count(&self) -> usize {
        self.images.len()
    }
}
