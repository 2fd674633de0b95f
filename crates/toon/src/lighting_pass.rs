//! The deferred lighting pass (full-screen raster or compute) and the main light's shadow
//! map pass, with the per-frame light buffers they read.

use crate::error::Result;
use crate::gpu_types::{LightData, LightingParams, MAX_LIGHTS};
use crate::lights::LightRig;
use crate::rig_variant::RigVariant;
use crate::shaders::{self, lighting_comp, lighting_frag as b};
use crate::shadow_cache::ShadowCache;
use std::hash::{Hash, Hasher};
use sumi_core::graph::{ClearValue, ImageHandle, LoadOp, PassKind, RenderGraph, TransientImage};
use sumi_core::pipeline::DepthState;
use sumi_core::vk;
use sumi_core::{BindingDecl, Buffer, BufferDesc, DescriptorKind, Device, GraphicsPipelineDesc};
use sumi_core::{Image, ImageDesc, LazyPipeline, MemoryLocation, Pipeline, Sampler, SamplerDesc};
use sumi_gbuffer::base_pass::{
    add_depth_pass, BasePipelines, DepthPass, GBufferTargets, DEPTH_FORMAT,
};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::deform::SceneGeometry;
use sumi_gbuffer::gpu_types::FrameUniforms;
use sumi_gbuffer::gpu_types::{STENCIL_FACE, STENCIL_HAIR, STENCIL_MTOON, STENCIL_TOON};
use sumi_gbuffer::upload::GpuScene;

/// Format of the lit HDR scene colour.
pub const HDR_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

/// Which implementation of the lighting pass runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LightingVariant {
    /// Four full-screen triangles, one per shading-model class, each a pipeline specialised
    /// for its class and admitted by the stencil, background rejected by the depth test (the
    /// fastest deferred form on lavapipe; see docs/performance.md).
    Fullscreen,
    /// One full-screen triangle over every pixel, branching on the shading model.
    FullscreenUnified,
    /// A compute dispatch writing a storage image, branching on the shading model.
    Compute,
    /// The default: when no pass and no readback of the frame reads the G-buffer, no base
    /// pass and no lighting pass run; the opaque surfaces are lit as they are drawn, after
    /// the depth prepass (`add_forward_opaque_pass`, the lighting pass's shading functions),
    /// each pixel once. Otherwise the frame is deferred as with
    /// [`LightingVariant::Fullscreen`] (which [`ToonLighting::add_lighting_pass`] draws
    /// for it). The images agree within the G-buffer's 8-bit quantisation
    /// (`tests/forward_opaque.rs`).
    #[default]
    Forward,
}

/// Stencil compare mask and reference of each model class (body, face, hair, non-toon,
/// MToon).
const CLASS_STENCIL: [(u32, u32); 5] = [
    (
        STENCIL_FACE | STENCIL_HAIR | STENCIL_TOON | STENCIL_MTOON,
        STENCIL_TOON,
    ),
    (STENCIL_FACE, STENCIL_FACE),
    (STENCIL_HAIR, STENCIL_HAIR),
    (STENCIL_TOON, 0),
    (STENCIL_MTOON, STENCIL_MTOON),
];

/// The G-buffer targets the lighting pass samples, with their bindings (the masks target is
/// for the post passes).
const GBUFFER_SAMPLED: [(usize, u32); 5] = [
    (0, b::U_COLOR),
    (1, b::U_NORMAL),
    (2, b::U_SURFACE),
    (3, b::U_TOON),
    (5, b::U_EMISSION),
];

const SAMPLED: [u32; 8] = [
    b::U_COLOR,
    b::U_NORMAL,
    b::U_SURFACE,
    b::U_TOON,
    b::U_EMISSION,
    b::U_DEPTH,
    b::U_RAMP,
    b::U_SHADOW,
];

fn decls(output: Option<u32>) -> Vec<BindingDecl> {
    let mut d: Vec<BindingDecl> = SAMPLED
        .iter()
        .map(|&i| BindingDecl::new(i, DescriptorKind::CombinedImageSampler))
        .collect();
    d.push(BindingDecl::new(b::FRAME, DescriptorKind::UniformBuffer));
    d.push(BindingDecl::new(b::PARAMS, DescriptorKind::UniformBuffer));
    d.push(BindingDecl::new(
        b::MATERIALS,
        DescriptorKind::StorageBuffer,
    ));
    d.push(BindingDecl::new(b::LIGHTS, DescriptorKind::UniformBuffer));
    if let Some(o) = output {
        d.push(BindingDecl::new(o, DescriptorKind::StorageImage));
    }
    d
}

