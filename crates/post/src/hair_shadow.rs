//! Hair shadow on the face (SPEC 9, the better form): each receiving pixel (faces: the
//! `RECEIVES_HAIR_SHADOW` flag, never hair) looks up the hair depth at the screen position
//! of its world point moved `offset` towards the main light, on a disc of `softness`
//! radius; hair found there that is not more than `depth_tolerance` behind the pixel
//! shadows it (multiply colour, by the fraction of the disc's taps that hit).

use crate::composite::{add_composite_pass, Features};
use crate::pipelines::PostPipelines;
use crate::settings::HairShadowParams;
use sumi_core::graph::{ImageHandle, RenderGraph};
use sumi_gbuffer::base_pass::GBufferTargets;
use sumi_gbuffer::upload::GpuScene;

/// Name of the pass [`add_hair_shadow_pass`] adds.
pub const HAIR_SHADOW_PASS: &str = "hair shadow";

/// Adds the hair-shadow pass on its own. Returns the new HDR image, or `input` when
/// `params.enabled` is false.
pub fn add_hair_shadow_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    input: ImageHandle,
    params: &HairShadowParams,
) -> ImageHandle {
    if !params.enabled {
        return input;
    }
    let features = Features {
        hair_shadow: Some(*params),
        ..Features::default()
    };
    add_composite_pass(
        graph,
        pipelines,
        gbuffer,
        scene,
        &input,
        &features,
        HAIR_SHADOW_PASS,
    )
}
