//! The resource budget of a frame: its estimated device memory (transient images and
//! readback buffers at the rendered size) against the device's limits, checked before
//! anything of the frame is allocated.

use super::FrameRequest;
use sumi_core::budget::check_budget;
use sumi_core::graph::{GraphExecutor, RenderGraph};
use sumi_core::Device;

/// The frame's size as a person asked for it: `1920x1080`, or with supersampling
/// `1920x1080 x supersample 8 (15360x8640)`.
pub fn size_label(request: &FrameRequest) -> String {
    let (w, h, n) = (request.width, request.height, request.supersample.max(1));
    match n {
        1 => format!("{w}x{h}"),
        _ => format!("{}x{} x supersample {n} ({w}x{h})", w / n, h / n),
    }
}

/// Refuses `graph` (a frame of `request`) when an image side exceeds
/// `maxImageDimension2D`, or when its estimated memory plus what the device already holds
/// outside `executor`'s pool (the scene's buffers and textures) exceeds the device-local
/// heap or its budget. One line naming the size, the estimate and the limit.
pub(crate) fn check(
    device: &Device,
    executor: &GraphExecutor,
    graph: &RenderGraph<'_>,
    request: &FrameRequest,
) -> anyhow::Result<()> {
    let estimate = graph.memory_estimate()?;
    let resident = device
        .allocated_bytes()
        .saturating_sub(executor.pooled_bytes());
    check_budget(&estimate, &device.memory_limits(), resident)
        .map_err(|e| anyhow::anyhow!("{}: {e}", size_label(request)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Renderer;
    use glam::Vec3;
    use sumi_core::vk;
    use sumi_core::DeviceOptions;
    use sumi_toon::{LightRig, ShadowSettings};

    fn demo_renderer() -> Renderer {
        let device = Device::new(&DeviceOptions::validated()).unwrap();
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/demo.glb");
        let mut renderer = Renderer::load(&device, &path, None).unwrap();
        let mut rig = LightRig::single(Vec3::new(-0.4, -0.5, -0.75));
        rig.shadows = Some(ShadowSettings::default());
        renderer.set_lights(&rig).unwrap();
        renderer
    }

    #[test]
    fn the_estimate_of_a_frame_is_the_sum_of_its_formats() {
        let renderer = demo_renderer();
        let (w, h) = (1920u64, 1080u64);
        let estimate = renderer
            .estimate_frame_memory(&FrameRequest::new(w as u32, h as u32))
            .unwrap();
        let names: Vec<_> = estimate.images.iter().map(|i| i.name.as_str()).collect();
        let pixels = w * h;
        // G-buffer 6 x RGBA8, scene depth D32S8 (8), eyebrow and hair depth D32 (4 + 4),
        // HDR RGBA16F (8; the post passes draw into it in place), edge segments R32G32 (8),
        // display RGBA8 (4); plus R8 line tiles of 8x8 pixels. The shadow map is not a
        // frame's: the lighting keeps it across frames (allocated by `set_lights`, so the
        // memory check counts it as resident).
        let per_pixel = 6 * 4 + 8 + 4 + 4 + 8 + 8 + 4;
        let tiles = w.div_ceil(8) * h.div_ceil(8);
        assert_eq!(
            estimate.image_bytes(),
            pixels * per_pixel + tiles,
            "{names:?}"
        );
        assert!(!names.contains(&"shadow map"), "{names:?}");
        // Sharing memory by lifetime: the edge segments (8 bytes a pixel, born at the edge
        // pass) take the memory of the toon target and the hair depth (4 + 4, dead by then).
        assert!(
            estimate.shared_image_bytes + pixels * 8 <= estimate.image_bytes() + (1 << 20),
            "{} shared of {}",
            estimate.shared_image_bytes,
            estimate.image_bytes()
        );
        // The beauty (RGBA16F) and the display image (RGBA8) are read back.
        assert_eq!(estimate.readback_bytes, pixels * (8 + 4));
        let formats = |f| estimate.images.iter().filter(|i| i.format == f).count();
        assert_eq!(
            formats(vk::Format::R8G8B8A8_UNORM) + formats(vk::Format::R8G8B8A8_SRGB),
            7
        );
        assert_eq!(formats(vk::Format::D32_SFLOAT), 2, "{names:?}");
    }

    #[test]
    fn a_frame_over_the_heap_is_refused_before_it_starts() {
        let mut renderer = demo_renderer();
        let created = renderer.device().objects_created();
        let request = FrameRequest {
            supersample: 8,
            ..FrameRequest::new(1920 * 8, 1080 * 8)
        };
        let err = renderer.render(&request).err().expect("over the heap");
        let text = format!("{err:#}");
        assert!(
            text.starts_with(
                "1920x1080 x supersample 8 (15360x8640): the frame needs an estimated"
            ),
            "{text}"
        );
        assert!(
            text.contains("GiB of device memory; the device heap holds"),
            "{text}"
        );
        assert_eq!(
            renderer.device().objects_created(),
            created,
            "nothing was allocated"
        );
        let small = renderer.render(&FrameRequest::new(64, 36));
        assert!(small.is_ok(), "the renderer still renders");
    }
}
