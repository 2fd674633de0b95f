//! Graphics (dynamic rendering) and compute pipelines built from embedded shaders.

mod cache;
mod cache_file;
mod layout;
mod lazy;

pub(crate) use cache::PipelineCache;
pub use cache_file::{PipelineCacheDir, ENV_CACHE_DIR, ENV_PIPELINE_CACHE, MAX_CACHE_BYTES};
pub use layout::{check_bindings, BindingDecl, LayoutBinding, PipelineLayout};
pub use lazy::LazyPipeline;

use crate::device::{Device, DeviceShared};
use crate::error::{CoreError, Result, VkContext};
use crate::format;
use crate::shader::{ShaderSource, ShaderStage};
use ash::vk;
use std::sync::Arc;

/// How a blended colour attachment combines the shader's output with what is there.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BlendMode {
    /// `src * src_alpha + dst * (1 - src_alpha)`; alpha `src + dst * (1 - src_alpha)`.
    #[default]
    Alpha,
    /// `src * dst` (colour), alpha kept: multiplies the image in place.
    Multiply,
    /// The over operator on premultiplied colour: `src + dst * (1 - src_alpha)` for colour
    /// and alpha alike (the shader outputs colour already multiplied by its alpha).
    Premultiplied,
}

/// Depth test and write state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DepthState {
    /// Whether fragments are tested against depth.
    pub test: bool,
    /// Whether passing fragments write depth.
    pub write: bool,
    /// The comparison.
    pub compare: vk::CompareOp,
}

impl DepthState {
    /// Test and write with `LESS`.
    pub const LESS_WRITE: DepthState = DepthState {
        test: true,
        write: true,
        compare: vk::CompareOp::LESS,
    };
}

/// Everything that makes a graphics pipeline.
#[derive(Clone, Copy)]
pub struct GraphicsPipelineDesc<'a> {
    /// Debug name.
    pub name: &'a str,
    /// Vertex shader.
    pub vertex: &'a ShaderSource,
    /// Fragment shader (none for depth-only passes).
    pub fragment: Option<&'a ShaderSource>,
    /// The bindings the host will push; checked against the shaders.
    pub bindings: &'a [BindingDecl],
    /// Vertex buffer bindings.
    pub vertex_bindings: &'a [vk::VertexInputBindingDescription],
    /// Vertex attributes.
    pub vertex_attributes: &'a [vk::VertexInputAttributeDescription],
    /// Colour attachment formats, in location order.
    pub color_formats: &'a [vk::Format],
    /// Per colour attachment: blending on or off. Missing entries mean off.
    pub blend: &'a [bool],
    /// How the attachments with blending on combine.
    pub blend_mode: BlendMode,
    /// Depth(/stencil) attachment format.
    pub depth_format: Option<vk::Format>,
    /// Depth test/write; `None` disables both.
    pub depth: Option<DepthState>,
    /// Stencil state for front and back faces; `None` disables the stencil test.
    pub stencil: Option<vk::StencilOpState>,
    /// Face culling.
    pub cull_mode: vk::CullModeFlags,
    /// Which winding is front-facing.
    pub front_face: vk::FrontFace,
    /// Primitive topology.
    pub topology: vk::PrimitiveTopology,
    /// Specialisation constants `(constant_id, value)` applied to every stage.
    pub specialization: &'a [(u32, u32)],
}

impl<'a> GraphicsPipelineDesc<'a> {
    /// A description with no vertex input, no depth, no blending, no culling, triangle lists.
    pub fn new(
        name: &'a str,
        vertex: &'a ShaderSource,
        fragment: Option<&'a ShaderSource>,
    ) -> Self {
        GraphicsPipelineDesc {
            name,
            vertex,
            fragment,
            bindings: &[],
            vertex_bindings: &[],
            vertex_attributes: &[],
            color_formats: &[],
            blend: &[],
            blend_mode: BlendMode::Alpha,
            depth_format: None,
            depth: None,
            stencil: None,
            cull_mode: vk::CullModeFlags::NONE,
            front_face: vk::FrontFace::COUNTER_CLOCKWISE,
            topology: vk::PrimitiveTopology::TRIANGLE_LIST,
            specialization: &[],
        }
    }
}

/// A pipeline with its layout; destroyed on drop.
pub struct Pipeline {
    device: Arc<DeviceShared>,
    /// The raw pipeline.
    pub raw: vk::Pipeline,
    /// Its layout (bindings are pushed into set 0).
    pub layout: PipelineLayout,
    /// Graphics or compute.
    pub bind_point: vk::PipelineBindPoint,
    /// Debug name.
    pub name: String,
}

struct Modules<'d> {
    device: &'d Device,
    raw: Vec<vk::ShaderModule>,
}

