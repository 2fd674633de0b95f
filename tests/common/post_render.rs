//! Rendering a scene through the G-buffer, the toon lighting and the post passes, and
//! reading back what the post tests and twins need.
#![allow(dead_code)]

use glam::Vec4;
use sumi_core::graph::{GraphExecutor, ReadbackRegion, RenderGraph};
use sumi_core::{vk, Device};
use sumi_gbuffer::base_pass::{add_base_passes, BasePipelines};
use sumi_gbuffer::camera::DrawArea;
use sumi_gbuffer::camera::View;
use sumi_gbuffer::deform::SceneGeometry;
use sumi_gbuffer::gpu_types::{FrameUniforms, MaterialParams};
use sumi_gbuffer::scene::Scene;
use sumi_gbuffer::upload::GpuScene;
use sumi_gbuffer::GBuffer;
use sumi_post::twin::FrameInputs;
use sumi_post::{PostPipelines, PostSettings};
use sumi_toon::{LightRig, LightingVariant, ToonLighting};

/// How the post passes are added.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Chain {
    /// `add_post_passes`: hair shadow, edge pass, line tiles, one line pass, display.
    Fused,
    /// `add_separate_passes`: one pass per feature.
    Separate,
}

/// A post-processed frame and its inputs, read back.
pub struct PostFrame {
    pub width: u32,
    pub height: u32,
    pub frame: FrameUniforms,
    pub materials: Vec<MaterialParams>,
    pub gbuffer: Vec<GBuffer>,
    pub depth: Vec<f32>,
    pub custom_depth: Vec<f32>,
    pub hair_depth: Vec<f32>,
    pub stencil: Vec<u8>,
    /// The lit HDR image (input of the post passes).
    pub lit: Vec<Vec4>,
    /// The post-processed HDR image.
    pub post: Vec<Vec4>,
    /// The display image, when the output transform ran.
    pub display: Option<Vec<[u8; 4]>>,
    /// The same transform run over every pixel (`DrawArea::Whole`), when it ran.
    pub display_whole: Option<Vec<[u8; 4]>>,
    /// The edge pass's segment and width words per pixel (fused chain only).
    pub edges: Option<Vec<[u32; 2]>>,
    pub timings: Vec<(String, f64)>,
}

fn floats(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

fn halves(bytes: &[u8]) -> Vec<Vec4> {
    bytes
        .chunks_exact(8)
        .map(|p| {
            let f = |i: usize| half::f16::from_le_bytes([p[i], p[i + 1]]).to_f32();
            Vec4::new(f(0), f(2), f(4), f(6))
        })
        .collect()
}

/// Everything created once for a scene: upload, pipelines, lighting, executor.
pub struct PostRig<'d> {
    pub device: &'d Device,
    pub gpu: GpuScene,
    pub base: BasePipelines,
    pub lighting: ToonLighting,
    pub post: PostPipelines,
    pub executor: GraphExecutor,
    pub view: View,
}

