//! The post pipelines, created once per device.

use crate::shaders::{self, composite_frag as c, display_frag as d, edges_frag as e};
use sumi_core::vk;
use sumi_core::{BindingDecl, DescriptorKind, Device, GraphicsPipelineDesc, Image, ImageDesc};
use sumi_core::{Pipeline, Result, Sampler, SamplerDesc};

/// Format of the edge image: one 32-bit segment word per pixel pair (x: right, y: down).
pub const EDGE_FORMAT: vk::Format = vk::Format::R32G32_UINT;
/// Format of the post-processed scene-linear image (same as the lighting pass's).
pub const HDR_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// Format of the display image: sRGB-encoded values in UNORM channels (write the bytes to
/// a PNG as they are).
pub const DISPLAY_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;

fn sampled(bindings: &[u32]) -> impl Iterator<Item = BindingDecl> + '_ {
    bindings
        .iter()
        .map(|&b| BindingDecl::new(b, DescriptorKind::CombinedImageSampler))
}

fn graphics(
    device: &Device,
    name: &str,
    fragment: &sumi_core::ShaderSource,
    decls: &[BindingDecl],
    format: vk::Format,
) -> Result<Pipeline> {
    let mut desc =
        GraphicsPipelineDesc::new(name, &sumi_core::shaders::FULLSCREEN_VERT, Some(fragment));
    desc.bindings = decls;
    desc.color_formats = std::slice::from_ref(&format);
    desc.blend = &[false];
    Pipeline::graphics(device, &desc)
}

/// The three post pipelines (edge detection, composite, display transform), the sampler
/// they read with and the 1x1 stand-ins bound for inputs a disabled feature does not need.
pub struct PostPipelines {
    pub(crate) edges: Pipeline,
    pub(crate) composite: Pipeline,
    pub(crate) display: Pipeline,
    pub(crate) nearest: Sampler,
    /// 1x1 edge image without segments.
    pub(crate) no_edges: Image,
    /// 1x1 depth of 1.0 (nothing there).
    pub(crate) no_depth: Image,
}

impl PostPipelines {
    /// Creates the pipelines (once per device).
    pub fn new(device: &Device) -> Result<PostPipelines> {
        let mut edge_decls: Vec<BindingDecl> = sampled(&[
            e::U_DEPTH,
            e::U_NORMAL,
            e::U_SURFACE,
            e::U_MASKS,
            e::U_CUSTOM_DEPTH,
        ])
        .collect();
        edge_decls.push(BindingDecl::new(e::FRAME, DescriptorKind::UniformBuffer));
        edge_decls.push(BindingDecl::new(
            e::MATERIALS,
            DescriptorKind::StorageBuffer,
        ));
        let mut composite_decls: Vec<BindingDecl> = sampled(&[
            c::U_INPUT,
            c::U_EDGES,
            c::U_DEPTH,
            c::U_NORMAL,
            c::U_MASKS,
            c::U_HAIR_DEPTH,
            c::U_CUSTOM_DEPTH,
        ])
        .collect();
        composite_decls.push(BindingDecl::new(c::FRAME, DescriptorKind::UniformBuffer));
        composite_decls.push(BindingDecl::new(
            c::MATERIALS,
            DescriptorKind::StorageBuffer,
        ));
        let display_decls: Vec<BindingDecl> = sampled(&[d::U_INPUT]).collect();
        let no_edges = Image::with_data(
            device,
            "post: no edges",
            ImageDesc::new(EDGE_FORMAT, 1, 1, vk::ImageUsageFlags::SAMPLED),
            &[0u8; 8],
        )?;
        let no_depth = Image::with_data(
            device,
            "post: no depth",
            ImageDesc::new(vk::Format::R32_SFLOAT, 1, 1, vk::ImageUsageFlags::SAMPLED),
            &1.0f32.to_le_bytes(),
        )?;
        Ok(PostPipelines {
            edges: graphics(
                device,
                "post edges",
                &shaders::EDGES_FRAG,
                &edge_decls,
                EDGE_FORMAT,
            )?,
            composite: graphics(
                device,
                "post composite",
                &shaders::COMPOSITE_FRAG,
                &composite_decls,
                HDR_FORMAT,
            )?,
            display: graphics(
                device,
                "output transform",
                &shaders::DISPLAY_FRAG,
                &display_decls,
                DISPLAY_FORMAT,
            )?,
            nearest: Sampler::new(device, "post nearest", SamplerDesc::NEAREST_CLAMP)?,
            no_edges,
            no_depth,
        })
    }
}