impl Modules<'_> {
    fn create(&mut self, source: &ShaderSource) -> Result<vk::ShaderModule> {
        let words = ash::util::read_spv(&mut std::io::Cursor::new(source.spirv)).map_err(|e| {
            CoreError::Shader {
                name: source.name.into(),
                reason: e.to_string(),
            }
        })?;
        let info = vk::ShaderModuleCreateInfo::default().code(&words);
        // SAFETY: SPIR-V produced by shaderc at build time.
        let module = unsafe { self.device.raw.create_shader_module(&info, None) }
            .vk("vkCreateShaderModule")?;
        self.device.count_created();
        self.device.set_name(module, source.name);
        self.raw.push(module);
        Ok(module)
    }
}

impl Drop for Modules<'_> {
    fn drop(&mut self) {
        for &m in &self.raw {
            // SAFETY: modules are only needed during pipeline creation.
            unsafe { self.device.raw.destroy_shader_module(m, None) };
            self.device.count_destroyed();
        }
    }
}

fn specialization_data(constants: &[(u32, u32)]) -> (Vec<vk::SpecializationMapEntry>, Vec<u8>) {
    let entries = constants
        .iter()
        .enumerate()
        .map(|(i, &(id, _))| vk::SpecializationMapEntry {
            constant_id: id,
            offset: (i * 4) as u32,
            size: 4,
        })
        .collect();
    let data = constants
        .iter()
        .flat_map(|&(_, v)| v.to_le_bytes())
        .collect();
    (entries, data)
}

fn check_stage(source: &ShaderSource, stage: ShaderStage, pipeline: &str) -> Result<()> {
    if source.stage == stage {
        Ok(())
    } else {
        Err(CoreError::BindingMismatch {
            pipeline: pipeline.into(),
            problem: format!(
                "{} is a {:?} shader, used as {stage:?}",
                source.name, source.stage
            ),
        })
    }
}

/// Logs (at trace level) how long creating pipeline `name` took.
fn log_creation(name: &str, start: std::time::Instant) {
    tracing::trace!(
        "pipeline {name:?} created in {:.1} ms",
        start.elapsed().as_secs_f64() * 1e3
    );
}

impl Pipeline {
    /// Creates a graphics pipeline for dynamic rendering.
    pub fn graphics(device: &Device, desc: &GraphicsPipelineDesc<'_>) -> Result<Pipeline> {
        let start = std::time::Instant::now();
        let pipeline = Pipeline::create_graphics(device, desc);
        log_creation(desc.name, start);
        pipeline
    }

