//! Hair shadow on the face (SPEC 9, the better form): each receiving pixel (faces: the
//! `RECEIVES_HAIR_SHADOW` flag, never hair) looks up the hair depth at the screen position
//! of its world point moved `offset` towards the main light, on a disc of `softness`
//! radius; hair found there that is not more than `depth_tolerance` behind the pixel
//! shadows it (multiply colour, by the fraction of the disc's taps that hit).

use crate::gpu_types::HairShadowConstants;
use crate::pipelines::{PostPipelines, HAIR_SHADOW_STENCIL};
use crate::settings::HairShadowParams;
use crate::shaders::hair_shadow_frag as b;
use sumi_core::graph::{ImageHandle, LoadOp, PassKind, RenderGraph};
use sumi_core::vk;
use sumi_core::DescriptorKind;
use sumi_gbuffer::base_pass::GBufferTargets;
use sumi_gbuffer::encoding::{FLAG_CASTS_HAIR_SHADOW, FLAG_RECEIVES_HAIR_SHADOW};
use sumi_gbuffer::upload::GpuScene;

/// Name of the hair-shadow pass.
pub const HAIR_SHADOW_PASS: &str = "hair shadow";

/// The hair-shadow pass's push constants for `params`.
pub fn hair_shadow_constants(params: &HairShadowParams) -> HairShadowConstants {
    let towards = -params.light_direction.normalize_or_zero();
    HairShadowConstants {
        light: towards.extend(params.offset).to_array(),
        shadow: params.color.extend(params.softness.max(0.0)).to_array(),
        misc: [params.depth_tolerance, 0.0, 0.0, 0.0],
    }
}

/// Whether the hair-shadow pass runs for `scene`: it is enabled, and the scene has a
/// material that receives the shadow (a face) and one that casts it (hair).
pub fn hair_shadow_applies(scene: &GpuScene, params: &HairShadowParams) -> bool {
    let has = |flag: u8| scene.any_material_has_flag(flag);
    params.enabled && has(FLAG_RECEIVES_HAIR_SHADOW) && has(FLAG_CASTS_HAIR_SHADOW)
}

/// Adds the hair-shadow pass: multiplies `input` in place (multiply blending, only toon
/// pixels that are not hair, only inside the receiving draws' screen rectangle) and
/// returns it. Returns `input` when `params.enabled` is
/// false or the scene has no material that receives or none that casts the hair shadow.
pub fn add_hair_shadow_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    input: ImageHandle,
    params: &HairShadowParams,
) -> ImageHandle {
    if !hair_shadow_applies(scene, params) {
        return input;
    }
    let constants = hair_shadow_constants(params);
    let mut out = input;
    let nearest = pipelines.nearest.raw;
    let mut pass = graph.add_pass(HAIR_SHADOW_PASS, PassKind::Raster);
    pass.bind_sampled_with(b::U_DEPTH, &gbuffer.depth, nearest)
        .bind_sampled_with(b::U_NORMAL, &gbuffer.targets[1], nearest)
        .bind_sampled_with(b::U_MASKS, &gbuffer.targets[4], nearest)
        .bind_sampled_with(b::U_HAIR_DEPTH, &gbuffer.hair_depth, nearest)
        .bind_static_buffer(
            b::FRAME,
            DescriptorKind::UniformBuffer,
            scene.frame.raw,
            0,
            vk::WHOLE_SIZE,
        )
        .color(&mut out, LoadOp::Load)
        .depth_read_only(&gbuffer.depth);
    let pipeline = &pipelines.hair_shadow;
    // Only receiving pixels change: the screen rectangle of the opaque draws whose
    // material receives the hair shadow.
    let receivers = scene.bounds_of(|d| {
        d.opaque() && scene.material_has_flag(d.material, FLAG_RECEIVES_HAIR_SHADOW)
    });
    let rect = scene.view.screen_rect(&receivers, 2.0);
    pass.execute(move |ctx| {
        let Some((x, y, w, h)) = rect else {
            return Ok(());
        };
        ctx.set_scissor(x, y, w, h);
        ctx.bind_pipeline(pipeline)?;
        ctx.set_stencil_reference(HAIR_SHADOW_STENCIL.1);
        ctx.push_constants(pipeline, constants.as_bytes())?;
        ctx.draw(3);
        Ok(())
    });
    out
}
