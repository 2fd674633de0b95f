//! The core demo graph: a raster pass into three colour targets of different formats plus
//! depth, a compute pass reading all of them, a full-screen pass, and a readback. Every
//! output pixel is predicted by [`DemoGraph::expected`], so tests check it pixel by pixel.

use crate::error::{CoreError, Result};
use crate::graph::{ClearValue, ImageHandle, LoadOp, PassKind, RenderGraph, TransientImage};
use crate::pipeline::{BindingDecl, DepthState, GraphicsPipelineDesc, Pipeline};
use crate::sampler::{Sampler, SamplerDesc};
use crate::shader::DescriptorKind;
use crate::shaders::{self, demo_combine_comp as combine, demo_present_frag as present};
use crate::Device;
use ash::vk;

/// Format of the albedo target.
pub const ALBEDO_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
/// Format of the position target.
pub const POSITION_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// Format of the integer code target.
pub const CODE_FORMAT: vk::Format = vk::Format::R32_UINT;
/// Format of the depth target.
pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
/// Format of the compute result.
pub const COMBINED_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// Format of the final output.
pub const OUTPUT_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

/// The bindings the demo's compute pass declares for `core/demo_combine.comp`.
pub const COMBINE_BINDINGS: [BindingDecl; 5] = [
    BindingDecl::new(combine::U_ALBEDO, DescriptorKind::CombinedImageSampler),
    BindingDecl::new(combine::U_POSITION, DescriptorKind::CombinedImageSampler),
    BindingDecl::new(combine::U_CODE, DescriptorKind::CombinedImageSampler),
    BindingDecl::new(combine::U_DEPTH, DescriptorKind::CombinedImageSampler),
    BindingDecl::new(combine::U_OUT, DescriptorKind::StorageImage),
];

const RECTS: [[f32; 4]; 2] = [[-0.75, -0.5, 0.25, 0.75], [-0.25, -0.75, 0.75, 0.25]];
const DEPTHS: [f32; 2] = [0.5, 0.25];
const COLORS: [[f32; 4]; 2] = [[0.8, 0.2, 0.4, 1.0], [0.1, 0.6, 0.9, 1.0]];

/// The images the demo graph leaves for the caller.
pub struct DemoOutputs {
    /// The final RGBA8 image of the full-screen pass.
    pub output: ImageHandle,
    /// The RGBA16F result of the compute pass (scene-linear values).
    pub combined: ImageHandle,
}

/// The pipelines of the demo graph, created once and reused every frame.
pub struct DemoGraph {
    gbuffer: Pipeline,
    combine: Pipeline,
    present: Pipeline,
    sampler: Sampler,
}

impl DemoGraph {
    /// Creates the demo's pipelines and sampler.
    pub fn new(device: &Device) -> Result<DemoGraph> {
        let mut gbuffer = GraphicsPipelineDesc::new(
            "demo gbuffer",
            &shaders::DEMO_QUADS_VERT,
            Some(&shaders::DEMO_GBUFFER_FRAG),
        );
        gbuffer.color_formats = &[ALBEDO_FORMAT, POSITION_FORMAT, CODE_FORMAT];
        gbuffer.depth_format = Some(DEPTH_FORMAT);
        gbuffer.depth = Some(DepthState::LESS_WRITE);
        let mut present_desc = GraphicsPipelineDesc::new(
            "demo present",
            &shaders::FULLSCREEN_VERT,
            Some(&shaders::DEMO_PRESENT_FRAG),
        );
        let present_bindings = [BindingDecl::new(
            present::U_COMBINED,
            DescriptorKind::CombinedImageSampler,
        )];
        present_desc.bindings = &present_bindings;
        present_desc.color_formats = &[OUTPUT_FORMAT];
        Ok(DemoGraph {
            gbuffer: Pipeline::graphics(device, &gbuffer)?,
            combine: Pipeline::compute(
                device,
                "demo combine",
                &shaders::DEMO_COMBINE_COMP,
                &COMBINE_BINDINGS,
                &[],
            )?,
            present: Pipeline::graphics(device, &present_desc)?,
            sampler: Sampler::new(device, "demo nearest", SamplerDesc::NEAREST_CLAMP)?,
        })
    }

