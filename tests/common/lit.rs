//! Rendering a scene through the G-buffer and the toon lighting pass and reading back
//! everything the Rust twin needs, for tests.
#![allow(dead_code)]

use glam::{Vec3, Vec4};
use sumi_core::graph::{GraphExecutor, ReadbackRegion, RenderGraph};
use sumi_core::{vk, Device};
use sumi_gbuffer::base_pass::{add_base_passes, BasePipelines};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::deform::SceneGeometry;
use sumi_gbuffer::gpu_types::MaterialParams;
use sumi_gbuffer::scene::LightKind;
use sumi_gbuffer::scene::Scene;
use sumi_gbuffer::upload::{GpuScene, RampAtlas};
use sumi_gbuffer::GBuffer;
use sumi_toon::gpu_types::{LightData, LightingParams};
use sumi_toon::twin::{shade_pixel, LightingInputs, ShadowMapView};
use sumi_toon::{LightRig, LightingVariant, RigLight, ToonLighting};

/// A lit frame and its inputs, read back.
pub struct Lit {
    pub width: u32,
    pub height: u32,
    pub targets: Vec<Vec<u8>>,
    pub depth: Vec<f32>,
    pub hdr: Vec<Vec4>,
    pub shadow: Option<(u32, Vec<f32>)>,
    pub materials: Vec<MaterialParams>,
    pub ramp: RampAtlas,
    pub lights: Vec<LightData>,
    pub params: LightingParams,
    pub view: View,
    pub timings: Vec<(String, f64)>,
}

fn floats(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// Renders `scene` from `view`, lit by `rig`, with the given lighting variant.
pub fn render_lit(
    device: &Device,
    scene: &Scene,
    view: &View,
    rig: &LightRig,
    variant: LightingVariant,
) -> Lit {
    let (w, h) = (view.width, view.height);
    let mut gpu = GpuScene::upload(device, scene).expect("upload");
    gpu.set_view(view).expect("view");
    let base = BasePipelines::new(device, &gpu).expect("pipelines");
    let mut lighting = ToonLighting::new(device).expect("lighting");
    lighting.set_lights(rig, &scene.bounds).expect("lights");
    let mut executor = GraphExecutor::new(device).expect("executor");
    let mut graph = RenderGraph::new();
    let shadow_map = lighting.add_shadow_pass(&mut graph, &gpu, &base, &SceneGeometry::REST);
    let gbuffer = add_base_passes(&mut graph, &gpu, &base, w, h);
    let hdr = lighting.add_lighting_pass(&mut graph, &gpu, &gbuffer, shadow_map.as_ref(), variant);
    let ids: Vec<_> = gbuffer.targets.iter().map(|t| graph.readback(t)).collect();
    let depth = graph.readback_region(
        &gbuffer.depth,
        ReadbackRegion {
            aspect: vk::ImageAspectFlags::DEPTH,
            offset: [0, 0],
            extent: [w, h],
        },
    );
    let hdr_id = graph.readback(&hdr);
    let shadow_res = rig.shadows.map_or(0, |s| s.resolution);
    let shadow_id = shadow_map.as_ref().map(|m| graph.readback(m));
    let frame = executor.run(graph).expect("frame");
    let hdr = frame
        .readback(hdr_id)
        .chunks_exact(8)
        .map(|p| {
            let f = |i: usize| half::f16::from_le_bytes([p[i], p[i + 1]]).to_f32();
            Vec4::new(f(0), f(2), f(4), f(6))
        })
        .collect();
    Lit {
        width: w,
        height: h,
        targets: ids.iter().map(|&id| frame.readback(id).to_vec()).collect(),
        depth: floats(frame.readback(depth)),
        hdr,
        shadow: shadow_id.map(|id| (shadow_res, floats(frame.readback(id)))),
        materials: gpu.material_params.clone(),
        ramp: gpu.ramp_atlas.clone(),
        lights: lighting.rig().light_data(),
        params: lighting.rig().params(&scene.bounds),
        view: *view,
        timings: frame
            .timings()
            .iter()
            .map(|t| (t.name.clone(), t.gpu_ms))
            .collect(),
    }
}

impl Lit {
    /// The decoded G-buffer at pixel index `i`.
    pub fn gbuffer(&self, i: usize) -> GBuffer {
        let mut texels = [[0u8; 4]; sumi_gbuffer::layout::TARGETS.len()];
        for (t, target) in texels.iter_mut().zip(&self.targets) {
            t.copy_from_slice(&target[i * 4..i * 4 + 4]);
        }
        GBuffer::decode(&texels)
    }

    /// The world position of pixel index `i` (same reconstruction as the GPU).
    pub fn world(&self, i: usize) -> Vec3 {
        let (x, y) = (
            (i as u32 % self.width) as f32,
            (i as u32 / self.width) as f32,
        );
        let ndc = Vec4::new(
            (x + 0.5) / self.width as f32 * 2.0 - 1.0,
            (y + 0.5) / self.height as f32 * 2.0 - 1.0,
            self.depth[i],
            1.0,
        );
        let p = self.view.view_proj().inverse() * ndc;
        p.truncate() / p.w
    }

    /// The Rust twin's colour of pixel index `i` (`None` on background).
    pub fn twin(&self, i: usize) -> Option<Vec3> {
        if self.depth[i] >= 1.0 {
            return None;
        }
        let g = self.gbuffer(i);
        let p = self.world(i);
        let v = (self.view.position - p).normalize();
        let shadow_map = self.shadow.as_ref().map(|(res, d)| ShadowMapView {
            width: *res,
            height: *res,
            depths: d,
        });
        let inputs = LightingInputs {
            lights: &self.lights,
            params: &self.params,
            ramp: &self.ramp,
            shadow_map,
            main_only: false,
        };
        Some(shade_pixel(
            &g,
            &self.materials[usize::from(g.material_index)],
            p,
            v,
            &inputs,
        ))
    }

    /// Largest |GPU - twin| over covered pixels of model `model` (all models when `None`),
    /// relative to max(1, |twin|), and the number of pixels compared.
    pub fn worst_error(&self, model: Option<u8>) -> (f32, usize, usize) {
        let (mut worst, mut count, mut at) = (0.0f32, 0, 0);
        for i in 0..self.depth.len() {
            let Some(want) = self.twin(i) else {
                continue;
            };
            if model.is_some_and(|m| self.gbuffer(i).shading_model != m) {
                continue;
            }
            let got = self.hdr[i].truncate();
            let e = (got - want).abs().max_element() / want.abs().max_element().max(1.0);
            if e > worst {
                worst = e;
                at = i;
            }
            count += 1;
        }
        (worst, count, at)
    }
}

/// A directional main light, a warm point light and a cool spot light, ambient 0.05: every
/// kind of light at once.
pub fn three_lights() -> LightRig {
    let mut rig = LightRig::single(Vec3::new(-0.4, -0.6, -0.7));
    rig.lights.push(RigLight {
        kind: LightKind::Point,
        color: Vec3::new(1.0, 0.6, 0.3),
        intensity: 4.0,
        position: Vec3::new(1.5, 1.2, 1.5),
        direction: Vec3::NEG_Z,
        range: Some(8.0),
    });
    rig.lights.push(RigLight {
        kind: LightKind::Spot {
            inner_cone: 0.2,
            outer_cone: 0.45,
        },
        color: Vec3::new(0.3, 0.5, 1.0),
        intensity: 6.0,
        position: Vec3::new(-2.0, 2.0, 2.0),
        direction: Vec3::new(0.3, -0.7, -0.6).normalize(),
        range: None,
    });
    rig.ambient = Vec3::splat(0.05);
    rig
}
