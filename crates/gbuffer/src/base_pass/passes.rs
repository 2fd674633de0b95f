//! The base pass (G-buffer + depth/stencil) and the depth-only passes (eyebrow custom
//! depth, hair depth), added to a render graph.

use super::pipelines::{
    scene_depth_format, BasePipelines, CUSTOM_DEPTH_FORMAT, SLOT_BINDINGS, TABLE_BINDINGS,
};
use crate::deform::{add_deform_pass, SceneGeometry};
use crate::gpu_types::TEXTURE_SLOTS;
use crate::layout::TARGETS;
use crate::pack::target_format;
use crate::shaders::depth_only_frag;
use crate::upload::{Draw, GpuScene};
use sumi_core::graph::StaticDescriptor;
use sumi_core::graph::{
    Access, ClearValue, ImageHandle, LoadOp, PassContext, PassKind, RenderGraph, TransientImage,
};
use sumi_core::vk;
use sumi_core::{CoreError, DescriptorKind, Pipeline};

/// The graph images the base passes write.
pub struct GBufferTargets {
    /// The colour targets in [`TARGETS`] order (color, normal, surface, toon, masks, emission).
    pub targets: Vec<ImageHandle>,
    /// Scene depth (cleared to 1 = background) and stencil (`gpu_types::STENCIL_*`).
    pub depth: ImageHandle,
    /// Depth of the eyebrows alone (1 where there is no eyebrow).
    pub custom_depth: ImageHandle,
    /// Depth of the hair alone (1 where there is no hair).
    pub hair_depth: ImageHandle,
    /// Render width.
    pub width: u32,
    /// Render height.
    pub height: u32,
}

/// The push constants of `draw` in every shader that draws the scene: instance row and
/// material row (`scene_vertex.glsl`'s `Draw` block).
pub fn push_constants(draw: &Draw) -> [u8; 8] {
    let mut bytes = [0u8; 8];
    bytes[..4].copy_from_slice(&draw.instance.to_le_bytes());
    bytes[4..].copy_from_slice(&draw.material.to_le_bytes());
    bytes
}

fn missing(kind: &str) -> CoreError {
    CoreError::Invalid(format!(
        "no {kind} pipeline for a draw (BasePipelines made for another scene?)"
    ))
}

/// How [`record_draws`] binds and draws: which vertices, the bindings of the material's
/// texture slots, whether draws set the stencil reference, the frame uniforms.
#[derive(Clone, Copy)]
pub struct DrawBinding<'b> {
    /// Deformed instances read the posed vertex buffer (the frame ran the deform pass);
    /// otherwise every draw reads the rest vertices.
    pub posed: bool,
    /// Binding of each texture slot, in slot order (a shorter list binds fewer slots).
    pub slot_bindings: &'b [u32],
    /// Set each draw's stencil reference (the pipelines have dynamic stencil reference).
    pub stencil: bool,
    /// Uniform buffer of the `FrameUniforms` to render with.
    pub frame_uniforms: vk::Buffer,
}

/// Records `draws` with the pipeline `pick` gives each, binding the frame uniforms and the
/// instance and material tables ([`TABLE_BINDINGS`]) once per pipeline with the pass's own
/// descriptors, and the material's textures per draw.
pub fn record_draws<'p>(
    ctx: &mut PassContext<'_>,
    scene: &GpuScene,
    draws: impl Iterator<Item = &'p Draw>,
    pick: impl Fn(&Draw) -> Option<&'p Pipeline>,
    binding: DrawBinding<'_>,
) -> sumi_core::Result<()> {
    let DrawBinding {
        posed,
        slot_bindings,
        stencil,
        frame_uniforms,
    } = binding;
    let [frame, instances, materials] = TABLE_BINDINGS;
    let mut tables = scene.table_descriptors(frame, instances, materials);
    tables[0] = StaticDescriptor::buffer(frame, DescriptorKind::UniformBuffer, frame_uniforms);
    let mut bound: Option<*const Pipeline> = None;
    let mut vertex_buffer = scene.vertices.raw;
    ctx.bind_vertex_buffer(vertex_buffer, 0);
    ctx.bind_index_buffer_u32(scene.indices.raw);
    for draw in draws {
        let (buffer, vertex_offset) = scene.vertex_source(draw, posed);
        if buffer != vertex_buffer {
            ctx.bind_vertex_buffer(buffer, 0);
            vertex_buffer = buffer;
        }
        let pipeline = pick(draw).ok_or_else(|| missing("base"))?;
        let textures = scene.material_descriptors(draw.material, slot_bindings);
        if bound != Some(pipeline as *const Pipeline) {
            let mut all = tables.to_vec();
            all.extend_from_slice(&textures);
            ctx.bind_pipeline_with(pipeline, &all)?;
            bound = Some(pipeline as *const Pipeline);
        } else {
            ctx.push_per_draw(pipeline, &textures)?;
        }
        if stencil {
            ctx.set_stencil_reference(draw.stencil);
        }
        ctx.push_constants(pipeline, &push_constants(draw))?;
        ctx.draw_indexed(draw.index_count, draw.first_index, vertex_offset);
    }
    Ok(())
}

