//! `sumi-post`: the post-processing passes that read the G-buffer after the lighting pass:
//! outlines (outer, inner and colour lines, anti-aliased, resolution-independent widths, no
//! false lines at grazing angles), eyebrows through hair, hair shadow on the face, and the
//! output transform (exposure, tone mapping, sRGB) for display images.
//!
//! Each feature is a free function that adds its pass(es) to a render graph
//! ([`outline::add_outline_pass`], [`eyebrow::add_eyebrow_pass`],
//! [`hair_shadow::add_hair_shadow_pass`], [`output::add_output_transform_pass`]);
//! [`add_post_passes`] chains them all in the fewest passes (hair shadow, an edge pass, a
//! line-tile pass, one line pass drawn in place, the display pass). Every formula has a Rust twin ([`twin`], [`output`]). See
//! `docs/post.md`.
#![warn(missing_docs)]

#[macro_use]
extern crate sumi_core;

pub mod eyebrow;
pub mod gpu_types;
pub mod hair_shadow;
pub mod lines;
pub mod outline;
pub mod output;
pub mod pipelines;
pub mod settings;
pub mod twin;

/// The shaders of this crate, compiled from `glsl/post` at build time.
pub mod shaders {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

pub use pipelines::{PostPipelines, DISPLAY_FORMAT, EDGE_FORMAT, HDR_FORMAT};
pub use settings::{
    EyebrowParams, HairShadowParams, LineKind, OutlineParams, OutputParams, PostSettings, Tonemap,
};

use lines::{add_line_chain, LineChain};
use outline::{line_reach, widest_line, Edges};
use sumi_core::graph::{ImageHandle, RenderGraph};
use sumi_gbuffer::base_pass::GBufferTargets;
use sumi_gbuffer::upload::GpuScene;

/// Name of the line pass of [`add_post_passes`].
pub const LINE_PASS: &str = "post lines";

/// The images the post chain produced.
pub struct PostImages {
    /// The final scene-linear HDR image (for EXR): the input itself (written in place by
    /// the line pass) or the hair shadow's output.
    pub hdr: ImageHandle,
    /// The display image ([`DISPLAY_FORMAT`], sRGB-encoded) when the output transform is on.
    pub display: Option<ImageHandle>,
    /// The edge pass's images when it ran (for debugging and AOVs).
    pub edges: Option<Edges>,
}

/// The enabled post outlines, the eyebrows-through-hair settings when the scene has
/// eyebrows, and the line passes' search reach at `height` (0: no line drawn).
fn line_features<'s>(
    scene: &GpuScene,
    settings: &'s PostSettings,
    height: u32,
) -> (Option<&'s OutlineParams>, Option<&'s EyebrowParams>, u32) {
    let outline = Some(&settings.outline).filter(|o| o.enabled);
    // Eyebrows through hair need eyebrow materials in the scene.
    let has_eyebrows = scene.any_material_has_flag(sumi_gbuffer::encoding::FLAG_EYEBROW);
    let eyebrow = Some(&settings.eyebrow).filter(|e| e.enabled && has_eyebrows);
    let widest = widest_line(
        &scene.material_params,
        outline::metres_to_1080(scene),
        outline,
        eyebrow,
    );
    (outline, eyebrow, line_reach(widest, height))
}

/// Whether [`add_post_passes`] adds a pass that reads the G-buffer for `scene` at `height`
/// (the hair shadow, the edge and line passes); the display transform reads only the lit
/// image. A frame none of whose passes reads the G-buffer can light its surfaces forward.
pub fn reads_gbuffer(scene: &GpuScene, settings: &PostSettings, height: u32) -> bool {
    let (_, eyebrow, reach) = line_features(scene, settings, height);
    hair_shadow::hair_shadow_applies(scene, &settings.hair_shadow) || reach > 0 || eyebrow.is_some()
}

/// Adds every enabled post pass of `settings` after the lighting pass, in the fewest
/// passes: the hair shadow (into a new image), then one edge pass (lines, covered eyebrows
/// and their outline), its line-tile pass and one line pass drawing the eyebrows and lines
/// in place, then the display pass. `hdr` is the lit scene-linear image (read it back or
/// bind it before handing it over if it is needed unchanged later), 0 outside
/// [`output::lit_area`] (the display pass transforms only that area).
pub fn add_post_passes<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    hdr: ImageHandle,
    settings: &PostSettings,
) -> PostImages {
    let (outline, eyebrow, reach) = line_features(scene, settings, gbuffer.height);
    let mut hdr = hair_shadow::add_hair_shadow_pass(
        graph,
        pipelines,
        gbuffer,
        scene,
        hdr,
        &settings.hair_shadow,
    );
    let mut edges = None;
    if reach > 0 || eyebrow.is_some() {
        let chain = LineChain {
            outline,
            eyebrow,
            reach,
            names: [outline::EDGE_PASS, outline::TILE_PASS, LINE_PASS],
        };
        let found = add_line_chain(graph, pipelines, gbuffer, scene, &mut hdr, &chain);
        edges = Some(found);
    }
    let display = output::add_output_transform_pass(
        graph,
        pipelines,
        &hdr,
        (gbuffer.width, gbuffer.height),
        output::lit_area(scene),
        &settings.output,
    );
    PostImages {
        hdr,
        display,
        edges,
    }
}

/// The same chain as [`add_post_passes`] with its own passes for each
/// feature, in the same order (hair shadow, eyebrows, outlines, output transform), so that
/// each feature's GPU time can be read from the frame's timings by pass name
/// ([`hair_shadow::HAIR_SHADOW_PASS`]; [`eyebrow::EYEBROW_EDGE_PASS`],
/// [`eyebrow::EYEBROW_TILE_PASS`], [`eyebrow::EYEBROW_PASS`]; [`outline::EDGE_PASS`],
/// [`outline::TILE_PASS`], [`outline::OUTLINE_PASS`]; [`output::OUTPUT_PASS`]). The result
/// equals the fused chain's up to rounding, except where the eyebrow outline and other lines
/// overlap (drawn one over the other instead of the nearer one winning). `edges` is `None`.
pub fn add_separate_passes<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    hdr: ImageHandle,
    settings: &PostSettings,
) -> PostImages {
    let hdr = hair_shadow::add_hair_shadow_pass(
        graph,
        pipelines,
        gbuffer,
        scene,
        hdr,
        &settings.hair_shadow,
    );
    let hdr = eyebrow::add_eyebrow_pass(graph, pipelines, gbuffer, scene, hdr, &settings.eyebrow);
    let hdr = outline::add_outline_pass(graph, pipelines, gbuffer, scene, hdr, &settings.outline);
    let display = output::add_output_transform_pass(
        graph,
        pipelines,
        &hdr,
        (gbuffer.width, gbuffer.height),
        output::lit_area(scene),
        &settings.output,
    );
    PostImages {
        hdr,
        display,
        edges: None,
    }
}
