//! The forward pipelines: one per variant the scene's transparent and hull-outlined draws
//! need (surface or outline x blended x depth write x cull state), created once.

use crate::error::Result;
use crate::lighting_pass::HDR_FORMAT;
use crate::rig_variant::RigVariant;
use crate::shaders::{self, forward_frag as f};
use std::collections::btree_map::{BTreeMap, Entry};
use sumi_core::pipeline::DepthState;
use sumi_core::vk;
use sumi_core::{
    BindingDecl, BlendMode, DescriptorKind, Device, GraphicsPipelineDesc, LazyPipeline, Pipeline,
};
use sumi_gbuffer::base_pass::{
    material_specialization, raster_state, scene_depth_format, vertex_input,
};
use sumi_gbuffer::upload::{Draw, GpuScene, PipelineKey};

const _: () = assert!(matches!(
    sumi_gbuffer::layout::TARGETS[NORMAL_TARGET].name.as_bytes(),
    b"normal"
));

/// Which forward pipeline a draw needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct ForwardKey {
    /// The draw's base variant (alpha test, double-sided, mirrored).
    pub base: PipelineKey,
    /// The hull outline rather than the surface.
    pub outline: bool,
    /// Premultiplied blending (BLEND materials); opaque outlines replace the colour.
    pub blend: bool,
    /// Writes depth.
    pub z_write: bool,
}

impl ForwardKey {
    /// The key of `draw`'s surface (a transparent draw) or of its outline.
    pub fn of(draw: &Draw, outline: bool) -> ForwardKey {
        let transparent = draw.transparent;
        ForwardKey {
            base: draw.key,
            outline,
            blend: transparent.is_some(),
            z_write: transparent.is_none_or(|t| t.z_write),
        }
    }
}

/// Texture-slot bindings of the forward fragment shader, in slot order.
pub(super) const SLOT_BINDINGS: [u32; 10] = [
    f::T_BASE_COLOR,
    f::T_METALLIC_ROUGHNESS,
    f::T_NORMAL,
    f::T_OCCLUSION,
    f::T_SHADOW_MASK,
    f::T_TOON_AO,
    f::T_FACE_SDF,
    f::T_HIGHLIGHT_MASK,
    f::T_LINES_MASK,
    f::T_EMISSIVE,
];

fn decls() -> Vec<BindingDecl> {
    let mut d = vec![
        BindingDecl::new(f::FRAME, DescriptorKind::UniformBuffer),
        BindingDecl::new(
            shaders::outline_vert::INSTANCES,
            DescriptorKind::StorageBuffer,
        ),
        BindingDecl::new(f::MATERIALS, DescriptorKind::StorageBuffer),
        BindingDecl::new(f::U_RAMP, DescriptorKind::CombinedImageSampler),
        BindingDecl::new(f::U_SHADOW, DescriptorKind::CombinedImageSampler),
        BindingDecl::new(f::PARAMS, DescriptorKind::UniformBuffer),
        BindingDecl::new(f::LIGHTS, DescriptorKind::UniformBuffer),
    ];
    d.extend(
        SLOT_BINDINGS
            .iter()
            .map(|&b| BindingDecl::new(b, DescriptorKind::CombinedImageSampler)),
    );
    d
}

/// How a forward pipeline is specialised besides its key: to the rig (the shadow lookup,
/// the other lights), for a frame lit forward (its scene depth without stencil) or
/// deferred, and whether it also writes the G-buffer's normal target (an opaque surface of
/// a frame lit forward that reads back the normal AOV).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct FrameKind {
    rig: RigVariant,
    forward: bool,
    normal_target: bool,
}

/// The variant of the transparent surfaces and hull outlines, made at setup for any rig:
/// with the shadow lookup and the other lights (the frame's parameters switch them off).
const EVERY_LIGHT: RigVariant = RigVariant::ALL[3];

/// Index of the G-buffer's normal target (octahedral normal, shading model, flags) in
/// `sumi_gbuffer::layout::TARGETS`, which `forward_normal.frag` writes at location 1.
pub const NORMAL_TARGET: usize = 1;

/// Format of the G-buffer's normal target.
fn normal_target_format() -> vk::Format {
    sumi_gbuffer::target_format(NORMAL_TARGET)
}