    fn create_graphics(device: &Device, desc: &GraphicsPipelineDesc<'_>) -> Result<Pipeline> {
        check_stage(desc.vertex, ShaderStage::Vertex, desc.name)?;
        let mut shaders = vec![desc.vertex];
        if let Some(f) = desc.fragment {
            check_stage(f, ShaderStage::Fragment, desc.name)?;
            shaders.push(f);
        }
        let layout = PipelineLayout::new(device, desc.name, &shaders, desc.bindings)?;
        let mut modules = Modules {
            device,
            raw: Vec::new(),
        };
        let (spec_entries, spec_data) = specialization_data(desc.specialization);
        let spec = vk::SpecializationInfo::default()
            .map_entries(&spec_entries)
            .data(&spec_data);
        let mut stages = Vec::new();
        for s in &shaders {
            let module = modules.create(s)?;
            stages.push(
                vk::PipelineShaderStageCreateInfo::default()
                    .stage(s.stage.vk())
                    .module(module)
                    .name(c"main")
                    .specialization_info(&spec),
            );
        }
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(desc.vertex_bindings)
            .vertex_attribute_descriptions(desc.vertex_attributes);
        let input_assembly =
            vk::PipelineInputAssemblyStateCreateInfo::default().topology(desc.topology);
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewport_count(1)
            .scissor_count(1);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(desc.cull_mode)
            .front_face(desc.front_face)
            .line_width(1.0);
        let multisample = vk::PipelineMultisampleStateCreateInfo::default()
            .rasterization_samples(vk::SampleCountFlags::TYPE_1);
        let depth = desc.depth.unwrap_or(DepthState {
            test: false,
            write: false,
            compare: vk::CompareOp::ALWAYS,
        });
        let stencil = desc.stencil.unwrap_or_default();
        let depth_stencil = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(depth.test)
            .depth_write_enable(depth.write)
            .depth_compare_op(depth.compare)
            .stencil_test_enable(desc.stencil.is_some())
            .front(stencil)
            .back(stencil);
        let attachments: Vec<_> = (0..desc.color_formats.len())
            .map(|i| {
                let blend = desc.blend.get(i).copied().unwrap_or(false);
                let (src, dst, src_alpha, dst_alpha) = match desc.blend_mode {
                    BlendMode::Alpha => (
                        vk::BlendFactor::SRC_ALPHA,
                        vk::BlendFactor::ONE_MINUS_SRC_ALPHA,
                        vk::BlendFactor::ONE,
                        vk::BlendFactor::ONE_MINUS_SRC_ALPHA,
                    ),
                    BlendMode::Premultiplied => (
                        vk::BlendFactor::ONE,
                        vk::BlendFactor::ONE_MINUS_SRC_ALPHA,
                        vk::BlendFactor::ONE,
                        vk::BlendFactor::ONE_MINUS_SRC_ALPHA,
                    ),
                    BlendMode::Multiply => (
                        vk::BlendFactor::DST_COLOR,
                        vk::BlendFactor::ZERO,
                        vk::BlendFactor::ZERO,
                        vk::BlendFactor::ONE,
                    ),
                };
                vk::PipelineColorBlendAttachmentState::default()
                    .blend_enable(blend)
                    .src_color_blend_factor(src)
                    .dst_color_blend_factor(dst)
                    .color_blend_op(vk::BlendOp::ADD)
                    .src_alpha_blend_factor(src_alpha)
                    .dst_alpha_blend_factor(dst_alpha)
                    .alpha_blend_op(vk::BlendOp::ADD)
                    .color_write_mask(vk::ColorComponentFlags::RGBA)
            })
            .collect();
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&attachments);
        let mut dynamic_states = vec![vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        if desc.stencil.is_some() {
            dynamic_states.push(vk::DynamicState::STENCIL_REFERENCE);
        }
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let depth_format = desc.depth_format.unwrap_or(vk::Format::UNDEFINED);
        let stencil_format = if format::has_stencil(depth_format) {
            depth_format
        } else {
            vk::Format::UNDEFINED
        };
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(desc.color_formats)
            .depth_attachment_format(if format::has_depth(depth_format) {
                depth_format
            } else {
                vk::Format::UNDEFINED
            })
            .stencil_attachment_format(stencil_format);
        let info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth_stencil)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout.raw)
            .push_next(&mut rendering);
        // SAFETY: every pointer refers to locals alive during the call.
        let raw = unsafe {
            device
                .raw
                .create_graphics_pipelines(device.pipeline_cache(), &[info], None)
        }
        .map_err(|(_, result)| CoreError::Vulkan {
            call: "vkCreateGraphicsPipelines",
            result,
        })?[0];
        Ok(Self::finish(
            device,
            raw,
            layout,
            vk::PipelineBindPoint::GRAPHICS,
            desc.name,
        ))
    }

    /// Creates a compute pipeline.
    pub fn compute(
        device: &Device,
        name: &str,
        shader: &ShaderSource,
        bindings: &[BindingDecl],
        specialization: &[(u32, u32)],
    ) -> Result<Pipeline> {
        let start = std::time::Instant::now();
        let pipeline = Pipeline::create_compute(device, name, shader, bindings, specialization);
        log_creation(name, start);
        pipeline
    }

    fn create_compute(
        device: &Device,
        name: &str,
        shader: &ShaderSource,
        bindings: &[BindingDecl],
        specialization: &[(u32, u32)],
    ) -> Result<Pipeline> {
        check_stage(shader, ShaderStage::Compute, name)?;
        let layout = PipelineLayout::new(device, name, &[shader], bindings)?;
        let mut modules = Modules {
            device,
            raw: Vec::new(),
        };
        let (spec_entries, spec_data) = specialization_data(specialization);
        let spec = vk::SpecializationInfo::default()
            .map_entries(&spec_entries)
            .data(&spec_data);
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(modules.create(shader)?)
            .name(c"main")
            .specialization_info(&spec);
        let info = vk::ComputePipelineCreateInfo::default()
            .stage(stage)
            .layout(layout.raw);
        // SAFETY: every pointer refers to locals alive during the call.
        let raw = unsafe {
            device
                .raw
                .create_compute_pipelines(device.pipeline_cache(), &[info], None)
        }
        .map_err(|(_, result)| CoreError::Vulkan {
            call: "vkCreateComputePipelines",
            result,
        })?[0];
        Ok(Self::finish(
            device,
            raw,
            layout,
            vk::PipelineBindPoint::COMPUTE,
            name,
        ))
    }

    fn finish(
        device: &Device,
        raw: vk::Pipeline,
        layout: PipelineLayout,
        bind_point: vk::PipelineBindPoint,
        name: &str,
    ) -> Pipeline {
        device.count_created();
        device.set_name(raw, name);
        Pipeline {
            device: device.shared().clone(),
            raw,
            layout,
            bind_point,
            name: name.into(),
        }
    }
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        // SAFETY: the owner guarantees the GPU no longer uses the pipeline.
        unsafe { self.device.raw.destroy_pipeline(self.raw, None) };
        self.device.count_destroyed();
    }
}