/// The lighting pipelines, samplers, the per-frame light buffers and the shadow view.
pub struct ToonLighting {
    /// Per class: its variants in [`RigVariant::ALL`] order.
    classes: Vec<[LazyPipeline; 4]>,
    unified: LazyPipeline,
    compute: LazyPipeline,
    pub(crate) nearest: Sampler,
    pub(crate) no_shadow: Image,
    pub(crate) lights: Buffer,
    pub(crate) params: Buffer,
    shadow_frame: Buffer,
    rig: LightRig,
    device: Device,
    /// The shadow map kept across frames (while the rig casts one).
    shadow_cache: Option<ShadowCache>,
    /// A hash of the shadow view and resolution the last `set_lights` wrote.
    light_key: u64,
}

fn host_buffer(
    device: &Device,
    name: &str,
    size: usize,
    usage: vk::BufferUsageFlags,
) -> Result<Buffer> {
    Ok(Buffer::new(
        device,
        name,
        BufferDesc {
            size: size as u64,
            usage,
            location: MemoryLocation::CpuToGpu,
        },
    )?)
}

/// The full-screen lighting pipeline of class `class` (`CLASS_STENCIL[class]`: its stencil
/// test admits only that class's pixels; the shader is specialised to it), with or without
/// the shadow lookup and the loop over the other lights (`rig`).
fn class_pipeline(
    device: &Device,
    name: &str,
    class: usize,
    rig: RigVariant,
) -> sumi_core::Result<Pipeline> {
    let frag_decls = decls(None);
    let mut desc =
        GraphicsPipelineDesc::new(name, &shaders::LIGHTING_VERT, Some(&shaders::LIGHTING_FRAG));
    desc.bindings = &frag_decls;
    desc.color_formats = &[HDR_FORMAT];
    desc.blend = &[false];
    desc.depth_format = Some(DEPTH_FORMAT);
    desc.depth = Some(DepthState {
        test: true,
        write: false,
        compare: vk::CompareOp::GREATER,
    });
    desc.stencil = Some(vk::StencilOpState {
        fail_op: vk::StencilOp::KEEP,
        pass_op: vk::StencilOp::KEEP,
        depth_fail_op: vk::StencilOp::KEEP,
        compare_op: vk::CompareOp::EQUAL,
        compare_mask: CLASS_STENCIL[class].0,
        write_mask: 0,
        reference: 0,
    });
    let [shadow, extra] = rig.constants();
    let spec = [(0, class as u32 + 1), shadow, extra];
    desc.specialization = &spec;
    Pipeline::graphics(device, &desc)
}

impl ToonLighting {
    /// Creates the pipelines and buffers (once).
    pub fn new(device: &Device) -> Result<ToonLighting> {
        // Created on first use: most scenes bind a few of the five classes, and the unified
        // and compute forms only when asked for.
        let unified = LazyPipeline::new("toon lighting (unified)", |device| {
            let frag_decls = decls(None);
            let mut desc = GraphicsPipelineDesc::new(
                "toon lighting (unified)",
                &sumi_core::shaders::FULLSCREEN_VERT,
                Some(&shaders::LIGHTING_FRAG),
            );
            desc.bindings = &frag_decls;
            desc.color_formats = &[HDR_FORMAT];
            desc.blend = &[false];
            Pipeline::graphics(device, &desc)
        });
        let classes = (0..CLASS_STENCIL.len())
            .map(|i| {
                let class = ["body", "face", "hair", "non-toon", "MToon"][i];
                RigVariant::ALL.map(|rig| {
                    let name = format!(
                        "toon lighting ({class}{}{})",
                        if rig.shadowed { ", shadowed" } else { "" },
                        if rig.extra_lights {
                            ", more lights"
                        } else {
                            ""
                        }
                    );
                    LazyPipeline::new(name.clone(), move |device| {
                        class_pipeline(device, &name, i, rig)
                    })
                })
            })
            .collect();
        let compute = LazyPipeline::new("toon lighting (compute)", |device| {
            Pipeline::compute(
                device,
                "toon lighting (compute)",
                &shaders::LIGHTING_COMP,
                &decls(Some(lighting_comp::O_COLOR)),
                &[],
            )
        });
        let white = ImageDesc::new(vk::Format::R32_SFLOAT, 1, 1, vk::ImageUsageFlags::SAMPLED);
        let uniform = vk::BufferUsageFlags::UNIFORM_BUFFER;
        let mut lighting = ToonLighting {
            classes,
            unified,
            compute,
            nearest: Sampler::new(device, "lighting nearest", SamplerDesc::NEAREST_CLAMP)?,
            no_shadow: Image::with_data(device, "no shadow map", white, &1.0f32.to_le_bytes())?,
            lights: host_buffer(
                device,
                "lights",
                MAX_LIGHTS * std::mem::size_of::<LightData>(),
                uniform,
            )?,
            params: host_buffer(
                device,
                "lighting params",
                std::mem::size_of::<LightingParams>(),
                uniform,
            )?,
            shadow_frame: host_buffer(
                device,
                "shadow view",
                std::mem::size_of::<FrameUniforms>(),
                uniform,
            )?,
            rig: LightRig::default(),
            device: device.clone(),
            shadow_cache: None,
            light_key: 0,
        };
        lighting.set_lights(&LightRig::default(), &sumi_gbuffer::scene::Aabb::EMPTY)?;
        Ok(lighting)
    }

