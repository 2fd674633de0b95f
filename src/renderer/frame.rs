//! The passes of one frame, as free functions of the crates, chained in a render graph.

use sumi_core::graph::{ImageHandle, RenderGraph};
use sumi_gbuffer::base_pass::{add_base_passes_with, BasePipelines, GBufferTargets, GBufferWrites};
use sumi_gbuffer::deform::add_deform_pass;
use sumi_gbuffer::id_pass::{add_id_pass, IdPipelines};
use sumi_gbuffer::upload::GpuScene;
use sumi_post::{add_post_passes, PostPipelines, PostSettings};
use sumi_toon::{
    add_forward_opaque_pass, add_forward_passes, ForwardInputs, ForwardOpaqueTargets,
    ForwardPipelines, ForwardTargets, LightingVariant, ToonLighting,
};

/// What one frame renders.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameRequest {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Lighting pass implementation. [`LightingVariant::Forward`] lights the opaque
    /// surfaces as they are drawn when nothing reads the G-buffer beyond the depth and the
    /// normal target (no AOV but depth and normal, no post pass that reads it;
    /// [`FrameRequest::lights_forward`]), and is deferred ([`LightingVariant::Fullscreen`])
    /// otherwise.
    pub lighting: LightingVariant,
    /// The post passes (outlines, eyebrows through hair, hair shadow, display transform).
    /// The hair shadow follows the rig's main light unless `hair_shadow_light_fixed`.
    pub post: PostSettings,
    /// Keep `post.hair_shadow.light_direction` as given instead of the main light's.
    pub hair_shadow_light_fixed: bool,
    /// Also read back the G-buffer and depth (for AOVs and the inspector).
    pub gbuffer: bool,
    /// Draw the materials' hull outlines (MToon's outline pass); the post outlines are
    /// switched in `post`.
    pub hull_outlines: bool,
    /// Run the ID pass and read back its object and bone ids (ID mattes, Cryptomatte).
    pub ids: bool,
    /// With `gbuffer`, the targets to read back (bit i = `sumi_gbuffer::layout::TARGETS[i]`;
    /// only they are cleared, and the stencil is not read back); `None`: every target an AOV
    /// decodes (the emission target with `emission`) and the stencil.
    /// `sumi::capture::gbuffer_targets` gives the mask of a list of AOVs.
    pub gbuffer_targets: Option<u32>,
    /// With `gbuffer`, also read back the emission target, which only the emission AOV
    /// (`sumi::capture::Aov::Emission`) reads: 4 bytes a pixel of readback buffer and as
    /// much again of host copy.
    pub emission: bool,
    /// How many times larger than the output `width` and `height` are (supersampling);
    /// only for messages, such as a refused frame's size.
    pub supersample: u32,
}

impl FrameRequest {
    /// Whether this request's frame of `scene` lights its opaque surfaces forward: the
    /// forward variant was asked for, no pass reads the G-buffer, no readback reads more
    /// of it than the depth and the normal target (which the forward pass then writes too:
    /// the depth and normal AOVs), and no ID pass tests against the scene depth (whose
    /// format has no stencil in a forward frame).
    pub fn lights_forward(&self, scene: &GpuScene) -> bool {
        self.lighting == LightingVariant::Forward
            && (!self.gbuffer || self.forward_gbuffer_targets().is_some())
            && !self.ids
            && !sumi_post::reads_gbuffer(scene, &self.post, self.height)
    }

    /// Whether a frame lit forward writes the normal target: `Some(true)` when the
    /// G-buffer is read back and its targets are exactly the normal one, `Some(false)`
    /// when none is read back (or only the depth), `None` when the readback needs other
    /// targets or the stencil, which only the deferred frame writes.
    fn forward_gbuffer_targets(&self) -> Option<bool> {
        let normal = 1u32 << sumi_toon::NORMAL_TARGET;
        match (self.gbuffer, self.gbuffer_targets) {
            (false, _) => Some(false),
            (true, Some(0)) => Some(false),
            (true, Some(mask)) if mask == normal => Some(true),
            _ => None,
        }
    }

    /// This request with a deferred lighting variant (for what reads the G-buffer of any
    /// frame, such as the pixel inspector).
    pub fn deferred(&self) -> FrameRequest {
        let mut request = *self;
        if request.lighting == LightingVariant::Forward {
            request.lighting = LightingVariant::Fullscreen;
        }
        request
    }

    /// A frame of `width` x `height` with every feature on and the default lighting.
    pub fn new(width: u32, height: u32) -> FrameRequest {
        FrameRequest {
            width,
            height,
            lighting: LightingVariant::default(),
            post: PostSettings::default(),
            hair_shadow_light_fixed: false,
            gbuffer: false,
            emission: false,
            ids: false,
            gbuffer_targets: None,
            hull_outlines: true,
            supersample: 1,
        }
    }
}