    /// Adds the demo's three passes to `graph` and returns its output images.
    /// `width` and `height` must be multiples of 8 (so quad edges fall on pixel edges).
    pub fn add_to<'a>(
        &'a self,
        graph: &mut RenderGraph<'a>,
        width: u32,
        height: u32,
    ) -> Result<DemoOutputs> {
        if width % 8 != 0
            || height % 8 != 0
            || width == 0
            || height == 0
            || width > 16384
            || height > 16384
        {
            return Err(CoreError::Invalid(format!(
                "demo size {width}x{height}: must be multiples of 8 up to 16384"
            )));
        }
        let image = |format| TransientImage {
            format,
            width,
            height,
        };
        let mut albedo = graph.create_image("demo albedo", image(ALBEDO_FORMAT));
        let mut position = graph.create_image("demo position", image(POSITION_FORMAT));
        let mut code = graph.create_image("demo code", image(CODE_FORMAT));
        let mut depth = graph.create_image("demo depth", image(DEPTH_FORMAT));
        let mut combined = graph.create_image("demo combined", image(COMBINED_FORMAT));
        let mut output = graph.create_image("demo output", image(OUTPUT_FORMAT));

        let size = [width as f32, height as f32];
        let push: Vec<u8> = size.iter().flat_map(|v| v.to_le_bytes()).collect();
        let mut pass = graph.add_pass("demo gbuffer", PassKind::Raster);
        pass.color(&mut albedo, LoadOp::Clear(ClearValue::Color([0.0; 4])))
            .color(&mut position, LoadOp::Clear(ClearValue::Color([0.0; 4])))
            .color(&mut code, LoadOp::Clear(ClearValue::ColorUint([0; 4])))
            .depth(&mut depth, LoadOp::Clear(ClearValue::DepthStencil(1.0, 0)));
        pass.execute(move |ctx| {
            ctx.bind_pipeline(&self.gbuffer)?;
            ctx.push_constants(&self.gbuffer, &push)?;
            ctx.draw(12);
            Ok(())
        });

        let s = self.sampler.raw;
        let isize: Vec<u8> = [width as i32, height as i32]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let mut pass = graph.add_pass("demo combine", PassKind::Compute);
        pass.bind_sampled_with(combine::U_ALBEDO, &albedo, s)
            .bind_sampled_with(combine::U_POSITION, &position, s)
            .bind_sampled_with(combine::U_CODE, &code, s)
            .bind_sampled_with(combine::U_DEPTH, &depth, s)
            .bind_storage_write(combine::U_OUT, &mut combined);
        pass.execute(move |ctx| {
            ctx.bind_pipeline(&self.combine)?;
            ctx.push_constants(&self.combine, &isize)?;
            ctx.dispatch_2d(width, height, [32, 8]);
            Ok(())
        });

        let mut pass = graph.add_pass("demo present", PassKind::Raster);
        pass.bind_sampled_with(present::U_COMBINED, &combined, s)
            .color(&mut output, LoadOp::DontCare);
        pass.execute(move |ctx| {
            ctx.bind_pipeline(&self.present)?;
            ctx.draw(3);
            Ok(())
        });
        Ok(DemoOutputs { output, combined })
    }

    /// The RGBA8 value of every output pixel, row by row, computed on the CPU.
    pub fn expected(width: u32, height: u32) -> Vec<[u8; 4]> {
        let mut out = Vec::with_capacity((width * height) as usize);
        for y in 0..height {
            for x in 0..width {
                out.push(expected_pixel(x, y, width, height));
            }
        }
        out
    }
}

/// The front-most quad covering pixel `(x, y)`, if any.
fn covering_quad(x: u32, y: u32, width: u32, height: u32) -> Option<usize> {
    let ndc_x = (x as f32 + 0.5) / width as f32 * 2.0 - 1.0;
    let ndc_y = (y as f32 + 0.5) / height as f32 * 2.0 - 1.0;
    (0..2)
        .filter(|&q| {
            let r = RECTS[q];
            ndc_x > r[0] && ndc_x < r[2] && ndc_y > r[1] && ndc_y < r[3]
        })
        .min_by(|&a, &b| DEPTHS[a].total_cmp(&DEPTHS[b]))
}

fn unorm8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn expected_pixel(x: u32, y: u32, width: u32, height: u32) -> [u8; 4] {
    let (albedo, position, code, depth) = match covering_quad(x, y, width, height) {
        Some(q) => {
            let albedo = COLORS[q].map(|c| f32::from(unorm8(c)) / 255.0);
            let position = [
                (x as f32 + 0.5) / width as f32,
                (y as f32 + 0.5) / height as f32,
            ];
            let code = x | (y << 14) | ((q as u32 + 1) << 28);
            (albedo, position, code, DEPTHS[q])
        }
        None => ([0.0; 4], [0.0; 2], 0, 1.0),
    };
    let r = albedo[0] * position[0] + 0.25 * (1.0 - depth);
    let g = albedo[1] * (1.0 - position[1]);
    let b = ((code >> 28) & 0xF) as f32 * 0.25 + (code & 0xFF) as f32 / 1024.0;
    let a = depth;
    [unorm8(b), unorm8(r), unorm8(g), unorm8(1.0 - a)]
}
