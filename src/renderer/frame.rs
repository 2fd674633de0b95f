//! The passes of one frame, as free functions of the crates, chained in a render graph.

use sumi_core::graph::{ImageHandle, RenderGraph};
use sumi_gbuffer::base_pass::{add_base_passes, BasePipelines, GBufferTargets};
use sumi_gbuffer::upload::GpuScene;
use sumi_toon::{LightingVariant, ToonLighting};

/// What one frame renders.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameRequest {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Lighting pass implementation.
    pub lighting: LightingVariant,
    /// Also read back the G-buffer and depth (for AOVs and the inspector).
    pub gbuffer: bool,
}

impl FrameRequest {
    /// A beauty-only frame of `width` x `height` with the default lighting variant.
    pub fn new(width: u32, height: u32) -> FrameRequest {
        FrameRequest {
            width,
            height,
            lighting: LightingVariant::default(),
            gbuffer: false,
        }
    }
}

/// The graph images of a frame.
pub struct FramePasses {
    /// The G-buffer, depths and stencil.
    pub gbuffer: GBufferTargets,
    /// The main light's shadow map, when the rig casts one.
    pub shadow_map: Option<ImageHandle>,
    /// The lit HDR scene colour.
    pub beauty: ImageHandle,
}

/// Adds shadow map, base passes and lighting for `request` to `graph`.
pub fn add_frame_passes<'a>(
    graph: &mut RenderGraph<'a>,
    scene: &'a GpuScene,
    base: &'a BasePipelines,
    lighting: &'a ToonLighting,
    request: &FrameRequest,
) -> FramePasses {
    let shadow_map = lighting.add_shadow_pass(graph, scene, base);
    let gbuffer = add_base_passes(graph, scene, base, request.width, request.height);
    let beauty = lighting.add_lighting_pass(
        graph,
        scene,
        &gbuffer,
        shadow_map.as_ref(),
        request.lighting,
    );
    FramePasses {
        gbuffer,
        shadow_map,
        beauty,
    }
}
