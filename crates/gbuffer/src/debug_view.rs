//! Debug views of the G-buffer: a full-screen pass that paints one meaning at a time
//! (shading-model colours, normal, base colour, each mask, material index, depths), and its
//! Rust twin, which the tests compare against the GPU.

use crate::base_pass::GBufferTargets;
use crate::encoding::GBuffer;
use crate::error::Result;
use crate::pack::srgb_encode;
use crate::shaders::{self, debug_view_frag as b};
use glam::Vec3;
use sumi_core::graph::{ImageHandle, LoadOp, PassKind, RenderGraph, TransientImage};
use sumi_core::vk;
use sumi_core::{BindingDecl, DescriptorKind, Device, GraphicsPipelineDesc, Pipeline};
use sumi_core::{Sampler, SamplerDesc};

/// One debug view (the number is the shader's view id).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DebugView {
    /// Each shading model in its own colour (black = background).
    ShadingModel = 0,
    /// World normal as `n * 0.5 + 0.5`.
    Normal = 1,
    /// Base colour (sRGB-encoded for display).
    BaseColor = 2,
    /// Ambient occlusion.
    Ao = 3,
    /// Roughness.
    Roughness = 4,
    /// Metallic.
    Metallic = 5,
    /// Material index as a hash colour.
    MaterialIndex = 6,
    /// Toon shadow mask.
    ShadowMask = 7,
    /// Face SDF at u.
    FaceSdf = 8,
    /// Face SDF at 1 - u.
    FaceSdfMirrored = 9,
    /// Hair highlight mask.
    HighlightMask = 10,
    /// Outline ID as a hash colour (black = none).
    OutlineId = 11,
    /// Extra-lines mask.
    LinesMask = 12,
    /// Hair mask.
    HairMask = 13,
    /// Flags: eyebrow red, receives hair shadow green, casts hair shadow blue; dim
    /// without the outline flag.
    Flags = 14,
    /// Scene depth (white near, black far or background).
    Depth = 15,
    /// Eyebrow custom depth.
    CustomDepth = 16,
    /// Hair depth.
    HairDepth = 17,
}

impl DebugView {
    /// Every view, in id order.
    pub const ALL: [DebugView; 18] = [
        DebugView::ShadingModel,
        DebugView::Normal,
        DebugView::BaseColor,
        DebugView::Ao,
        DebugView::Roughness,
        DebugView::Metallic,
        DebugView::MaterialIndex,
        DebugView::ShadowMask,
        DebugView::FaceSdf,
        DebugView::FaceSdfMirrored,
        DebugView::HighlightMask,
        DebugView::OutlineId,
        DebugView::LinesMask,
        DebugView::HairMask,
        DebugView::Flags,
        DebugView::Depth,
        DebugView::CustomDepth,
        DebugView::HairDepth,
    ];

    /// The kebab-case name used on the command line (`shading-model`, `normal`, ...).
    pub fn name(self) -> &'static str {
        [
            "shading-model",
            "normal",
            "base-color",
            "ao",
            "roughness",
            "metallic",
            "material-index",
            "shadow-mask",
            "face-sdf",
            "face-sdf-mirrored",
            "highlight-mask",
            "outline-id",
            "lines-mask",
            "hair-mask",
            "flags",
            "depth",
            "custom-depth",
            "hair-depth",
        ][self as usize]
    }

    /// The view named `name` (see [`DebugView::name`]).
    pub fn from_name(name: &str) -> Option<DebugView> {
        DebugView::ALL.into_iter().find(|v| v.name() == name)
    }
}

/// How depths are mapped to grey: camera planes and the linear-depth range shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthDisplay {
    /// Camera near plane.
    pub near: f32,
    /// Camera far plane (0 = infinite).
    pub far: f32,
    /// Linear depth shown white.
    pub show_near: f32,
    /// Linear depth shown black.
    pub show_far: f32,
}

/// The palette of the shading-model view (index = model ID; red = unknown ID).
pub fn model_color(model: u8) -> Vec3 {
    match model {
        0 => Vec3::splat(0.5),
        1 => Vec3::new(0.2, 0.4, 1.0),
        2 => Vec3::new(1.0, 0.6, 0.2),
        3 => Vec3::new(1.0, 0.75, 0.8),
        4 => Vec3::new(0.6, 0.3, 0.9),
        5 => Vec3::new(0.3, 0.9, 0.4),
        _ => Vec3::X,
    }
}

/// The hash colour of a material index or outline ID.
pub fn index_color(index: u32) -> Vec3 {
    let h = index.wrapping_add(1).wrapping_mul(2_654_435_761);
    Vec3::new(
        (h & 255) as f32,
        ((h >> 8) & 255) as f32,
        ((h >> 16) & 255) as f32,
    ) / 255.0
}

fn depth_display(d: f32, p: &DepthDisplay) -> f32 {
    if d >= 1.0 {
        return 0.0;
    }
    let z = if p.far > 0.0 {
        p.near * p.far / (p.far - d * (p.far - p.near))
    } else {
        p.near / (1.0 - d).max(1e-7)
    };
    ((p.show_far - z) / (p.show_far - p.show_near).max(1e-6)).clamp(0.0, 1.0)
}

