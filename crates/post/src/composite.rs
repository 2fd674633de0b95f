//! The composite pass shared by the hair shadow, the eyebrows through hair and the lines:
//! one full-screen pass whose push constants switch each feature on, so that the chain of
//! [`crate::add_post_passes`] costs one pass for all three.

use crate::gpu_types::{CompositeConstants, FEATURE_EYEBROW, FEATURE_HAIR_SHADOW, FEATURE_LINES};
use crate::pipelines::{PostPipelines, HDR_FORMAT};
use crate::settings::{EyebrowParams, HairShadowParams};
use crate::shaders::composite_frag as b;
use sumi_core::graph::{ImageHandle, LoadOp, PassKind, RenderGraph, TransientImage};
use sumi_core::vk;
use sumi_core::DescriptorKind;
use sumi_gbuffer::base_pass::GBufferTargets;
use sumi_gbuffer::upload::GpuScene;

/// What one composite pass does.
#[derive(Default)]
pub(crate) struct Features<'h> {
    /// Draw the segments of this edge image, looking `reach` pixels around, at an opacity.
    pub lines: Option<(&'h ImageHandle, u32, f32)>,
    /// Eyebrows through hair; when `eyebrow_line_color` matters the lines carry it.
    pub eyebrow: Option<EyebrowParams>,
    /// Hair shadow on the face.
    pub hair_shadow: Option<HairShadowParams>,
}

/// The composite pass's push constants for `features` (the eyebrow outline colour is set
/// whenever `eyebrow` is given, the lines drawing it).
pub fn composite_constants(
    lines: Option<(u32, f32)>,
    eyebrow: Option<&EyebrowParams>,
    hair_shadow: Option<&HairShadowParams>,
) -> CompositeConstants {
    let mut c = CompositeConstants::default();
    let mut features = 0;
    if let Some((reach, opacity)) = lines {
        features |= FEATURE_LINES;
        c.flags[1] = reach;
        c.misc[1] = opacity.clamp(0.0, 1.0);
    }
    if let Some(e) = eyebrow {
        features |= FEATURE_EYEBROW;
        c.brow = e.color.extend(e.opacity.clamp(0.0, 1.0)).to_array();
        c.brow_line = e.outline_color.extend(e.threshold).to_array();
    }
    if let Some(h) = hair_shadow {
        features |= FEATURE_HAIR_SHADOW;
        let towards = -h.light_direction.normalize_or_zero();
        c.light = towards.extend(h.offset).to_array();
        c.shadow = h.color.extend(h.softness.max(0.0)).to_array();
        c.misc[0] = h.depth_tolerance;
    }
    c.flags[0] = features;
    c
}

/// Adds one composite pass over `input` into a new [`HDR_FORMAT`] image named `name`.
pub(crate) fn add_composite_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    input: &ImageHandle,
    features: &Features<'_>,
    name: &str,
) -> ImageHandle {
    let constants = composite_constants(
        features.lines.map(|(_, reach, opacity)| (reach, opacity)),
        features.eyebrow.as_ref(),
        features.hair_shadow.as_ref(),
    );
    let mut out = graph.create_image(
        name,
        TransientImage {
            format: HDR_FORMAT,
            width: gbuffer.width,
            height: gbuffer.height,
        },
    );
    let nearest = pipelines.nearest.raw;
    let no_depth = pipelines.no_depth.view;
    let mut pass = graph.add_pass(name, PassKind::Raster);
    pass.bind_sampled_with(b::U_INPUT, input, nearest)
        .bind_sampled_with(b::U_DEPTH, &gbuffer.depth, nearest)
        .bind_sampled_with(b::U_NORMAL, &gbuffer.targets[1], nearest)
        .bind_sampled_with(b::U_MASKS, &gbuffer.targets[4], nearest);
    match features.lines {
        Some((edges, _, _)) => pass.bind_sampled_with(b::U_EDGES, edges, nearest),
        None => pass.bind_static_image(b::U_EDGES, pipelines.no_edges.view, Some(nearest)),
    };
    match features.hair_shadow {
        Some(_) => pass.bind_sampled_with(b::U_HAIR_DEPTH, &gbuffer.hair_depth, nearest),
        None => pass.bind_static_image(b::U_HAIR_DEPTH, no_depth, Some(nearest)),
    };
    match features.eyebrow {
        Some(_) => pass.bind_sampled_with(b::U_CUSTOM_DEPTH, &gbuffer.custom_depth, nearest),
        None => pass.bind_static_image(b::U_CUSTOM_DEPTH, no_depth, Some(nearest)),
    };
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
    let pipeline = &pipelines.composite;
    pass.execute(move |ctx| {
        ctx.bind_pipeline(pipeline)?;
        ctx.push_constants(pipeline, constants.as_bytes())?;
        ctx.draw(3);
        Ok(())
    });
    out
}
