//! The base-pass pipelines: one per variant (alpha test x double-sided x mirrored) that
//! the scene's draws use, for the G-buffer pass and for the depth-only passes (eyebrow
//! custom depth, hair depth).

use crate::error::{GBufferError, Result};
use crate::gpu_types::TEXTURE_SLOTS;
use crate::layout::TARGETS;
use crate::pack::target_format;
use crate::scene::Vertex;
use crate::shaders::{self, base_frag, base_vert, depth_only_frag};
use crate::upload::{GpuScene, PipelineKey};
use std::collections::{BTreeMap, BTreeSet};
use std::mem::offset_of;
use sumi_core::pipeline::DepthState;
use sumi_core::vk;
use sumi_core::{BindingDecl, DescriptorKind, Device, GraphicsPipelineDesc, Pipeline};

/// Format of the scene depth-stencil target.
pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT_S8_UINT;
/// Format of the eyebrow custom depth and the hair depth.
pub const CUSTOM_DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
/// Format of the scene depth of a frame lit forward ([`GBufferWrites::DepthOnly`]): no
/// stencil, which only the deferred lighting classes and the post passes read. On a CPU
/// rasteriser a depth test without stencil touches half the bytes (lavapipe keeps
/// `D32_SFLOAT_S8_UINT` as 8 bytes a pixel). The depth-only pipelines of the custom depths
/// draw its prepass.
///
/// [`GBufferWrites::DepthOnly`]: super::GBufferWrites::DepthOnly
pub const FORWARD_DEPTH_FORMAT: vk::Format = CUSTOM_DEPTH_FORMAT;

/// The scene depth's format in a frame lit forward (`forward`) or deferred.
pub fn scene_depth_format(forward: bool) -> vk::Format {
    if forward {
        FORWARD_DEPTH_FORMAT
    } else {
        DEPTH_FORMAT
    }
}

/// Binding of each texture slot in the base fragment shader, in slot order.
pub const SLOT_BINDINGS: [u32; TEXTURE_SLOTS.len()] = [
    base_frag::T_BASE_COLOR,
    base_frag::T_METALLIC_ROUGHNESS,
    base_frag::T_NORMAL,
    base_frag::T_OCCLUSION,
    base_frag::T_SHADOW_MASK,
    base_frag::T_TOON_AO,
    base_frag::T_FACE_SDF,
    base_frag::T_HIGHLIGHT_MASK,
    base_frag::T_LINES_MASK,
    base_frag::T_EMISSIVE,
];

/// Bindings of the frame uniforms, instance table and material table (shared by the base
/// and depth-only shaders; `build.rs` reflection checks them at pipeline creation).
pub const TABLE_BINDINGS: [u32; 3] = [base_vert::FRAME, base_vert::INSTANCES, base_frag::MATERIALS];

const TABLES: [BindingDecl; 3] = [
    BindingDecl::new(TABLE_BINDINGS[0], DescriptorKind::UniformBuffer),
    BindingDecl::new(TABLE_BINDINGS[1], DescriptorKind::StorageBuffer),
    BindingDecl::new(TABLE_BINDINGS[2], DescriptorKind::StorageBuffer),
];

/// The vertex input of the scene's vertex buffer ([`Vertex`], one binding, six attributes),
/// shared by every pipeline that draws the scene.
pub fn vertex_input() -> (
    [vk::VertexInputBindingDescription; 1],
    [vk::VertexInputAttributeDescription; 6],
) {
    let attr =
        |location: u32, format: vk::Format, offset: usize| vk::VertexInputAttributeDescription {
            location,
            binding: 0,
            format,
            offset: offset as u32,
        };
    (
        [vk::VertexInputBindingDescription {
            binding: 0,
            stride: std::mem::size_of::<Vertex>() as u32,
            input_rate: vk::VertexInputRate::VERTEX,
        }],
        [
            attr(
                0,
                vk::Format::R32G32B32_SFLOAT,
                offset_of!(Vertex, position),
            ),
            attr(1, vk::Format::R32G32B32_SFLOAT, offset_of!(Vertex, normal)),
            attr(
                2,
                vk::Format::R32G32B32A32_SFLOAT,
                offset_of!(Vertex, tangent),
            ),
            attr(3, vk::Format::R32G32_SFLOAT, offset_of!(Vertex, uv0)),
            attr(4, vk::Format::R32G32_SFLOAT, offset_of!(Vertex, uv1)),
            attr(
                5,
                vk::Format::R32G32B32A32_SFLOAT,
                offset_of!(Vertex, color),
            ),
        ],
    )
}

