//! The main light's shadow map kept across frames: a depth image outside the frame graph
//! that is redrawn only when the light's view or the posed geometry changed, so a turntable
//! under a fixed rig (or any run of frames of one pose and rig) draws it once.

use crate::error::Result;
use std::cell::Cell;
use sumi_core::graph::{Access, ExternalState, ImageHandle, ImportedImage, RenderGraph};
use sumi_core::vk;
use sumi_core::{Device, Image, ImageDesc};
use sumi_gbuffer::base_pass::{add_depth_pass_into, BasePipelines, DepthPass, CUSTOM_DEPTH_FORMAT};
use sumi_gbuffer::upload::GpuScene;

/// The state the image is left in after a frame (and found in by the next one).
fn at_rest() -> ExternalState {
    ExternalState::after(Access::SampledFragment)
}

/// A persistent shadow map and what it holds.
pub(crate) struct ShadowCache {
    image: Image,
    resolution: u32,
    /// (light key, scene, pose fingerprint) the image was last drawn for.
    holds: Cell<Option<(u64, u64, u64)>>,
    /// The image has been drawn once: it is in [`at_rest`]'s layout, not undefined.
    drawn: Cell<bool>,
}

impl ShadowCache {
    /// A `resolution`² depth image, not drawn yet.
    pub(crate) fn new(device: &Device, resolution: u32) -> Result<ShadowCache> {
        // Transfer source too: a frame may read it back (tests compare it with the twin).
        let usage = vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
            | vk::ImageUsageFlags::SAMPLED
            | vk::ImageUsageFlags::TRANSFER_SRC;
        let desc = ImageDesc::new(CUSTOM_DEPTH_FORMAT, resolution, resolution, usage);
        Ok(ShadowCache {
            image: Image::new(device, "shadow map (kept)", desc)?,
            resolution,
            holds: Cell::new(None),
            drawn: Cell::new(false),
        })
    }

    /// The side of the image.
    pub(crate) fn resolution(&self) -> u32 {
        self.resolution
    }

    /// Adds the shadow map to `graph`: the kept image, redrawn by a depth pass unless it
    /// already holds `light_key` and `scene`'s pose; the frame leaves it sampled-readable.
    pub(crate) fn add<'a>(
        &'a self,
        graph: &mut RenderGraph<'a>,
        scene: &'a GpuScene,
        pipelines: &'a BasePipelines,
        pass: DepthPass<'_>,
        light_key: u64,
    ) -> ImageHandle {
        let key = (light_key, scene.uid, scene.pose_fingerprint);
        let initial = if self.drawn.get() {
            at_rest()
        } else {
            ExternalState::UNDEFINED
        };
        let mut handle = graph.import_image(
            pass.name,
            ImportedImage {
                raw: self.image.raw,
                view: self.image.view,
                desc: self.image.desc,
                initial,
            },
        );
        if self.holds.get() != Some(key) {
            handle = add_depth_pass_into(graph, scene, pipelines, pass, |_| true, handle);
            self.holds.set(Some(key));
            self.drawn.set(true);
        }
        graph.export_image(&handle, at_rest());
        handle
    }

    /// Forgets what the image holds and its layout (a frame that failed may not have drawn
    /// it): the next frame draws it from an undefined start.
    pub(crate) fn invalidate(&self) {
        self.holds.set(None);
        self.drawn.set(false);
    }
}