    /// Writes the lights of the next frame: lights that cannot reach `bounds` (the scene's)
    /// are culled ([`LightRig::culled`]) and the shadow map is fitted to `bounds`. Call
    /// between frames.
    pub fn set_lights(&mut self, rig: &LightRig, bounds: &sumi_gbuffer::scene::Aabb) -> Result<()> {
        let rig = &rig.culled(bounds);
        let data = rig.light_data();
        let params = rig.params(bounds);
        if !data.is_empty() {
            self.lights.write(0, LightData::slice_as_bytes(&data))?;
        }
        self.params.write(0, params.as_bytes())?;
        let view_proj = glam::Mat4::from_cols_array_2d(&params.shadow_view_proj);
        let resolution = rig.shadows.map_or(1, |s| s.resolution);
        let shadow_view = FrameUniforms {
            view_proj: params.shadow_view_proj,
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            viewport: [
                resolution as f32,
                resolution as f32,
                1.0 / resolution as f32,
                1.0 / resolution as f32,
            ],
            ..View::default().uniforms()
        };
        self.shadow_frame.write(0, shadow_view.as_bytes())?;
        let mut key = std::hash::DefaultHasher::new();
        (shadow_view.as_bytes(), resolution).hash(&mut key);
        self.light_key = key.finish();
        if !rig.casts_shadow_map() {
            self.shadow_cache = None;
        } else if self
            .shadow_cache
            .as_ref()
            .is_none_or(|c| c.resolution() != resolution)
        {
            self.shadow_cache = Some(ShadowCache::new(&self.device, resolution)?);
        }
        self.rig = rig.clone();
        Ok(())
    }

    /// The rig last written with [`ToonLighting::set_lights`].
    pub fn rig(&self) -> &LightRig {
        &self.rig
    }