/// The graph images of a frame.
pub struct FramePasses {
    /// The G-buffer, depths and stencil. The colour targets and the stencil are written only
    /// when the frame is deferred ([`FrameRequest::lights_forward`] false): a host that reads
    /// them from its own passes sets `gbuffer` or a deferred lighting variant. The depth is
    /// always written.
    pub gbuffer: GBufferTargets,
    /// The main light's shadow map, when the rig casts one.
    pub shadow_map: Option<ImageHandle>,
    /// The final scene-linear HDR colour (lit, then post passes).
    pub beauty: ImageHandle,
    /// The display image (RGBA8, sRGB-encoded) when the output transform is on.
    pub display: Option<ImageHandle>,
    /// The ID image (`R32G32_UINT`: object + 1; (material + 1) << 8 | humanoid bone + 1)
    /// when the request asks for ids.
    pub ids: Option<ImageHandle>,
}

/// The pipelines of a frame.
pub struct FramePipelines<'a> {
    /// Base pass and depth-only passes.
    pub base: &'a BasePipelines,
    /// Lighting and shadow map.
    pub lighting: &'a ToonLighting,
    /// Hull outlines and transparent materials.
    pub forward: &'a ForwardPipelines,
    /// Post passes.
    pub post: &'a PostPipelines,
    /// The ID pass, when ids are asked for.
    pub ids: Option<&'a IdPipelines>,
}

/// Adds shadow map, base passes, lighting, the forward passes (hull outlines, transparent
/// materials) and the post passes for `request` to `graph`.
pub fn add_frame_passes<'a>(
    graph: &mut RenderGraph<'a>,
    scene: &'a GpuScene,
    pipelines: FramePipelines<'a>,
    request: &FrameRequest,
) -> FramePasses {
    let lighting = pipelines.lighting;
    let geometry = add_deform_pass(graph, scene, pipelines.base.deform());
    let shadow_map = lighting.add_shadow_pass(graph, scene, pipelines.base, &geometry);
    let forward = request.lights_forward(scene);
    // The colour targets are read outside drawn pixels only when the G-buffer is read back.
    let writes = match (forward, request.gbuffer, request.gbuffer_targets) {
        (true, _, _) => GBufferWrites::DepthOnly,
        (false, false, _) => GBufferWrites::Shaded {
            cleared: 0,
            prepass: None,
        },
        (false, true, Some(mask)) => GBufferWrites::Shaded {
            cleared: mask,
            prepass: None,
        },
        (false, true, None) => GBufferWrites::Shaded {
            cleared: u32::MAX,
            prepass: None,
        },
    };
    let mut gbuffer = add_base_passes_with(
        graph,
        scene,
        pipelines.base,
        &geometry,
        request.width,
        request.height,
        writes,
    );
    let ids = match (request.ids, pipelines.ids) {
        (true, Some(p)) => Some(add_id_pass(
            graph,
            scene,
            p,
            &geometry,
            &gbuffer.depth,
            (request.width, request.height),
        )),
        _ => None,
    };
    let inputs = ForwardInputs {
        geometry: &geometry,
        shadow_map: shadow_map.as_ref(),
        hull_outlines: request.hull_outlines,
        forward,
    };
    let mut lit = if forward {
        let normal = match request.forward_gbuffer_targets() {
            Some(true) => gbuffer.targets.get_mut(sumi_toon::NORMAL_TARGET),
            _ => None,
        };
        let targets = ForwardOpaqueTargets {
            depth: &gbuffer.depth,
            normal,
            width: request.width,
            height: request.height,
        };
        add_forward_opaque_pass(graph, scene, pipelines.forward, lighting, &inputs, targets)
    } else {
        lighting.add_lighting_pass(
            graph,
            scene,
            &gbuffer,
            shadow_map.as_ref(),
            request.lighting,
        )
    };
    add_forward_passes(
        graph,
        scene,
        pipelines.forward,
        lighting,
        inputs,
        ForwardTargets {
            lit: &mut lit,
            depth: &mut gbuffer.depth,
        },
    );
    let mut post = request.post;
    if !request.hair_shadow_light_fixed {
        let rig = lighting.rig();
        if let Some(main) = rig.main_light() {
            post.hair_shadow.light_direction = rig.lights[main].direction;
        }
    }
    let images = add_post_passes(graph, pipelines.post, &gbuffer, scene, lit, &post);
    FramePasses {
        gbuffer,
        shadow_map,
        beauty: images.hdr,
        display: images.display,
        ids,
    }
}