/// Adds the deform pass (when the scene deforms), the base pass and the two depth-only
/// passes for `scene` at `width` x `height` (the view comes from [`GpuScene::set_view`],
/// the pose from [`GpuScene::set_pose`]). Every G-buffer texel is defined: the background
/// is cleared to 0 (what AOVs, debug views and read-backs need).
pub fn add_base_passes<'a>(
    graph: &mut RenderGraph<'a>,
    scene: &'a GpuScene,
    pipelines: &'a BasePipelines,
    width: u32,
    height: u32,
) -> GBufferTargets {
    let geometry = add_deform_pass(graph, scene, pipelines.deform());
    let writes = GBufferWrites::Shaded {
        cleared: u32::MAX,
        prepass: None,
    };
    add_base_passes_with(graph, scene, pipelines, &geometry, width, height, writes)
}

/// What [`add_base_passes_with`] writes besides the scene depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GBufferWrites {
    /// The base pass shades the G-buffer; bit i of `cleared` = colour target i is cleared
    /// first (an uncleared target is undefined where nothing is drawn).
    Shaded {
        /// The colour targets to clear.
        cleared: u32,
        /// Whether a depth prepass is drawn first; `None`: when it pays ([`prepass_pays`]).
        /// The targets, depth and stencil are the same either way.
        prepass: Option<bool>,
    },
    /// Only the depth prepass (and the custom depths, for the passes that read them): a
    /// frame lit forward that no pass and no readback reads the G-buffer of. The colour
    /// targets are declared and never written; the scene depth is
    /// [`FORWARD_DEPTH_FORMAT`](super::FORWARD_DEPTH_FORMAT), without stencil.
    DepthOnly,
}

/// Declares that the pass reads the frame's posed vertices, if any.
pub fn read_geometry(pass: &mut sumi_core::graph::PassBuilder<'_, '_>, geometry: &SceneGeometry) {
    if let Some(posed) = &geometry.posed {
        pass.read_buffer(posed, Access::VertexBuffer);
    }
}

