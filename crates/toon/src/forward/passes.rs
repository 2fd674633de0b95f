//! Adds the hull-outline and transparent passes to a frame's render graph.

use super::pipelines::{ForwardKey, ForwardPipelines, SLOT_BINDINGS};
use crate::lighting_pass::ToonLighting;
use crate::lighting_pass::HDR_FORMAT;
use crate::rig_variant::RigVariant;
use crate::shaders::forward_frag as f;
use sumi_core::graph::{
    ClearValue, ImageHandle, LoadOp, PassBuilder, PassKind, RenderGraph, TransientImage,
};
use sumi_core::{vk, DescriptorKind};
use sumi_gbuffer::base_pass::{read_geometry, record_draws, DrawBinding};
use sumi_gbuffer::deform::SceneGeometry;
use sumi_gbuffer::upload::{Draw, GpuScene};

/// The images the forward passes draw into: the lit HDR colour and the scene depth (tested,
/// and written by outlines and `transparentWithZWrite` materials). Both handles advance to
/// the passes' writes.
pub struct ForwardTargets<'h> {
    /// The lighting pass's output.
    pub lit: &'h mut ImageHandle,
    /// The base pass's depth-stencil.
    pub depth: &'h mut ImageHandle,
}

/// What the forward passes read besides the scene: the frame's geometry, the main light's
/// shadow map, and whether hull outlines are drawn at all.
pub struct ForwardInputs<'h> {
    /// The frame's deformed vertices (`SceneGeometry::REST` when the scene does not deform).
    pub geometry: &'h SceneGeometry,
    /// The main light's shadow map, when the rig casts one.
    pub shadow_map: Option<&'h ImageHandle>,
    /// Draw the materials' hull outlines (off: no outline pass, and transparent materials'
    /// outlines are skipped).
    pub hull_outlines: bool,
    /// The frame is lit forward: its scene depth is `FORWARD_DEPTH_FORMAT` (no stencil).
    pub forward: bool,
}

/// Binds what every forward pipeline reads besides the draws' tables and textures: the
/// ramp atlas, the shadow map (a 1x1 "lit" map without one), the lighting parameters and
/// the lights.
fn bind_lighting<'a>(
    pass: &mut PassBuilder<'_, 'a>,
    scene: &'a GpuScene,
    lighting: &'a ToonLighting,
    shadow_map: Option<&ImageHandle>,
) {
    let nearest = lighting.nearest.raw;
    pass.bind_static_image(f::U_RAMP, scene.ramp_image.view, Some(nearest));
    match shadow_map {
        Some(map) => pass.bind_sampled_with(f::U_SHADOW, map, nearest),
        None => pass.bind_static_image(f::U_SHADOW, lighting.no_shadow.view, Some(nearest)),
    };
    let whole = vk::WHOLE_SIZE;
    pass.bind_static_buffer(
        f::PARAMS,
        DescriptorKind::UniformBuffer,
        lighting.params.raw,
        0,
        whole,
    )
    .bind_static_buffer(
        f::LIGHTS,
        DescriptorKind::UniformBuffer,
        lighting.lights.raw,
        0,
        whole,
    );
}

fn binding(scene: &GpuScene, posed: bool) -> DrawBinding<'static> {
    DrawBinding {
        posed,
        slot_bindings: &SLOT_BINDINGS,
        stencil: false,
        frame_uniforms: scene.frame.raw,
    }
}