impl<'d> PostRig<'d> {
    pub fn new(device: &'d Device, scene: &Scene, view: &View, rig: &LightRig) -> PostRig<'d> {
        let mut gpu = GpuScene::upload(device, scene).expect("upload");
        gpu.set_view(view).expect("view");
        let base = BasePipelines::new(device, &gpu).expect("base pipelines");
        let mut lighting = ToonLighting::new(device).expect("lighting");
        lighting.set_lights(rig, &scene.bounds).expect("lights");
        PostRig {
            device,
            gpu,
            base,
            lighting,
            post: PostPipelines::new(device).expect("post pipelines"),
            executor: GraphExecutor::new(device).expect("executor"),
            view: *view,
        }
    }

    /// Renders one frame with `settings`; reads back everything when `read` is true, only
    /// the timings otherwise.
    pub fn render(&mut self, settings: &PostSettings, chain: Chain, read: bool) -> PostFrame {
        let (w, h) = (self.view.width, self.view.height);
        let mut graph = RenderGraph::new();
        let shadow_map =
            self.lighting
                .add_shadow_pass(&mut graph, &self.gpu, &self.base, &SceneGeometry::REST);
        let gbuffer = add_base_passes(&mut graph, &self.gpu, &self.base, w, h);
        let lit = self.lighting.add_lighting_pass(
            &mut graph,
            &self.gpu,
            &gbuffer,
            shadow_map.as_ref(),
            LightingVariant::Fullscreen,
        );
        let depth_region = ReadbackRegion {
            aspect: vk::ImageAspectFlags::DEPTH,
            offset: [0, 0],
            extent: [w, h],
        };
        let reads = read.then(|| {
            (
                gbuffer
                    .targets
                    .iter()
                    .map(|t| graph.readback(t))
                    .collect::<Vec<_>>(),
                graph.readback_region(&gbuffer.depth, depth_region),
                graph.readback_region(
                    &gbuffer.depth,
                    ReadbackRegion {
                        aspect: vk::ImageAspectFlags::STENCIL,
                        ..depth_region
                    },
                ),
                graph.readback(&gbuffer.custom_depth),
                graph.readback(&gbuffer.hair_depth),
                graph.readback(&lit),
            )
        });
        let images = match chain {
            Chain::Fused => sumi_post::add_post_passes(
                &mut graph, &self.post, &gbuffer, &self.gpu, lit, settings,
            ),
            Chain::Separate => sumi_post::add_separate_passes(
                &mut graph, &self.post, &gbuffer, &self.gpu, lit, settings,
            ),
        };
        let post_id = graph.readback(&images.hdr);
        let display_id = images.display.as_ref().map(|d| graph.readback(d));
        let whole_id = images.display.as_ref().and_then(|_| {
            let whole = sumi_post::output::add_output_transform_pass(
                &mut graph,
                &self.post,
                &images.hdr,
                (w, h),
                DrawArea::Whole,
                &settings.output,
            )?;
            Some(graph.readback(&whole))
        });
        let edges_id = images
            .edges
            .as_ref()
            .filter(|_| read)
            .map(|e| graph.readback(&e.segments));
        let frame = self.executor.run(graph).expect("frame");
        let timings = frame
            .timings()
            .iter()
            .map(|t| (t.name.clone(), t.gpu_ms))
            .collect();
        let post = halves(frame.readback(post_id));
        let rgba8 = |id| {
            frame
                .readback(id)
                .chunks_exact(4)
                .map(|c| [c[0], c[1], c[2], c[3]])
                .collect()
        };
        let display = display_id.map(rgba8);
        let display_whole = whole_id.map(rgba8);
        // The edge image is defined inside edge_image_rect only (outside it the pooled
        // image keeps an earlier frame's texels, which no pass reads): 0 outside here.
        let defined = sumi_post::outline::edge_image_rect(&self.gpu).unwrap_or((0, 0, 0, 0));
        let inside = |i: usize| {
            let (x, y) = ((i as u32) % w, (i as u32) / w);
            x >= defined.0
                && y >= defined.1
                && x - defined.0 < defined.2
                && y - defined.1 < defined.3
        };
        let edges = edges_id.map(|id| {
            frame
                .readback(id)
                .chunks_exact(8)
                .enumerate()
                .map(|(i, c)| {
                    if !inside(i) {
                        return [0, 0];
                    }
                    let word = |i: usize| u32::from_le_bytes([c[i], c[i + 1], c[i + 2], c[i + 3]]);
                    [word(0), word(4)]
                })
                .collect()
        });
        let mut out = PostFrame {
            width: w,
            height: h,
            frame: self.view.uniforms(),
            materials: self.gpu.material_params.clone(),
            gbuffer: Vec::new(),
            depth: Vec::new(),
            custom_depth: Vec::new(),
            hair_depth: Vec::new(),
            stencil: Vec::new(),
            lit: Vec::new(),
            post,
            display,
            display_whole,
            edges,
            timings,
        };
        if let Some((targets, depth, stencil, custom, hair, lit)) = reads {
            let targets: Vec<&[u8]> = targets.iter().map(|&id| frame.readback(id)).collect();
            out.gbuffer = (0..(w * h) as usize)
                .map(|i| {
                    let mut texels = [[0u8; 4]; sumi_gbuffer::layout::TARGETS.len()];
                    for (t, target) in texels.iter_mut().zip(&targets) {
                        t.copy_from_slice(&target[i * 4..i * 4 + 4]);
                    }
                    GBuffer::decode(&texels)
                })
                .collect();
            out.depth = floats(frame.readback(depth));
            out.stencil = frame.readback(stencil).to_vec();
            out.custom_depth = floats(frame.readback(custom));
            out.hair_depth = floats(frame.readback(hair));
            out.lit = halves(frame.readback(lit));
        }
        out
    }
}

/// Renders one frame of `scene` from `view` lit by `rig` with the post `settings`.
pub fn render_post(
    device: &Device,
    scene: &Scene,
    view: &View,
    rig: &LightRig,
    settings: &PostSettings,
) -> PostFrame {
    PostRig::new(device, scene, view, rig).render(settings, Chain::Fused, true)
}

impl PostFrame {
    /// The twins' view of this frame.
    pub fn inputs(&self) -> FrameInputs<'_> {
        FrameInputs {
            width: self.width,
            height: self.height,
            frame: &self.frame,
            materials: &self.materials,
            gbuffer: &self.gbuffer,
            depth: &self.depth,
            custom_depth: Some(&self.custom_depth),
            hair_depth: Some(&self.hair_depth),
            stencil: Some(&self.stencil),
        }
    }

    /// Row-major index of (x, y).
    pub fn index(&self, x: u32, y: u32) -> usize {
        (y * self.width + x) as usize
    }

    /// The line coverage at pixel `i` recovered from the lit and post images for lines of
    /// colour `line` (the line pass computes `mix(lit, line, coverage)`).
    pub fn coverage(&self, i: usize, line: glam::Vec3) -> f32 {
        let (lit, post) = (self.lit[i], self.post[i]);
        let diff = line - lit.truncate();
        let c = diff.abs().max_element();
        if c < 0.2 {
            return 0.0;
        }
        let k = if diff.x.abs() == c {
            0
        } else if diff.y.abs() == c {
            1
        } else {
            2
        };
        ((post[k] - lit[k]) / diff[k]).clamp(0.0, 1.0)
    }
}