/// [`add_base_passes`] with the frame's geometry (from [`add_deform_pass`], added once per
/// frame before every drawing pass) and what to write: the G-buffer with the colour targets
/// to clear (as read-backs need), or the depth alone. An uncleared target is undefined where
/// nothing is drawn (depth 1): the lighting and post passes never read it there (the depth
/// test, or the depth checked first), and a 1080p frame saves six full-screen clears. Depth
/// and stencil are always cleared.
pub fn add_base_passes_with<'a>(
    graph: &mut RenderGraph<'a>,
    scene: &'a GpuScene,
    pipelines: &'a BasePipelines,
    geometry: &SceneGeometry,
    width: u32,
    height: u32,
    writes: GBufferWrites,
) -> GBufferTargets {
    let posed = geometry.posed.is_some();
    let image = |graph: &mut RenderGraph<'a>, name: &str, format| {
        graph.create_image(
            name,
            TransientImage {
                format,
                width,
                height,
            },
        )
    };
    let mut targets: Vec<ImageHandle> = TARGETS
        .iter()
        .enumerate()
        .map(|(i, t)| image(graph, &format!("gbuffer {}", t.name), target_format(i)))
        .collect();
    let forward = writes == GBufferWrites::DepthOnly;
    let mut depth = image(graph, "scene depth", scene_depth_format(forward));

    // Depth first, so the base pass shades each pixel once whatever the draw order, unless
    // the scene's triangles are so dense on screen that drawing them twice costs more than
    // the overdraw (the forward frame, whose fragments are lit, always takes it).
    let prepass = match writes {
        GBufferWrites::DepthOnly => true,
        GBufferWrites::Shaded { prepass, .. } => {
            prepass.unwrap_or_else(|| prepass_pays(scene, width, height))
        }
    };
    if prepass {
        let mut pass = graph.add_pass("depth prepass", PassKind::Raster);
        pass.depth(&mut depth, LoadOp::Clear(ClearValue::DepthStencil(1.0, 0)));
        read_geometry(&mut pass, geometry);
        pass.execute(move |ctx| {
            record_draws(
                ctx,
                scene,
                scene.draws.iter().filter(|d| d.opaque()),
                |d| pipelines.prepass(d.key, forward),
                DrawBinding {
                    posed,
                    slot_bindings: &[depth_only_frag::T_BASE_COLOR],
                    stencil: false,
                    frame_uniforms: scene.frame.raw,
                },
            )
        });
    }

    if let GBufferWrites::Shaded { cleared, .. } = writes {
        add_gbuffer_pass(
            graph,
            scene,
            pipelines,
            geometry,
            GBufferPassTargets {
                targets: &mut targets,
                depth: &mut depth,
                cleared,
                depth_cleared: !prepass,
            },
        );
    }
    let custom_depth = add_depth_pass(
        graph,
        scene,
        pipelines,
        DepthPass {
            name: "eyebrow custom depth",
            geometry,
            frame_uniforms: scene.frame.raw,
            width,
            height,
        },
        |d| d.eyebrow && d.opaque(),
    );
    let hair_depth = add_depth_pass(
        graph,
        scene,
        pipelines,
        DepthPass {
            name: "hair depth",
            geometry,
            frame_uniforms: scene.frame.raw,
            width,
            height,
        },
        |d| d.hair && d.opaque(),
    );
    GBufferTargets {
        targets,
        depth,
        custom_depth,
        hair_depth,
        width,
        height,
    }
}

/// Screen pixels per opaque triangle below which the deferred frame skips its depth
/// prepass. On llvmpipe a triangle's setup and binning cost about as much as shading a few
/// dozen G-buffer pixels: the demo bust (43k triangles, 10 pixels of its screen rectangle
/// each at 1080p) draws its frame 12 ms faster without the prepass, Godette (3.4k
/// triangles, 150-230 pixels each, layered hair) 4 ms slower (`docs/performance.md`).
pub const PREPASS_MIN_PIXELS_PER_TRIANGLE: u64 = 64;

/// Whether a deferred frame of `width` x `height` draws the depth prepass: unless the opaque
/// draws have more than one triangle per [`PREPASS_MIN_PIXELS_PER_TRIANGLE`] pixels of the
/// scene's screen rectangle. Either way the G-buffer, depth and stencil come out the same.
pub fn prepass_pays(scene: &GpuScene, width: u32, height: u32) -> bool {
    let triangles: u64 = scene
        .draws
        .iter()
        .filter(|d| d.opaque())
        .map(|d| u64::from(d.index_count / 3))
        .sum();
    let pixels = match scene.view.screen_rect(&scene.bounds, 2.0) {
        Some((_, _, w, h)) => u64::from(w.min(width)) * u64::from(h.min(height)),
        None => return true,
    };
    triangles * PREPASS_MIN_PIXELS_PER_TRIANGLE <= pixels
}

/// What the base pass writes: the G-buffer targets (`cleared` bit i: target i is cleared
/// first) and the scene depth and stencil (cleared first without a prepass).
struct GBufferPassTargets<'h> {
    targets: &'h mut [ImageHandle],
    depth: &'h mut ImageHandle,
    cleared: u32,
    depth_cleared: bool,
}