/// Vertex locations `depth_only.vert` reads: position, UV0, UV1, colour (for the alpha test).
const DEPTH_ONLY_LOCATIONS: [u32; 4] = [0, 3, 4, 5];

/// Cull mode (back faces, none when double-sided) and front face (clockwise under a
/// mirroring transform) of a draw variant.
pub fn raster_state(key: PipelineKey) -> (vk::CullModeFlags, vk::FrontFace) {
    let cull = if key.double_sided {
        vk::CullModeFlags::NONE
    } else {
        vk::CullModeFlags::BACK
    };
    let front = if key.mirrored {
        vk::FrontFace::CLOCKWISE
    } else {
        vk::FrontFace::COUNTER_CLOCKWISE
    };
    (cull, front)
}

fn variant_name(prefix: &str, key: PipelineKey) -> String {
    format!(
        "{prefix}{}{}{}",
        if key.alpha_test { " alpha-test" } else { "" },
        if key.double_sided {
            " double-sided"
        } else {
            ""
        },
        if key.mirrored { " mirrored" } else { "" }
    )
}

fn gbuffer_pipeline(device: &Device, key: PipelineKey) -> Result<Pipeline> {
    let (bindings, attributes) = vertex_input();
    let mut decls = TABLES.to_vec();
    decls.extend(
        SLOT_BINDINGS
            .iter()
            .map(|&b| BindingDecl::new(b, DescriptorKind::CombinedImageSampler)),
    );
    let formats: Vec<vk::Format> = (0..TARGETS.len()).map(target_format).collect();
    let blend = vec![false; formats.len()];
    let (cull, front) = raster_state(key);
    let name = variant_name("base pass", key);
    let stencil = vk::StencilOpState {
        fail_op: vk::StencilOp::KEEP,
        pass_op: vk::StencilOp::REPLACE,
        depth_fail_op: vk::StencilOp::KEEP,
        compare_op: vk::CompareOp::ALWAYS,
        compare_mask: 0xff,
        write_mask: 0xff,
        reference: 0,
    };
    let mut desc = GraphicsPipelineDesc::new(&name, &shaders::BASE_VERT, Some(&shaders::BASE_FRAG));
    desc.bindings = &decls;
    desc.vertex_bindings = &bindings;
    desc.vertex_attributes = &attributes;
    desc.color_formats = &formats;
    desc.blend = &blend;
    desc.depth_format = Some(DEPTH_FORMAT);
    // After a depth prepass only each pixel's visible fragment passes (equal depth) and
    // writes back the depth it found; without one (`prepass_pays`), the nearest so far does,
    // leaving the same depth, stencil and targets.
    desc.depth = Some(DepthState {
        test: true,
        write: true,
        compare: vk::CompareOp::LESS_OR_EQUAL,
    });
    desc.stencil = Some(stencil);
    desc.cull_mode = cull;
    desc.front_face = front;
    let spec = material_specialization(key, &[(0, u32::from(key.alpha_test))]);
    desc.specialization = &spec;
    Ok(Pipeline::graphics(device, &desc)?)
}

/// First constant id of the material feature row in shaders that include
/// `material_surface.glsl` (its `MATERIAL_IDS_*` constants).
pub const MATERIAL_FEATURES_CONSTANT_ID: u32 = 16;

/// `own` specialisation constants followed by `key`'s material feature row.
pub fn material_specialization(key: PipelineKey, own: &[(u32, u32)]) -> Vec<(u32, u32)> {
    let features = (MATERIAL_FEATURES_CONSTANT_ID..).zip(key.features);
    own.iter().copied().chain(features).collect()
}

fn depth_pipeline(device: &Device, key: PipelineKey, format: vk::Format) -> Result<Pipeline> {
    let (bindings, all_attributes) = vertex_input();
    let attributes: Vec<_> = all_attributes
        .into_iter()
        .filter(|a| DEPTH_ONLY_LOCATIONS.contains(&a.location))
        .collect();
    let mut decls = TABLES.to_vec();
    decls.push(BindingDecl::new(
        depth_only_frag::T_BASE_COLOR,
        DescriptorKind::CombinedImageSampler,
    ));
    let (cull, front) = raster_state(key);
    let name = variant_name("depth only", key);
    let mut desc = GraphicsPipelineDesc::new(
        &name,
        &shaders::DEPTH_ONLY_VERT,
        Some(&shaders::DEPTH_ONLY_FRAG),
    );
    desc.bindings = &decls;
    desc.vertex_bindings = &bindings;
    desc.vertex_attributes = &attributes;
    desc.depth_format = Some(format);
    desc.depth = Some(DepthState {
        test: true,
        write: true,
        compare: vk::CompareOp::LESS_OR_EQUAL,
    });
    desc.cull_mode = cull;
    desc.front_face = front;
    let spec = [(0, u32::from(key.alpha_test))];
    desc.specialization = &spec;
    Ok(Pipeline::graphics(device, &desc)?)
}

