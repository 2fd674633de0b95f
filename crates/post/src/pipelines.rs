//! The post pipelines, created once per device.

use crate::gpu_types::{TONEMAP_ACES_FITTED, TONEMAP_AGX, TONEMAP_NONE};
use crate::shaders::{self, display_frag as d, edges_frag as e, hair_shadow_frag as h};
use crate::shaders::{line_tiles_frag as t, lines_frag as l, tile_quads_vert as q};
use sumi_core::vk;
use sumi_core::{BindingDecl, DescriptorKind, Device, GraphicsPipelineDesc, Image, ImageDesc};
use sumi_core::{LazyPipeline, Pipeline, Result, Sampler, SamplerDesc, ShaderSource};
use sumi_gbuffer::base_pass::DEPTH_FORMAT;
use sumi_gbuffer::gpu_types::{STENCIL_HAIR, STENCIL_TOON};

/// Format of the edge pass's image: per pixel its segment word (its material and the kinds
/// of the segments it owns on its four sides) and its width word (the widths of its three
/// kinds of line), see `glsl/post/edges.frag`. One image, so the line pass fetches one texel
/// per window pixel.
pub const EDGE_FORMAT: vk::Format = vk::Format::R32G32_UINT;
/// Format of the line-tile image (one texel per `TILE_SIZE` x `TILE_SIZE` tile, 1 = lines).
pub const TILE_FORMAT: vk::Format = vk::Format::R8_UNORM;
/// Format of the HDR images the post passes write (the lighting pass's format).
pub const HDR_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// Format of the display image: sRGB-encoded values in UNORM channels (write the bytes to
/// a PNG as they are).
pub const DISPLAY_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

fn decls(sampled: &[u32], buffers: &[(u32, DescriptorKind)]) -> Vec<BindingDecl> {
    sampled
        .iter()
        .map(|&b| BindingDecl::new(b, DescriptorKind::CombinedImageSampler))
        .chain(buffers.iter().map(|&(b, kind)| BindingDecl::new(b, kind)))
        .collect()
}

/// How a pipeline is built.
struct Spec<'a> {
    name: &'a str,
    vertex: Option<&'a ShaderSource>,
    fragment: &'a ShaderSource,
    decls: &'a [BindingDecl],
    formats: &'a [vk::Format],
    blend: bool,
    /// Multiply blending instead of alpha blending (when `blend`).
    multiply: bool,
    /// Stencil compare mask against the scene depth-stencil (read-only), if tested.
    stencil_mask: Option<u32>,
    specialization: &'a [(u32, u32)],
}

/// A full-screen-triangle pipeline (or `vertex`'s geometry) with one colour target per
/// format.
fn graphics(device: &Device, spec: &Spec<'_>) -> Result<Pipeline> {
    let vertex = spec.vertex.unwrap_or(&sumi_core::shaders::FULLSCREEN_VERT);
    let mut desc = GraphicsPipelineDesc::new(spec.name, vertex, Some(spec.fragment));
    let blends = vec![spec.blend; spec.formats.len()];
    desc.bindings = spec.decls;
    desc.color_formats = spec.formats;
    desc.blend = &blends;
    if spec.multiply {
        desc.blend_mode = sumi_core::BlendMode::Multiply;
    }
    desc.specialization = spec.specialization;
    if let Some(mask) = spec.stencil_mask {
        // Only pixels whose stencil matches run the shader; the rest are rejected first.
        desc.depth_format = Some(DEPTH_FORMAT);
        desc.stencil = Some(vk::StencilOpState {
            fail_op: vk::StencilOp::KEEP,
            pass_op: vk::StencilOp::KEEP,
            depth_fail_op: vk::StencilOp::KEEP,
            compare_op: vk::CompareOp::EQUAL,
            compare_mask: mask,
            write_mask: 0,
            reference: 0,
        });
    }
    Pipeline::graphics(device, &desc)
}

/// The largest line search reach with its own line-pass variant (see
/// [`PostPipelines`]'s `lines`); wider reaches use the general one.
pub(crate) const UNROLLED_REACH: u32 = 3;

/// Stencil test of the hair-shadow pass: (compare mask, reference). Only toon pixels that
/// are not hair run it; it multiplies the HDR image in place.
pub(crate) const HAIR_SHADOW_STENCIL: (u32, u32) = (STENCIL_TOON | STENCIL_HAIR, STENCIL_TOON);

/// The post pipelines (edge detection, line tiles, lines, hair shadow, display transform),
/// the sampler they read with and a 1x1 stand-in for a custom depth the edge pass does not
/// need.
pub struct PostPipelines {
    /// Edge pass variants: lines only, lines and eyebrows, eyebrows only.
    pub(crate) edges: [LazyPipeline; 3],
    pub(crate) tiles: Pipeline,
    /// Line pass variants: index 0 reads the search reach from the push constants, index
    /// 1..=[`UNROLLED_REACH`] has that reach built in (loops unrolled, about 40 % faster).
    pub(crate) lines: [LazyPipeline; UNROLLED_REACH as usize + 1],
    /// The hair-shadow pass (multiply blend, stencil [`HAIR_SHADOW_STENCIL`]).
    pub(crate) hair_shadow: Pipeline,
    /// Display pass variants, indexed by `TONEMAP_*`.
    pub(crate) display: [Pipeline; 3],
    pub(crate) nearest: Sampler,
    /// 1x1 depth of 1.0 (nothing there).
    pub(crate) no_depth: Image,
}

