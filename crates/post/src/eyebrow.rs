//! Eyebrows through hair (SPEC 7): where an eyebrow is in the custom depth and the scene
//! depth there differs by at least the threshold (hair in front), the eyebrow colour is
//! drawn with an opacity, and the covered eyebrow gets its outline.

use crate::lines::{add_line_chain, LineChain};
use crate::outline::{line_reach, widest_line};
use crate::pipelines::PostPipelines;
use crate::settings::EyebrowParams;
use sumi_core::graph::{ImageHandle, RenderGraph};
use sumi_gbuffer::base_pass::GBufferTargets;
use sumi_gbuffer::upload::GpuScene;

/// Name of the line pass [`add_eyebrow_pass`] adds.
pub const EYEBROW_PASS: &str = "eyebrows through hair";
/// Name of the edge pass [`add_eyebrow_pass`] adds.
pub const EYEBROW_EDGE_PASS: &str = "eyebrow edges";
/// Name of the line-tile pass [`add_eyebrow_pass`] adds.
pub const EYEBROW_TILE_PASS: &str = "eyebrow line tiles";

/// Adds the eyebrow passes on their own (an edge pass finding the covered eyebrows and
/// their edges, a line-tile pass, a line pass in place over `hdr`). Returns `hdr` (written
/// when `params.enabled`).
pub fn add_eyebrow_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    mut hdr: ImageHandle,
    params: &EyebrowParams,
) -> ImageHandle {
    if !params.enabled {
        return hdr;
    }
    let reach = line_reach(widest_line(&[], 0.0, None, Some(params)), gbuffer.height);
    let chain = LineChain {
        outline: None,
        eyebrow: Some(params),
        reach,
        names: [EYEBROW_EDGE_PASS, EYEBROW_TILE_PASS, EYEBROW_PASS],
    };
    add_line_chain(graph, pipelines, gbuffer, scene, &mut hdr, &chain);
    hdr
}