/// Adds the hull-outline pass (opaque materials' outlines, when any and when
/// `inputs.hull_outlines`) and the transparent pass (when the scene has BLEND materials)
/// after the lighting pass, drawing over `targets`.
pub fn add_forward_passes<'a>(
    graph: &mut RenderGraph<'a>,
    scene: &'a GpuScene,
    pipelines: &'a ForwardPipelines,
    lighting: &'a ToonLighting,
    inputs: ForwardInputs<'_>,
    targets: ForwardTargets<'_>,
) {
    let ForwardInputs {
        geometry,
        shadow_map,
        hull_outlines,
        forward,
    } = inputs;
    let posed = geometry.posed.is_some();
    let outlined = |d: &&Draw| d.hull && d.opaque();
    if hull_outlines && scene.draws.iter().any(|d| outlined(&d)) {
        let mut pass = graph.add_pass("hull outlines", PassKind::Raster);
        pass.color(targets.lit, LoadOp::Load);
        pass.depth(targets.depth, LoadOp::Load);
        read_geometry(&mut pass, geometry);
        bind_lighting(&mut pass, scene, lighting, shadow_map);
        pass.execute(move |ctx| {
            let device = ctx.device;
            let pick = |d: &Draw| pipelines.get(device, ForwardKey::of(d, true), forward);
            for draw in scene.draws.iter().filter(outlined) {
                pick(draw)?;
            }
            record_draws(
                ctx,
                scene,
                scene.draws.iter().filter(outlined),
                |d| pick(d).ok().flatten(),
                binding(scene, posed),
            )
        });
    }
    if scene.transparent_order.is_empty() {
        return;
    }
    let mut pass = graph.add_pass("transparent", PassKind::Raster);
    pass.color(targets.lit, LoadOp::Load);
    let writes_depth = scene
        .transparent_order
        .iter()
        .filter_map(|&i| scene.draws.get(i))
        .any(|d| d.transparent.is_some_and(|t| t.z_write));
    if writes_depth {
        pass.depth(targets.depth, LoadOp::Load);
    } else {
        pass.depth_read_only(targets.depth);
    }
    read_geometry(&mut pass, geometry);
    bind_lighting(&mut pass, scene, lighting, shadow_map);
    pass.execute(move |ctx| {
        let device = ctx.device;
        for draw in scene
            .transparent_order
            .iter()
            .filter_map(|&i| scene.draws.get(i))
        {
            // Each surface, then its outline (UniVRM's pass order within a material).
            for outline in [false, true] {
                if outline && !(draw.hull && hull_outlines) {
                    continue;
                }
                let pipeline = pipelines.get(device, ForwardKey::of(draw, outline), forward)?;
                record_draws(
                    ctx,
                    scene,
                    std::iter::once(draw),
                    |_| pipeline,
                    binding(scene, posed),
                )?;
            }
        }
        Ok(())
    });
}

/// What the forward opaque pass draws over: the prepass's depth (tested, not written) and
/// the size of the lit image it creates, and the G-buffer's normal target when the frame
/// reads back the normal AOV.
pub struct ForwardOpaqueTargets<'h> {
    /// The scene depth the depth prepass wrote.
    pub depth: &'h ImageHandle,
    /// The G-buffer's normal target ([`super::NORMAL_TARGET`]), cleared to 0 and written as the
    /// base pass encodes it.
    pub normal: Option<&'h mut ImageHandle>,
    /// Width of the lit image.
    pub width: u32,
    /// Height of the lit image.
    pub height: u32,
}

/// Adds the forward opaque pass ([`LightingVariant::Forward`]): every opaque draw's surface
/// lit as it is drawn (the lighting pass's functions, `forward.frag`) into a new HDR image
/// cleared to 0, each pixel shaded once against the prepass's depth, and the normal target
/// when `targets.normal` is given; returns the image (the lighting pass's output in the
/// deferred frame).
///
/// [`LightingVariant::Forward`]: crate::LightingVariant::Forward
pub fn add_forward_opaque_pass<'a>(
    graph: &mut RenderGraph<'a>,
    scene: &'a GpuScene,
    pipelines: &'a ForwardPipelines,
    lighting: &'a ToonLighting,
    inputs: &ForwardInputs<'_>,
    targets: ForwardOpaqueTargets<'_>,
) -> ImageHandle {
    let mut lit = graph.create_image(
        "scene colour (HDR)",
        TransientImage {
            format: HDR_FORMAT,
            width: targets.width,
            height: targets.height,
        },
    );
    let posed = inputs.geometry.posed.is_some();
    let mut pass = graph.add_pass("forward opaque", PassKind::Raster);
    pass.color(&mut lit, LoadOp::Clear(ClearValue::Color([0.0; 4])));
    let normal_target = targets.normal.is_some();
    if let Some(normal) = targets.normal {
        pass.color(normal, LoadOp::Clear(ClearValue::Color([0.0; 4])));
    }
    pass.depth_read_only(targets.depth);
    read_geometry(&mut pass, inputs.geometry);
    bind_lighting(&mut pass, scene, lighting, inputs.shadow_map);
    let rig = RigVariant::of(lighting.rig(), inputs.shadow_map.is_some());
    pass.execute(move |ctx| {
        let device = ctx.device;
        let opaque = || scene.draws.iter().filter(|d| d.opaque());
        let pick = |d: &Draw| pipelines.opaque(device, d, rig, normal_target);
        for draw in opaque() {
            pick(draw)?;
        }
        record_draws(
            ctx,
            scene,
            opaque(),
            |d| pick(d).ok().flatten(),
            binding(scene, posed),
        )
    });
    lit
}