/// The colour the GPU view paints for a pixel (Rust twin of `debug_view.frag`), from its
/// decoded G-buffer and its scene, custom and hair depths.
pub fn view_color(view: DebugView, g: &GBuffer, depths: [f32; 3], p: &DepthDisplay) -> Vec3 {
    let background = depths[0] >= 1.0;
    let fill = |v: f32| Vec3::splat(v);
    match view {
        DebugView::ShadingModel if background => Vec3::ZERO,
        DebugView::ShadingModel => model_color(g.shading_model),
        DebugView::Normal if background => Vec3::ZERO,
        DebugView::Normal => g.normal * 0.5 + 0.5,
        DebugView::BaseColor => g.base_color.map(srgb_encode),
        DebugView::Ao => fill(g.ao),
        DebugView::Roughness => fill(g.roughness),
        DebugView::Metallic => fill(g.metallic),
        DebugView::MaterialIndex if background => Vec3::ZERO,
        DebugView::MaterialIndex => index_color(u32::from(g.material_index)),
        DebugView::ShadowMask => fill(g.shadow_mask),
        DebugView::FaceSdf => fill(g.face_sdf),
        DebugView::FaceSdfMirrored => fill(g.face_sdf_mirrored),
        DebugView::HighlightMask => fill(g.highlight_mask),
        DebugView::OutlineId if g.outline_id == 0 => Vec3::ZERO,
        DebugView::OutlineId => index_color(u32::from(g.outline_id)),
        DebugView::LinesMask => fill(g.lines_mask),
        DebugView::HairMask => fill(g.hair_mask),
        DebugView::Flags => {
            let bit = |i: u8| f32::from((g.flags >> i) & 1);
            let scale = if g.flags & 8 != 0 { 1.0 } else { 0.5 };
            Vec3::new(bit(0), bit(1), bit(2)) * scale
        }
        DebugView::Depth => fill(depth_display(depths[0], p)),
        DebugView::CustomDepth => fill(depth_display(depths[1], p)),
        DebugView::HairDepth => fill(depth_display(depths[2], p)),
    }
}

/// Format of a debug view image.
pub const DEBUG_VIEW_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The debug-view pipeline and its nearest sampler.
pub struct DebugViewPipeline {
    pipeline: Pipeline,
    sampler: Sampler,
}

const INPUTS: [u32; 8] = [
    b::U_COLOR,
    b::U_NORMAL,
    b::U_SURFACE,
    b::U_TOON,
    b::U_MASKS,
    b::U_DEPTH,
    b::U_CUSTOM_DEPTH,
    b::U_HAIR_DEPTH,
];

impl DebugViewPipeline {
    /// Creates the pipeline.
    pub fn new(device: &Device) -> Result<DebugViewPipeline> {
        let decls = INPUTS.map(|i| BindingDecl::new(i, DescriptorKind::CombinedImageSampler));
        let mut desc = GraphicsPipelineDesc::new(
            "gbuffer debug view",
            &sumi_core::shaders::FULLSCREEN_VERT,
            Some(&shaders::DEBUG_VIEW_FRAG),
        );
        desc.bindings = &decls;
        desc.color_formats = &[DEBUG_VIEW_FORMAT];
        desc.blend = &[false];
        Ok(DebugViewPipeline {
            pipeline: Pipeline::graphics(device, &desc)?,
            sampler: Sampler::new(device, "debug view sampler", SamplerDesc::NEAREST_CLAMP)?,
        })
    }
}

/// Adds a pass that paints `view` of `gbuffer` into a new RGBA8 image and returns it.
pub fn add_debug_view<'a>(
    graph: &mut RenderGraph<'a>,
    pipeline: &'a DebugViewPipeline,
    gbuffer: &GBufferTargets,
    view: DebugView,
    depth: DepthDisplay,
) -> ImageHandle {
    let mut out = graph.create_image(
        &format!("debug view {}", view.name()),
        TransientImage {
            format: DEBUG_VIEW_FORMAT,
            width: gbuffer.width,
            height: gbuffer.height,
        },
    );
    let sampler = pipeline.sampler.raw;
    let mut pass = graph.add_pass(&format!("debug view {}", view.name()), PassKind::Raster);
    pass.color(&mut out, LoadOp::DontCare);
    // The first five targets: no view shows the emission target.
    let sources = gbuffer.targets[..5].iter().chain([
        &gbuffer.depth,
        &gbuffer.custom_depth,
        &gbuffer.hair_depth,
    ]);
    for (binding, image) in INPUTS.iter().zip(sources) {
        pass.bind_sampled_with(*binding, image, sampler);
    }
    pass.execute(move |ctx| {
        ctx.bind_pipeline(&pipeline.pipeline)?;
        let mut push = Vec::with_capacity(20);
        push.extend_from_slice(&(view as u32).to_le_bytes());
        for v in [depth.near, depth.far, depth.show_near, depth.show_far] {
            push.extend_from_slice(&v.to_le_bytes());
        }
        ctx.push_constants(&pipeline.pipeline, &push)?;
        ctx.draw(3);
        Ok(())
    });
    out
}