fn pipeline(device: &Device, key: ForwardKey, frame: FrameKind) -> sumi_core::Result<Pipeline> {
    let (bindings, attributes) = vertex_input();
    let decls = decls();
    let (cull, front) = raster_state(key.base);
    // The outline draws the hull's back faces, whatever the material's sidedness.
    let cull = if key.outline {
        vk::CullModeFlags::FRONT
    } else {
        cull
    };
    let name = format!(
        "forward {}{}{}{}",
        if key.outline { "outline" } else { "surface" },
        if key.blend { " blended" } else { "" },
        if key.z_write { " z-write" } else { "" },
        if key.base.double_sided && !key.outline {
            " double-sided"
        } else {
            ""
        },
    );
    let vertex = if key.outline {
        &shaders::OUTLINE_VERT
    } else {
        &sumi_gbuffer::shaders::BASE_VERT
    };
    let fragment = if frame.normal_target {
        &shaders::FORWARD_NORMAL_FRAG
    } else {
        &shaders::FORWARD_FRAG
    };
    let mut desc = GraphicsPipelineDesc::new(&name, vertex, Some(fragment));
    desc.bindings = &decls;
    desc.vertex_bindings = &bindings;
    desc.vertex_attributes = &attributes;
    let formats = [HDR_FORMAT, normal_target_format()];
    desc.color_formats = if frame.normal_target {
        &formats
    } else {
        &formats[..1]
    };
    desc.blend = match (key.blend, frame.normal_target) {
        (true, _) => &[true],
        (false, false) => &[false],
        (false, true) => &[false, false],
    };
    desc.blend_mode = BlendMode::Premultiplied;
    desc.depth_format = Some(scene_depth_format(frame.forward));
    desc.depth = Some(DepthState {
        test: true,
        write: key.z_write,
        compare: vk::CompareOp::LESS_OR_EQUAL,
    });
    desc.cull_mode = cull;
    desc.front_face = front;
    let alpha_test = key.base.alpha_test && !key.blend;
    let [shadow, extra] = frame.rig.constants();
    let spec = material_specialization(
        key.base,
        &[
            (0, u32::from(alpha_test)),
            (1, u32::from(key.outline)),
            shadow,
            extra,
        ],
    );
    desc.specialization = &spec;
    Pipeline::graphics(device, &desc)
}

/// The forward pipelines a scene's draws use.
pub struct ForwardPipelines {
    /// Transparent surfaces and hull outlines in a deferred frame (made at setup).
    pipelines: BTreeMap<ForwardKey, Pipeline>,
    /// The same in a frame lit forward, made the first time a frame draws them.
    in_forward_frame: BTreeMap<ForwardKey, LazyPipeline>,
    /// The surfaces of the opaque draws, lit as they are drawn (the forward lighting
    /// variant), made the first time a frame draws them: indexed by whether they also write
    /// the normal target, then by their [`RigVariant`].
    opaque: BTreeMap<ForwardKey, [[LazyPipeline; 4]; 2]>,
}

impl ForwardKey {
    /// The key of an opaque draw's surface in the forward opaque pass: not blended, depth
    /// tested against the prepass's depth and not written.
    pub fn opaque(draw: &Draw) -> ForwardKey {
        ForwardKey {
            base: draw.key,
            outline: false,
            blend: false,
            z_write: false,
        }
    }
}

impl ForwardPipelines {
    /// Creates the variants of `scene`'s transparent draws and hull outlines (none for a
    /// scene with neither).
    pub fn new(device: &Device, scene: &GpuScene) -> Result<ForwardPipelines> {
        let mut pipelines = BTreeMap::new();
        for d in &scene.draws {
            let keys = [
                d.transparent.map(|_| ForwardKey::of(d, false)),
                d.hull.then(|| ForwardKey::of(d, true)),
            ];
            for key in keys.into_iter().flatten() {
                if let Entry::Vacant(slot) = pipelines.entry(key) {
                    let deferred = FrameKind {
                        rig: EVERY_LIGHT,
                        forward: false,
                        normal_target: false,
                    };
                    slot.insert(pipeline(device, key, deferred)?);
                }
            }
        }
        let in_forward_frame = pipelines
            .keys()
            .map(|&key| {
                let forward = FrameKind {
                    rig: EVERY_LIGHT,
                    forward: true,
                    normal_target: false,
                };
                let lazy = LazyPipeline::new("forward (forward frame)", move |device| {
                    pipeline(device, key, forward)
                });
                (key, lazy)
            })
            .collect();
        let opaque = scene
            .draws
            .iter()
            .filter(|d| d.opaque())
            .map(|d| {
                let key = ForwardKey::opaque(d);
                let lazies = [false, true].map(|normal_target| {
                    RigVariant::ALL.map(|rig| {
                        let frame = FrameKind {
                            rig,
                            forward: true,
                            normal_target,
                        };
                        LazyPipeline::new("forward opaque surface", move |device| {
                            pipeline(device, key, frame)
                        })
                    })
                });
                (key, lazies)
            })
            .collect();
        Ok(ForwardPipelines {
            pipelines,
            in_forward_frame,
            opaque,
        })
    }

    /// The pipeline of `key` (a transparent surface or a hull outline) in a frame lit
    /// forward (`forward`, made now if it was not yet) or deferred.
    pub fn get(
        &self,
        device: &Device,
        key: ForwardKey,
        forward: bool,
    ) -> sumi_core::Result<Option<&Pipeline>> {
        if !forward {
            return Ok(self.pipelines.get(&key));
        }
        match self.in_forward_frame.get(&key) {
            Some(lazy) => lazy.get(device).map(Some),
            None => Ok(None),
        }
    }

    /// The forward opaque pipeline of `draw` (an opaque draw) for a frame of `rig` with or
    /// without a shadow map, writing the normal target too when `normal_target`, made now if
    /// it was not yet.
    pub fn opaque(
        &self,
        device: &Device,
        draw: &Draw,
        rig: RigVariant,
        normal_target: bool,
    ) -> sumi_core::Result<Option<&Pipeline>> {
        match self.opaque.get(&ForwardKey::opaque(draw)) {
            Some(lazies) => lazies[usize::from(normal_target)][rig.index()]
                .get(device)
                .map(Some),
            None => Ok(None),
        }
    }

    /// Number of pipelines created.
    pub fn count(&self) -> usize {
        self.pipelines.len()
    }
}