impl PostPipelines {
    /// Creates the pipelines (once per device).
    pub fn new(device: &Device) -> Result<PostPipelines> {
        let ub = DescriptorKind::UniformBuffer;
        let sb = DescriptorKind::StorageBuffer;
        let edge_decls = decls(
            &[
                e::U_DEPTH,
                e::U_NORMAL,
                e::U_SURFACE,
                e::U_MASKS,
                e::U_CUSTOM_DEPTH,
            ],
            &[(e::FRAME, ub), (e::MATERIALS, sb)],
        );
        // The edge and line variants are made on first use: a frame binds one or two
        // of the three edge variants and one of the four line variants.
        let edge = |name: &'static str, lines: bool, eyebrow: bool| {
            let decls = edge_decls.clone();
            LazyPipeline::new(name, move |device| {
                graphics(
                    device,
                    &Spec {
                        name,
                        vertex: None,
                        fragment: &shaders::EDGES_FRAG,
                        decls: &decls,
                        formats: &[EDGE_FORMAT],
                        blend: false,
                        multiply: false,
                        stencil_mask: Some(STENCIL_TOON),
                        specialization: &[(0, u32::from(lines)), (1, u32::from(eyebrow))],
                    },
                )
            })
        };
        let edges = [
            edge("post edges (lines)", true, false),
            edge("post edges (lines, eyebrows)", true, true),
            edge("post edges (eyebrows)", false, true),
        ];
        let tiles = graphics(
            device,
            &Spec {
                name: "post line tiles",
                vertex: None,
                fragment: &shaders::LINE_TILES_FRAG,
                decls: &decls(&[t::U_SEGMENTS], &[]),
                formats: &[TILE_FORMAT],
                blend: false,
                multiply: false,
                stencil_mask: None,
                specialization: &[],
            },
        )?;
        let line_decls = decls(&[q::U_TILES, l::U_SEGMENTS], &[(l::MATERIALS, sb)]);
        let line_variant = |name: &'static str, fragment: &'static ShaderSource| {
            let decls = line_decls.clone();
            LazyPipeline::new(name, move |device| {
                graphics(
                    device,
                    &Spec {
                        name,
                        vertex: Some(&shaders::TILE_QUADS_VERT),
                        fragment,
                        decls: &decls,
                        formats: &[HDR_FORMAT],
                        blend: true,
                        multiply: false,
                        stencil_mask: None,
                        specialization: &[],
                    },
                )
            })
        };
        let lines = [
            line_variant("post lines", &shaders::LINES_FRAG),
            line_variant("post lines (reach 1)", &shaders::LINES_REACH1_FRAG),
            line_variant("post lines (reach 2)", &shaders::LINES_REACH2_FRAG),
            line_variant("post lines (reach 3)", &shaders::LINES_REACH3_FRAG),
        ];
        let hair_decls = decls(
            &[h::U_DEPTH, h::U_NORMAL, h::U_MASKS, h::U_HAIR_DEPTH],
            &[(h::FRAME, ub)],
        );
        let hair_shadow = graphics(
            device,
            &Spec {
                name: "hair shadow",
                vertex: None,
                fragment: &shaders::HAIR_SHADOW_FRAG,
                decls: &hair_decls,
                formats: &[HDR_FORMAT],
                blend: true,
                multiply: true,
                stencil_mask: Some(HAIR_SHADOW_STENCIL.0),
                specialization: &[],
            },
        )?;
        let display_decls = decls(&[d::U_INPUT], &[]);
        let display_variant = |name: &str, curve: u32| {
            graphics(
                device,
                &Spec {
                    name,
                    vertex: None,
                    fragment: &shaders::DISPLAY_FRAG,
                    decls: &display_decls,
                    formats: &[DISPLAY_FORMAT],
                    blend: false,
                    multiply: false,
                    stencil_mask: None,
                    specialization: &[(0, curve)],
                },
            )
        };
        let display = [
            display_variant("output transform (no curve)", TONEMAP_NONE)?,
            display_variant("output transform (ACES fitted)", TONEMAP_ACES_FITTED)?,
            display_variant("output transform (AgX)", TONEMAP_AGX)?,
        ];
        let no_depth = Image::with_data(
            device,
            "post: no depth",
            ImageDesc::new(vk::Format::R32_SFLOAT, 1, 1, vk::ImageUsageFlags::SAMPLED),
            &1.0f32.to_le_bytes(),
        )?;
        Ok(PostPipelines {
            edges,
            tiles,
            lines,
            hair_shadow,
            display,
            nearest: Sampler::new(device, "post nearest", SamplerDesc::NEAREST_CLAMP)?,
            no_depth,
        })
    }
}
