//! The line pass: drawn in place over the HDR image with alpha blending, on the tiles the
//! line-tile pass marked, it paints the covered eyebrows' colour and the anti-aliased lines
//! of the edge pass's segments.

use crate::gpu_types::{LineConstants, FEATURE_EYEBROW, FEATURE_LINES};
use crate::outline::{add_named_edge_pass, add_tile_pass, scene_rect, tile_rect, Edges, PixelRect};
use crate::pipelines::{PostPipelines, UNROLLED_REACH};
use crate::settings::{EyebrowParams, OutlineParams};
use crate::shaders::{lines_frag as b, tile_quads_vert as v};
use sumi_core::graph::{Access, ImageHandle, LoadOp, PassKind, RenderGraph};
use sumi_core::vk;
use sumi_core::DescriptorKind;
use sumi_gbuffer::base_pass::GBufferTargets;
use sumi_gbuffer::upload::GpuScene;

/// What one line pass draws.
struct LineInputs<'h> {
    pub edges: &'h Edges,
    pub tiles: &'h ImageHandle,
    /// The tiles drawn (x, y, width, height in tiles): those that can reach the scene.
    pub drawn: PixelRect,
    /// Search reach in pixels (0 = no lines, eyebrow colour only).
    pub reach: u32,
    /// The lines of the outline settings, if on.
    pub outline: Option<&'h OutlineParams>,
    /// The covered eyebrows' colour (and outline when `outline` is set), if on.
    pub eyebrow: Option<&'h EyebrowParams>,
}

/// The line pass's push constants for a `width` x `height` render that draws the tiles of
/// `tiles` (x, y, width, height in tiles; see [`tile_rect`]).
pub fn line_constants(
    width: u32,
    height: u32,
    tiles: PixelRect,
    reach: u32,
    outline: Option<&OutlineParams>,
    eyebrow: Option<&EyebrowParams>,
) -> LineConstants {
    let outline = outline.filter(|o| o.enabled);
    let eyebrow = eyebrow.filter(|e| e.enabled);
    let mut c = LineConstants::default();
    let mut features = 0;
    if reach > 0 {
        features |= FEATURE_LINES;
    }
    c.size = [
        width as f32,
        height as f32,
        0.0,
        outline.map_or(1.0, |o| o.opacity.clamp(0.0, 1.0)),
    ];
    if let Some(e) = eyebrow {
        features |= FEATURE_EYEBROW;
        c.brow = e.color.extend(e.opacity.clamp(0.0, 1.0)).to_array();
        c.brow_line = e.outline_color.extend(0.0).to_array();
        if e.outline {
            c.size[2] = e.outline_width * height as f32 / 1080.0;
        }
    }
    let (x0, y0, tiles_x, _) = tiles;
    c.flags = [features, reach, x0 | (y0 << 16), tiles_x];
    c
}

/// Adds the line pass over `hdr` (in place).
fn add_line_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    hdr: &mut ImageHandle,
    inputs: &LineInputs<'_>,
    name: &str,
) {
    let (width, height) = (gbuffer.width, gbuffer.height);
    let constants = line_constants(
        width,
        height,
        inputs.drawn,
        inputs.reach,
        inputs.outline,
        inputs.eyebrow,
    );
    let tiles = inputs.drawn.2 * inputs.drawn.3;
    let nearest = pipelines.nearest.raw;
    let mut pass = graph.add_pass(name, PassKind::Raster);
    // The tile image is read by the vertex shader (it culls the tiles without lines).
    pass.read(inputs.tiles, Access::SampledVertex)
        .bind_sampled_with(v::U_TILES, inputs.tiles, nearest)
        .bind_sampled_with(b::U_SEGMENTS, &inputs.edges.segments, nearest)
        .bind_static_buffer(
            b::MATERIALS,
            DescriptorKind::StorageBuffer,
            scene.materials.raw,
            0,
            vk::WHOLE_SIZE,
        )
        .color(hdr, LoadOp::Load);
    // The variant with this reach built in, if there is one (same output, faster).
    let variant = if inputs.reach <= UNROLLED_REACH {
        inputs.reach as usize
    } else {
        0
    };
    let lazy = &pipelines.lines[variant];
    pass.execute(move |ctx| {
        let pipeline = lazy.get(ctx.device)?;
        ctx.bind_pipeline(pipeline)?;
        ctx.push_constants(pipeline, constants.as_bytes())?;
        ctx.draw(tiles * 6);
        Ok(())
    });
}

/// One set of line passes: what they draw and their pass names.
pub(crate) struct LineChain<'h> {
    /// The lines of the outline settings, if on.
    pub outline: Option<&'h OutlineParams>,
    /// The covered eyebrows (and their outline), if on.
    pub eyebrow: Option<&'h EyebrowParams>,
    /// Search reach in pixels (0 = no lines, eyebrow colour only).
    pub reach: u32,
    /// Names of the edge, line-tile and line passes.
    pub names: [&'h str; 3],
}

/// Adds an edge pass, a line-tile pass and a line pass drawing in place over `hdr`; returns
/// the edge pass's outputs.
pub(crate) fn add_line_chain<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    hdr: &mut ImageHandle,
    chain: &LineChain<'_>,
) -> Edges {
    let [edge_name, tile_name, line_name] = chain.names;
    let edges = add_named_edge_pass(
        graph,
        pipelines,
        gbuffer,
        scene,
        chain.outline,
        chain.eyebrow,
        edge_name,
    );
    // Only the tiles that can reach the scene's pixels run (the others hold no line).
    let size = (gbuffer.width, gbuffer.height);
    let drawn = scene_rect(scene).map(|r| tile_rect(r, chain.reach, size));
    let tiles = add_tile_pass(
        graph,
        pipelines,
        &edges.segments,
        chain.reach,
        size,
        drawn,
        tile_name,
    );
    if let Some(drawn) = drawn {
        let inputs = LineInputs {
            edges: &edges,
            tiles: &tiles,
            drawn,
            reach: chain.reach,
            outline: chain.outline,
            eyebrow: chain.eyebrow,
        };
        add_line_pass(graph, pipelines, gbuffer, scene, hdr, &inputs, line_name);
    }
    edges
}
