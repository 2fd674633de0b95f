//! The pixel inspector: reads back one pixel of every G-buffer target, depth, stencil and
//! the custom depths, and decodes it (Rust decode, the twin of the GLSL header).

use crate::base_pass::GBufferTargets;
use crate::encoding::{GBuffer, ShadingModel};
use crate::error::{GBufferError, Result};
use crate::pack::Texels;
use crate::upload::GpuScene;
use glam::{Mat4, Vec3, Vec4};
use sumi_core::graph::{FrameOutput, ReadbackId, ReadbackRegion, RenderGraph};
use sumi_core::vk;

/// Everything the G-buffer holds for one pixel, decoded.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelInfo {
    /// Pixel column.
    pub x: u32,
    /// Pixel row (0 = top).
    pub y: u32,
    /// The decoded G-buffer.
    pub gbuffer: GBuffer,
    /// The shading model, if the ID is a known one.
    pub model: Option<ShadingModel>,
    /// Scene depth (1 = background).
    pub depth: f32,
    /// Stencil bits (`gpu_types::STENCIL_*`).
    pub stencil: u8,
    /// Eyebrow custom depth (1 = no eyebrow).
    pub custom_depth: f32,
    /// Hair depth (1 = no hair).
    pub hair_depth: f32,
    /// Name of the material, unless background.
    pub material: Option<String>,
    /// World position reconstructed from depth, unless background.
    pub world_position: Option<Vec3>,
}

impl PixelInfo {
    /// Whether nothing was drawn at this pixel.
    pub fn is_background(&self) -> bool {
        self.depth >= 1.0
    }
}

/// The readbacks of one pixel, added to a graph by [`add_pixel_readback`].
pub struct PixelReadback {
    x: u32,
    y: u32,
    targets: Vec<ReadbackId>,
    depth: ReadbackId,
    stencil: ReadbackId,
    custom_depth: ReadbackId,
    hair_depth: ReadbackId,
}

/// Reads back pixel (`x`, `y`) of `gbuffer` at the end of the frame.
pub fn add_pixel_readback(
    graph: &mut RenderGraph<'_>,
    gbuffer: &GBufferTargets,
    x: u32,
    y: u32,
) -> Result<PixelReadback> {
    if x >= gbuffer.width || y >= gbuffer.height {
        return Err(GBufferError::Invalid(format!(
            "pixel ({x}, {y}) is outside the {}x{} image",
            gbuffer.width, gbuffer.height
        )));
    }
    let region = |aspect| ReadbackRegion {
        aspect,
        offset: [x, y],
        extent: [1, 1],
    };
    let color = region(vk::ImageAspectFlags::COLOR);
    let depth = region(vk::ImageAspectFlags::DEPTH);
    Ok(PixelReadback {
        x,
        y,
        targets: gbuffer
            .targets
            .iter()
            .map(|t| graph.readback_region(t, color))
            .collect(),
        depth: graph.readback_region(&gbuffer.depth, depth),
        stencil: graph.readback_region(&gbuffer.depth, region(vk::ImageAspectFlags::STENCIL)),
        custom_depth: graph.readback_region(&gbuffer.custom_depth, depth),
        hair_depth: graph.readback_region(&gbuffer.hair_depth, depth),
    })
}

fn read_f32(bytes: &[u8]) -> f32 {
    bytes
        .get(..4)
        .and_then(|b| b.try_into().ok())
        .map_or(1.0, f32::from_le_bytes)
}

impl PixelReadback {
    /// Decodes the pixel from a finished frame of the graph it was added to.
    pub fn decode(&self, frame: &FrameOutput<'_>, scene: &GpuScene) -> PixelInfo {
        let mut texels: Texels = Default::default();
        for (texel, id) in texels.iter_mut().zip(&self.targets) {
            if let Some(b) = frame.readback(*id).get(..4) {
                texel.copy_from_slice(b);
            }
        }
        let gbuffer = GBuffer::decode(&texels);
        let depth = read_f32(frame.readback(self.depth));
        let background = depth >= 1.0;
        let view = &scene.view;
        let world_position = (!background).then(|| {
            let ndc = Vec4::new(
                (self.x as f32 + 0.5) / view.width.max(1) as f32 * 2.0 - 1.0,
                (self.y as f32 + 0.5) / view.height.max(1) as f32 * 2.0 - 1.0,
                depth,
                1.0,
            );
            let w: Mat4 = view.view_proj().inverse();
            let p = w * ndc;
            p.truncate() / p.w
        });
        PixelInfo {
            x: self.x,
            y: self.y,
            model: ShadingModel::from_id(gbuffer.shading_model),
            material: (!background)
                .then(|| {
                    scene
                        .material_names
                        .get(usize::from(gbuffer.material_index))
                        .cloned()
                })
                .flatten(),
            gbuffer,
            depth,
            stencil: frame.readback(self.stencil).first().copied().unwrap_or(0),
            custom_depth: read_f32(frame.readback(self.custom_depth)),
            hair_depth: read_f32(frame.readback(self.hair_depth)),
            world_position,
        }
    }
}
