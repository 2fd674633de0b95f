//! Rendering a scene's G-buffer on lavapipe and reading it all back, for tests.
#![allow(dead_code)]

use std::path::PathBuf;
use sumi_core::graph::{GraphExecutor, ReadbackRegion, RenderGraph};
use sumi_core::{vk, Device};
use sumi_gbuffer::base_pass::{add_base_passes_with, BasePipelines, GBufferWrites};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::deform::add_deform_pass;
use sumi_gbuffer::scene::Scene;
use sumi_gbuffer::upload::GpuScene;
use sumi_gbuffer::GBuffer;

/// The shared third-party assets folder (`SUMI_SHARED_ASSETS`, else `../shared/assets`), or
/// `None` after printing why the calling test skips.
pub fn shared_assets() -> Option<PathBuf> {
    let dir = std::env::var_os("SUMI_SHARED_ASSETS")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/assets"));
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "skipping: shared assets folder {} not found (set SUMI_SHARED_ASSETS)",
            dir.display()
        );
        None
    }
}

/// A G-buffer read back to the host.
pub struct GBufferImages {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Raw texels of each colour target.
    pub targets: Vec<Vec<u8>>,
    /// Scene depth.
    pub depth: Vec<f32>,
    /// Stencil.
    pub stencil: Vec<u8>,
    /// Eyebrow custom depth.
    pub custom_depth: Vec<f32>,
    /// Material names by index.
    pub material_names: Vec<String>,
    /// GPU time of the base pass in ms.
    pub base_pass_ms: f64,
}

fn floats(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

impl GBufferImages {
    /// The decoded G-buffer at (x, y).
    pub fn at(&self, x: u32, y: u32) -> GBuffer {
        let i = ((y * self.width + x) * 4) as usize;
        let mut texels = [[0u8; 4]; sumi_gbuffer::layout::TARGETS.len()];
        for (t, target) in texels.iter_mut().zip(&self.targets) {
            t.copy_from_slice(&target[i..i + 4]);
        }
        GBuffer::decode(&texels)
    }

    /// Scene depth at (x, y).
    pub fn depth_at(&self, x: u32, y: u32) -> f32 {
        self.depth[(y * self.width + x) as usize]
    }

    /// Number of pixels something was drawn at.
    pub fn covered(&self) -> usize {
        self.depth.iter().filter(|&&d| d < 1.0).count()
    }
}

/// Uploads `scene`, renders its base passes from `view` and reads everything back.
pub fn render_gbuffer(device: &Device, scene: &Scene, view: &View) -> GBufferImages {
    render_gbuffer_with(device, scene, view, None)
}

/// [`render_gbuffer`] with the depth prepass drawn (`Some(true)`), not drawn
/// (`Some(false)`) or as the base pass decides (`None`, `prepass_pays`).
pub fn render_gbuffer_with(
    device: &Device,
    scene: &Scene,
    view: &View,
    prepass: Option<bool>,
) -> GBufferImages {
    let (w, h) = (view.width, view.height);
    let mut gpu = GpuScene::upload(device, scene).expect("upload");
    gpu.set_view(view).expect("view");
    let pipelines = BasePipelines::new(device, &gpu).expect("pipelines");
    let mut executor = GraphExecutor::new(device).expect("executor");
    let mut graph = RenderGraph::new();
    let geometry = add_deform_pass(&mut graph, &gpu, pipelines.deform());
    let writes = GBufferWrites::Shaded {
        cleared: u32::MAX,
        prepass,
    };
    let targets = add_base_passes_with(&mut graph, &gpu, &pipelines, &geometry, w, h, writes);
    let ids: Vec<_> = targets.targets.iter().map(|t| graph.readback(t)).collect();
    let full = |aspect| ReadbackRegion {
        aspect,
        offset: [0, 0],
        extent: [w, h],
    };
    let depth = graph.readback_region(&targets.depth, full(vk::ImageAspectFlags::DEPTH));
    let stencil = graph.readback_region(&targets.depth, full(vk::ImageAspectFlags::STENCIL));
    let custom = graph.readback_region(&targets.custom_depth, full(vk::ImageAspectFlags::DEPTH));
    let frame = executor.run(graph).expect("frame");
    let base_pass_ms = frame
        .timings()
        .iter()
        .find(|t| t.name == "base pass")
        .map_or(0.0, |t| t.gpu_ms);
    GBufferImages {
        width: w,
        height: h,
        targets: ids.iter().map(|&id| frame.readback(id).to_vec()).collect(),
        depth: floats(frame.readback(depth)),
        stencil: frame.readback(stencil).to_vec(),
        custom_depth: floats(frame.readback(custom)),
        material_names: gpu.material_names.clone(),
        base_pass_ms,
    }
}
