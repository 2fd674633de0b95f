//! Outlines (SPEC 8): the edge pass that finds line segments in the G-buffer, and the
//! outline pass (edge pass + composite drawing the lines with anti-aliased coverage).

use crate::composite::{add_composite_pass, Features};
use crate::gpu_types::{EdgeConstants, EDGE_EYEBROW, EDGE_INNER, EDGE_LINES, EDGE_OUTER};
use crate::pipelines::{PostPipelines, EDGE_FORMAT};
use crate::settings::{EyebrowParams, OutlineParams};
use crate::shaders::edges_frag as b;
use sumi_core::graph::{ImageHandle, LoadOp, PassKind, RenderGraph, TransientImage};
use sumi_core::vk;
use sumi_core::DescriptorKind;
use sumi_gbuffer::base_pass::GBufferTargets;
use sumi_gbuffer::encoding::FLAG_OUTLINE;
use sumi_gbuffer::gpu_types::MaterialParams;
use sumi_gbuffer::upload::GpuScene;

/// Name of the edge pass.
pub const EDGE_PASS: &str = "post edges";
/// Name of the composite pass [`add_outline_pass`] adds.
pub const OUTLINE_PASS: &str = "outlines";

/// The edge pass's push constants for these settings (`None` = that part off).
pub fn edge_constants(
    outline: Option<&OutlineParams>,
    eyebrow: Option<&EyebrowParams>,
) -> EdgeConstants {
    let mut kinds = 0;
    let mut c = EdgeConstants::default();
    if let Some(o) = outline.filter(|o| o.enabled) {
        for (kind, bit) in [
            (o.outer, EDGE_OUTER),
            (o.inner, EDGE_INNER),
            (o.color_lines, EDGE_LINES),
        ] {
            if kind.enabled {
                kinds |= bit;
            }
        }
        c.widths[0] = o.outer.width_scale;
        c.widths[1] = o.inner.width_scale;
        c.widths[2] = o.color_lines.width_scale;
        c.thresholds[0] = o.depth_threshold;
        c.thresholds[1] = o.crease_angle.to_radians().cos();
        c.thresholds[2] = o.lines_mask_threshold;
        c.flags[1] = u32::from(o.depth_slope_correction);
    }
    if let Some(e) = eyebrow.filter(|e| e.enabled && e.outline) {
        kinds |= EDGE_EYEBROW;
        c.widths[3] = e.outline_width;
        c.thresholds[3] = e.threshold;
    }
    c.flags[0] = kinds;
    c
}

/// The widest line these settings can draw on `materials`, in pixels at 1080p.
pub fn widest_line(
    materials: &[MaterialParams],
    outline: Option<&OutlineParams>,
    eyebrow: Option<&EyebrowParams>,
) -> f32 {
    let mut widest = 0.0f32;
    if let Some(o) = outline.filter(|o| o.enabled) {
        for m in materials {
            let outlined = (m.ids[0] >> 4) & u32::from(FLAG_OUTLINE) != 0;
            let width = m.outline[3].max(0.0);
            if outlined {
                for kind in [o.outer, o.inner] {
                    if kind.enabled {
                        widest = widest.max(width * kind.width_scale);
                    }
                }
            }
            if o.color_lines.enabled {
                widest = widest.max(width * o.color_lines.width_scale);
            }
        }
    }
    if let Some(e) = eyebrow.filter(|e| e.enabled && e.outline) {
        widest = widest.max(e.outline_width);
    }
    widest
}

/// How far (in pixels, at a render `height`) the composite looks for segments: the widest
/// line's half width plus one pixel, 0 when no line can be drawn.
pub fn line_reach(widest_at_1080: f32, height: u32) -> u32 {
    let width = (widest_at_1080 * height as f32 / 1080.0).min(31.875);
    if width <= 0.0 {
        return 0;
    }
    (0.5 * width + 1.0).ceil() as u32
}

/// Adds the edge pass: the G-buffer's line segments (outer, inner and colour lines of
/// `outline`, the outline of eyebrows seen through hair for `eyebrow`) into a new
/// [`EDGE_FORMAT`] image.
pub fn add_edge_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    outline: Option<&OutlineParams>,
    eyebrow: Option<&EyebrowParams>,
) -> ImageHandle {
    let constants = edge_constants(outline, eyebrow);
    let mut out = graph.create_image(
        "post edge segments",
        TransientImage {
            format: EDGE_FORMAT,
            width: gbuffer.width,
            height: gbuffer.height,
        },
    );
    let nearest = pipelines.nearest.raw;
    let mut pass = graph.add_pass(EDGE_PASS, PassKind::Raster);
    pass.bind_sampled_with(b::U_DEPTH, &gbuffer.depth, nearest)
        .bind_sampled_with(b::U_NORMAL, &gbuffer.targets[1], nearest)
        .bind_sampled_with(b::U_SURFACE, &gbuffer.targets[2], nearest)
        .bind_sampled_with(b::U_MASKS, &gbuffer.targets[4], nearest);
    if constants.flags[0] & EDGE_EYEBROW != 0 {
        pass.bind_sampled_with(b::U_CUSTOM_DEPTH, &gbuffer.custom_depth, nearest);
    } else {
        pass.bind_static_image(b::U_CUSTOM_DEPTH, pipelines.no_depth.view, Some(nearest));
    }
    pass.bind_static_buffer(
        b::FRAME,
        DescriptorKind::UniformBuffer,
        scene.frame.raw,
        0,
        vk::WHOLE_SIZE,
    )
    .bind_static_buffer(
        b::MATERIALS,
        DescriptorKind::StorageBuffer,
        scene.materials.raw,
        0,
        vk::WHOLE_SIZE,
    )
    .color(&mut out, LoadOp::DontCare);
    let pipeline = &pipelines.edges;
    pass.execute(move |ctx| {
        ctx.bind_pipeline(pipeline)?;
        ctx.push_constants(pipeline, constants.as_bytes())?;
        ctx.draw(3);
        Ok(())
    });
    out
}

/// Adds the outline pass on its own: an edge pass and a composite that draws its lines
/// over `input`. Returns the new HDR image, or `input` itself when `params.enabled` is
/// false or no material can draw a line.
pub fn add_outline_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    input: ImageHandle,
    params: &OutlineParams,
) -> ImageHandle {
    let widest = widest_line(&scene.material_params, Some(params), None);
    let reach = line_reach(widest, gbuffer.height);
    if !params.enabled || reach == 0 {
        return input;
    }
    let edges = add_edge_pass(graph, pipelines, gbuffer, scene, Some(params), None);
    let features = Features {
        lines: Some((&edges, reach, params.opacity)),
        ..Features::default()
    };
    add_composite_pass(
        graph,
        pipelines,
        gbuffer,
        scene,
        &input,
        &features,
        OUTLINE_PASS,
    )
}
