//! The device memory a graph's frame allocates: its transient images and buffers and the
//! readback buffers of what it reads back, before anything is allocated.

use super::aliasing::{Lifetime, Placement};
use super::builder::{RenderGraph, ResourceKind};
use super::compile::compile;
use super::execute::readback_region_size;
use crate::budget::{memory_texel_size, EstimatedImage, MemoryEstimate};
use crate::error::Result;
use crate::image::ImageDesc;

/// The offset alignment the estimate gives each shared image (drivers ask 4 to 64 KiB).
const ESTIMATE_ALIGNMENT: u64 = 64 << 10;

impl RenderGraph<'_> {
    /// Estimates the device memory this graph's frame allocates: every transient image the
    /// compiled graph keeps (width x height x [`memory_texel_size`]), every transient buffer,
    /// and a readback buffer for each readback. Culled resources are not counted; imported
    /// ones belong to the host. The images that are not read back share memory by their
    /// lifetimes ([`MemoryEstimate::shared_image_bytes`], with a 64 KiB alignment each).
    /// Nothing is allocated.
    pub fn memory_estimate(&self) -> Result<MemoryEstimate> {
        let compiled = compile(self)?;
        let mut estimate = MemoryEstimate::default();
        let mut shared = Vec::new();
        for (r, node) in self.resources.iter().enumerate() {
            if !compiled.used[r] {
                continue;
            }
            match &node.kind {
                ResourceKind::TransientImage(t) => {
                    let bytes = u64::from(t.width)
                        * u64::from(t.height)
                        * u64::from(memory_texel_size(t.format));
                    estimate.images.push(EstimatedImage {
                        name: node.name.clone(),
                        format: t.format,
                        width: t.width,
                        height: t.height,
                        bytes,
                    });
                    let read_back = self.readbacks.iter().any(|(x, _)| x.0 as usize == r);
                    match compiled.lifetimes[r] {
                        Some((first, last)) if !read_back => shared.push(Lifetime {
                            size: bytes,
                            alignment: ESTIMATE_ALIGNMENT,
                            first,
                            last,
                        }),
                        _ => estimate.shared_image_bytes += bytes,
                    }
                }
                ResourceKind::TransientBuffer { size } => estimate.buffer_bytes += size,
                _ => {}
            }
        }
        estimate.shared_image_bytes += Placement::of(&shared).size;
        for &(resource, region) in &self.readbacks {
            let desc = match &self.resources[resource.0 as usize].kind {
                ResourceKind::TransientImage(t) => {
                    ImageDesc::new(t.format, t.width, t.height, Default::default())
                }
                ResourceKind::ImportedImage(i) => i.desc,
                _ => continue,
            };
            let bytes = match region {
                None => desc.byte_size().unwrap_or(0),
                Some(r) => readback_region_size(&desc, &r).unwrap_or(0),
            };
            estimate.readback_bytes += bytes;
        }
        Ok(estimate)
    }
}

#[cfg(test)]
mod tests {
    use super::super::{ClearValue, LoadOp, PassKind, ReadbackRegion, TransientImage};
    use super::*;
    use ash::vk;

    #[test]
    fn the_estimate_is_the_sum_of_the_formats_of_the_used_images_and_readbacks() {
        let (w, h) = (1920u32, 1080u32);
        let mut g = RenderGraph::new();
        let image = |g: &mut RenderGraph<'_>, name: &str, format| {
            g.create_image(
                name,
                TransientImage {
                    format,
                    width: w,
                    height: h,
                },
            )
        };
        let mut targets: Vec<_> = (0..6)
            .map(|i| image(&mut g, &format!("gbuffer {i}"), vk::Format::R8G8B8A8_UNORM))
            .collect();
        let mut depth = image(&mut g, "scene depth", vk::Format::D32_SFLOAT_S8_UINT);
        let mut hdr = image(&mut g, "hdr", vk::Format::R16G16B16A16_SFLOAT);
        let mut unused = image(&mut g, "culled", vk::Format::R32G32B32A32_SFLOAT);
        let mut pass = g.add_pass("base", PassKind::Raster);
        for t in &mut targets {
            pass.color(t, LoadOp::Clear(ClearValue::Color([0.0; 4])));
        }
        pass.depth(&mut depth, LoadOp::Clear(ClearValue::DepthStencil(1.0, 0)));
        let mut light = g.add_pass("light", PassKind::Compute);
        light
            .bind_sampled(0, &targets[0])
            .bind_sampled(1, &depth)
            .bind_storage_write(2, &mut hdr);
        g.add_pass("culled pass", PassKind::Raster)
            .color(&mut unused, LoadOp::Clear(ClearValue::Color([0.0; 4])));
        g.readback(&hdr);
        g.readback_region(
            &depth,
            ReadbackRegion {
                aspect: vk::ImageAspectFlags::STENCIL,
                offset: [0, 0],
                extent: [w, h],
            },
        );
        let e = g.memory_estimate().unwrap();
        let pixels = u64::from(w) * u64::from(h);
        assert_eq!(e.images.len(), 8, "the culled image is not counted");
        assert_eq!(e.image_bytes(), pixels * (6 * 4 + 8 + 8));
        assert_eq!(e.readback_bytes, pixels * (8 + 1));
        // Nothing dies before another image is born: no memory is shared.
        assert!(e.shared_image_bytes >= e.image_bytes());
        assert!(e.shared_image_bytes < e.image_bytes() + 8 * ESTIMATE_ALIGNMENT);
        assert_eq!(e.total(), e.shared_image_bytes + pixels * (8 + 1));
        assert_eq!(e.largest_image().map(|i| i.width), Some(w));
    }
}
