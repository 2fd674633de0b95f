//! Eyebrows through hair (SPEC 7): where an eyebrow is in the custom depth and the scene
//! depth there is nearer by at least the threshold (hair in front), the eyebrow colour is
//! drawn with an opacity, and the outline of the covered eyebrow by the line drawing.

use crate::composite::{add_composite_pass, Features};
use crate::outline::{add_edge_pass, line_reach, widest_line};
use crate::pipelines::PostPipelines;
use crate::settings::EyebrowParams;
use sumi_core::graph::{ImageHandle, RenderGraph};
use sumi_gbuffer::base_pass::GBufferTargets;
use sumi_gbuffer::upload::GpuScene;

/// Name of the pass [`add_eyebrow_pass`] adds.
pub const EYEBROW_PASS: &str = "eyebrows through hair";

/// Adds the eyebrow pass on its own (with an edge pass for the eyebrow outline when
/// `params.outline`). Returns the new HDR image, or `input` when `params.enabled` is false.
pub fn add_eyebrow_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    input: ImageHandle,
    params: &EyebrowParams,
) -> ImageHandle {
    if !params.enabled {
        return input;
    }
    let reach = line_reach(widest_line(&[], None, Some(params)), gbuffer.height);
    let edges =
        (reach > 0).then(|| add_edge_pass(graph, pipelines, gbuffer, scene, None, Some(params)));
    let features = Features {
        lines: edges.as_ref().map(|e| (e, reach, 1.0)),
        eyebrow: Some(*params),
        hair_shadow: None,
    };
    add_composite_pass(
        graph,
        pipelines,
        gbuffer,
        scene,
        &input,
        &features,
        EYEBROW_PASS,
    )
}