    /// Adds the main light's shadow map when the rig casts one, drawing `geometry` (the
    /// frame's posed vertices, or `SceneGeometry::REST`); returns its depth. The map is kept
    /// across frames and redrawn only when the light's view or the pose changed
    /// (`crate::shadow_cache`).
    pub fn add_shadow_pass<'a>(
        &'a self,
        graph: &mut RenderGraph<'a>,
        scene: &'a GpuScene,
        pipelines: &'a BasePipelines,
        geometry: &SceneGeometry,
    ) -> Option<ImageHandle> {
        if !self.rig.casts_shadow_map() {
            return None;
        }
        let resolution = self.rig.shadows.map_or(2048, |s| s.resolution);
        let pass = DepthPass {
            name: "shadow map",
            geometry,
            frame_uniforms: self.shadow_frame.raw,
            width: resolution,
            height: resolution,
        };
        Some(match &self.shadow_cache {
            Some(cache) if cache.resolution() == resolution => {
                cache.add(graph, scene, pipelines, pass, self.light_key)
            }
            _ => add_depth_pass(graph, scene, pipelines, pass, |_| true),
        })
    }

    /// Forgets the kept shadow map's content, so the next frame draws it (after a frame
    /// that failed).
    pub fn invalidate_shadow_cache(&self) {
        if let Some(cache) = &self.shadow_cache {
            cache.invalidate();
        }
    }

    /// Adds the lighting pass: `gbuffer` lit by the rig into a new HDR image (alpha 0 on
    /// background), reading `shadow_map` when given.
    pub fn add_lighting_pass<'a>(
        &'a self,
        graph: &mut RenderGraph<'a>,
        scene: &'a GpuScene,
        gbuffer: &GBufferTargets,
        shadow_map: Option<&ImageHandle>,
        variant: LightingVariant,
    ) -> ImageHandle {
        let mut out = graph.create_image(
            "scene colour (HDR)",
            TransientImage {
                format: HDR_FORMAT,
                width: gbuffer.width,
                height: gbuffer.height,
            },
        );
        let kind = match variant {
            LightingVariant::Compute => PassKind::Compute,
            _ => PassKind::Raster,
        };
        let mut pass = graph.add_pass("toon lighting", kind);
        let nearest = self.nearest.raw;
        let rig = RigVariant::of(&self.rig, shadow_map.is_some());
        for (target, binding) in GBUFFER_SAMPLED {
            pass.bind_sampled_with(binding, &gbuffer.targets[target], nearest);
        }
        pass.bind_sampled_with(b::U_DEPTH, &gbuffer.depth, nearest);
        pass.bind_static_image(b::U_RAMP, scene.ramp_image.view, Some(nearest));
        match shadow_map {
            Some(map) => pass.bind_sampled_with(b::U_SHADOW, map, nearest),
            None => pass.bind_static_image(b::U_SHADOW, self.no_shadow.view, Some(nearest)),
        };
        let whole = vk::WHOLE_SIZE;
        pass.bind_static_buffer(
            b::FRAME,
            DescriptorKind::UniformBuffer,
            scene.frame.raw,
            0,
            whole,
        )
        .bind_static_buffer(
            b::PARAMS,
            DescriptorKind::UniformBuffer,
            self.params.raw,
            0,
            whole,
        )
        .bind_static_buffer(
            b::MATERIALS,
            DescriptorKind::StorageBuffer,
            scene.materials.raw,
            0,
            whole,
        )
        .bind_static_buffer(
            b::LIGHTS,
            DescriptorKind::UniformBuffer,
            self.lights.raw,
            0,
            whole,
        );
        let (width, height) = (gbuffer.width, gbuffer.height);
        match variant {
            LightingVariant::Fullscreen | LightingVariant::Forward => {
                pass.color(&mut out, LoadOp::Clear(ClearValue::Color([0.0; 4])));
                pass.depth_read_only(&gbuffer.depth);
                // A class's pixels are those of the opaque draws that write its stencil, so
                // each class is drawn over the screen rectangle of those draws' posed bounds
                // alone (llvmpipe runs the shader on every block of the rectangle, the
                // stencil test rejecting pixels inside it); the rest of the image keeps the
                // clear, and a class no draw writes is not drawn.
                let rects: Vec<_> = CLASS_STENCIL
                    .iter()
                    .map(|&(mask, reference)| {
                        let bounds =
                            scene.bounds_of(|d| d.opaque() && d.stencil & mask == reference);
                        scene.view.screen_rect(&bounds, 2.0)
                    })
                    .collect();
                pass.execute(move |ctx| {
                    let classes = self.classes.iter().zip(&CLASS_STENCIL).zip(&rects);
                    for ((pipelines, &(_, reference)), rect) in classes {
                        let Some((x, y, w, h)) = *rect else {
                            continue;
                        };
                        ctx.set_scissor(x, y, w, h);
                        let pipeline = &pipelines[rig.index()];
                        ctx.bind_pipeline(pipeline.get(ctx.device)?)?;
                        ctx.set_stencil_reference(reference);
                        ctx.draw(3);
                    }
                    Ok(())
                });
            }
            LightingVariant::FullscreenUnified => {
                pass.color(&mut out, LoadOp::DontCare);
                pass.execute(move |ctx| {
                    ctx.bind_pipeline(self.unified.get(ctx.device)?)?;
                    ctx.draw(3);
                    Ok(())
                });
            }
            LightingVariant::Compute => {
                pass.bind_storage_write(lighting_comp::O_COLOR, &mut out);
                pass.execute(move |ctx| {
                    ctx.bind_pipeline(self.compute.get(ctx.device)?)?;
                    ctx.dispatch_2d(width, height, [16, 8]);
                    Ok(())
                });
            }
        }
        out
    }
}