/// The pipelines a scene's draws need (created once, at scene setup).
pub struct BasePipelines {
    gbuffer: BTreeMap<PipelineKey, Pipeline>,
    depth: BTreeMap<PipelineKey, Pipeline>,
    prepass: BTreeMap<PipelineKey, Pipeline>,
    deform: Option<crate::deform::DeformPipeline>,
}

impl BasePipelines {
    /// Creates the variants `scene` uses: every G-buffer and depth-only variant of its draws
    /// (depth-only passes: eyebrow custom depth, hair depth, shadow maps).
    pub fn new(device: &Device, scene: &GpuScene) -> Result<BasePipelines> {
        let gbuffer_keys: BTreeSet<PipelineKey> = scene.draws.iter().map(|d| d.key).collect();
        let depth_keys: BTreeSet<PipelineKey> =
            scene.draws.iter().map(|d| d.key.depth_only()).collect();
        let prepass_keys: BTreeSet<PipelineKey> = scene
            .draws
            .iter()
            .filter(|d| d.opaque())
            .map(|d| d.key.depth_only())
            .collect();
        // The G-buffer variants are the costly ones (several ms each on lavapipe): made on
        // two threads while this one makes the depth-only variants.
        let keys: Vec<PipelineKey> = gbuffer_keys.into_iter().collect();
        let (first, second) = keys.split_at(keys.len() / 2);
        let make = |keys: &[PipelineKey]| -> Result<Vec<(PipelineKey, Pipeline)>> {
            keys.iter()
                .map(|&k| Ok((k, gbuffer_pipeline(device, k)?)))
                .collect()
        };
        let (gbuffer, (depth, prepass)) = std::thread::scope(|threads| {
            let helper = threads.spawn(|| make(second));
            let depth_only = |keys: &BTreeSet<PipelineKey>, format| -> Result<BTreeMap<_, _>> {
                keys.iter()
                    .map(|&k| Ok((k, depth_pipeline(device, k, format)?)))
                    .collect()
            };
            let depth = depth_only(&depth_keys, CUSTOM_DEPTH_FORMAT);
            let prepass = depth_only(&prepass_keys, DEPTH_FORMAT);
            let mut gbuffer: BTreeMap<PipelineKey, Pipeline> = make(first)?.into_iter().collect();
            let rest = helper.join().map_err(|_| {
                GBufferError::Invalid("the pipeline-creating thread panicked".into())
            })??;
            gbuffer.extend(rest);
            Ok::<_, GBufferError>((gbuffer, (depth?, prepass?)))
        })?;
        let deform = match scene.deform {
            Some(_) => Some(crate::deform::DeformPipeline::new(device)?),
            None => None,
        };
        Ok(BasePipelines {
            gbuffer,
            depth,
            prepass,
            deform,
        })
    }

    /// The deform pass's pipeline, when the scene deforms.
    pub fn deform(&self) -> Option<&crate::deform::DeformPipeline> {
        self.deform.as_ref()
    }

    /// The G-buffer pipeline of `key`.
    pub fn gbuffer(&self, key: PipelineKey) -> Option<&Pipeline> {
        self.gbuffer.get(&key)
    }

    /// The depth-only pipeline of `key`.
    pub fn depth(&self, key: PipelineKey) -> Option<&Pipeline> {
        self.depth.get(&key.depth_only())
    }

    /// The scene-depth prepass pipeline of `key` (opaque draws) in a frame lit forward
    /// (into [`FORWARD_DEPTH_FORMAT`]: the custom depths' pipeline) or deferred.
    pub fn prepass(&self, key: PipelineKey, forward: bool) -> Option<&Pipeline> {
        if forward {
            self.depth(key)
        } else {
            self.prepass.get(&key.depth_only())
        }
    }

    /// Number of pipelines created.
    pub fn count(&self) -> usize {
        self.gbuffer.len()
            + self.depth.len()
            + self.prepass.len()
            + usize::from(self.deform.is_some())
    }
}