/// The base pass: the opaque draws' materials into the G-buffer targets and the stencil,
/// depth tested against the prepass's depth (or, without one, drawing the depth itself).
fn add_gbuffer_pass<'a>(
    graph: &mut RenderGraph<'a>,
    scene: &'a GpuScene,
    pipelines: &'a BasePipelines,
    geometry: &SceneGeometry,
    out: GBufferPassTargets<'_>,
) {
    let posed = geometry.posed.is_some();
    let mut pass = graph.add_pass("base pass", PassKind::Raster);
    for (i, t) in out.targets.iter_mut().enumerate() {
        let load = if out.cleared & (1 << i) != 0 {
            LoadOp::Clear(ClearValue::Color([0.0; 4]))
        } else {
            LoadOp::DontCare
        };
        pass.color(t, load);
    }
    let depth_load = if out.depth_cleared {
        LoadOp::Clear(ClearValue::DepthStencil(1.0, 0))
    } else {
        LoadOp::Load
    };
    pass.depth(out.depth, depth_load);
    read_geometry(&mut pass, geometry);
    pass.execute(move |ctx| {
        record_draws(
            ctx,
            scene,
            scene.draws.iter().filter(|d| d.opaque()),
            |d| pipelines.gbuffer(d.key),
            DrawBinding {
                posed,
                slot_bindings: &SLOT_BINDINGS[..TEXTURE_SLOTS.len()],
                stencil: true,
                frame_uniforms: scene.frame.raw,
            },
        )
    });
}

/// What a depth-only pass renders: its name, the frame uniforms it uses (a camera's, or a
/// light's for a shadow map) and its size.
#[derive(Clone, Copy)]
pub struct DepthPass<'n> {
    /// Pass and image name.
    pub name: &'n str,
    /// The frame's geometry (posed vertices when the scene deforms).
    pub geometry: &'n SceneGeometry,
    /// Uniform buffer holding the `FrameUniforms` of the view to render from.
    pub frame_uniforms: vk::Buffer,
    /// Width of the depth image.
    pub width: u32,
    /// Height of the depth image.
    pub height: u32,
}

/// Adds a depth-only pass ([`CUSTOM_DEPTH_FORMAT`], cleared to 1) of the draws `select`
/// keeps, alpha-tested like the base pass, and returns its depth image. The eyebrow custom
/// depth, the hair depth and the toon crate's shadow map are such passes.
pub fn add_depth_pass<'a>(
    graph: &mut RenderGraph<'a>,
    scene: &'a GpuScene,
    pipelines: &'a BasePipelines,
    pass: DepthPass<'_>,
    select: impl Fn(&Draw) -> bool + 'a,
) -> ImageHandle {
    let target = graph.create_image(
        pass.name,
        TransientImage {
            format: CUSTOM_DEPTH_FORMAT,
            width: pass.width,
            height: pass.height,
        },
    );
    add_depth_pass_into(graph, scene, pipelines, pass, select, target)
}

/// [`add_depth_pass`] into `target` (a [`CUSTOM_DEPTH_FORMAT`] image of the pass's size,
/// e.g. an imported one that outlives the frame).
pub fn add_depth_pass_into<'a>(
    graph: &mut RenderGraph<'a>,
    scene: &'a GpuScene,
    pipelines: &'a BasePipelines,
    pass: DepthPass<'_>,
    select: impl Fn(&Draw) -> bool + 'a,
    mut target: ImageHandle,
) -> ImageHandle {
    let frame = pass.frame_uniforms;
    let posed = pass.geometry.posed.is_some();
    let mut node = graph.add_pass(pass.name, PassKind::Raster);
    node.depth(&mut target, LoadOp::Clear(ClearValue::DepthStencil(1.0, 0)));
    read_geometry(&mut node, pass.geometry);
    node.execute(move |ctx| {
        record_draws(
            ctx,
            scene,
            scene.draws.iter().filter(|d| select(d)),
            |d| pipelines.depth(d.key),
            DrawBinding {
                posed,
                slot_bindings: &[depth_only_frag::T_BASE_COLOR],
                stencil: false,
                frame_uniforms: frame,
            },
        )
    });
    target
}
