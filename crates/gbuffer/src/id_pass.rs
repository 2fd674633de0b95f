//! The ID pass: per pixel the object (`Scene::instances` index + 1), the humanoid bone
//! (`HumanBone as u32 + 1`, the bone with the vertex's largest skin weight) and the material
//! (+ 1) of the visible opaque surface, 0 on background, into an `R32G32_UINT` image (R the
//! object, G the material << 8 | the bone). It redraws the opaque
//! draws with an `EQUAL` depth test against the scene depth, so it needs no alpha test and
//! shades nothing; it runs only in frames that ask for ID mattes.

use crate::base_pass::{push_constants, raster_state, read_geometry, vertex_input, DEPTH_FORMAT};
use crate::deform::SceneGeometry;
use crate::error::Result;
use crate::shaders::{self, ids_vert};
use crate::upload::{GpuScene, PipelineKey};
use std::collections::BTreeMap;
use sumi_core::graph::{
    ClearValue, ImageHandle, LoadOp, PassKind, RenderGraph, StaticDescriptor, TransientImage,
};
use sumi_core::pipeline::DepthState;
use sumi_core::vk;
use sumi_core::{BindingDecl, DescriptorKind, Device, GraphicsPipelineDesc, Pipeline};

/// Format of the ID image: object id; material id << 8 | bone id.
pub const ID_FORMAT: vk::Format = vk::Format::R32G32_UINT;

/// The ID pass's pipelines, one per cull variant of the scene's opaque draws.
pub struct IdPipelines {
    pipelines: BTreeMap<(bool, bool), Pipeline>,
}

fn pipeline(device: &Device, key: PipelineKey) -> Result<Pipeline> {
    let (bindings, attributes) = vertex_input();
    let attributes: Vec<_> = attributes.into_iter().filter(|a| a.location == 0).collect();
    let decls = [
        BindingDecl::new(ids_vert::FRAME, DescriptorKind::UniformBuffer),
        BindingDecl::new(ids_vert::INSTANCES, DescriptorKind::StorageBuffer),
        BindingDecl::new(ids_vert::BONES, DescriptorKind::StorageBuffer),
    ];
    let (cull, front) = raster_state(key);
    let mut desc = GraphicsPipelineDesc::new("ids", &shaders::IDS_VERT, Some(&shaders::IDS_FRAG));
    desc.bindings = &decls;
    desc.vertex_bindings = &bindings;
    desc.vertex_attributes = &attributes;
    desc.color_formats = &[ID_FORMAT];
    desc.blend = &[false];
    desc.depth_format = Some(DEPTH_FORMAT);
    desc.depth = Some(DepthState {
        test: true,
        write: false,
        compare: vk::CompareOp::EQUAL,
    });
    desc.cull_mode = cull;
    desc.front_face = front;
    Ok(Pipeline::graphics(device, &desc)?)
}

impl IdPipelines {
    /// Creates the variants `scene`'s opaque draws need.
    pub fn new(device: &Device, scene: &GpuScene) -> Result<IdPipelines> {
        let mut pipelines = BTreeMap::new();
        for d in scene.draws.iter().filter(|d| d.opaque()) {
            let key = (d.key.double_sided, d.key.mirrored);
            if let std::collections::btree_map::Entry::Vacant(slot) = pipelines.entry(key) {
                slot.insert(pipeline(device, d.key)?);
            }
        }
        Ok(IdPipelines { pipelines })
    }
}

/// Adds the ID pass over `depth` (the scene depth the base pass left) and returns the ID
/// image (`width` x `height`).
pub fn add_id_pass<'a>(
    graph: &mut RenderGraph<'a>,
    scene: &'a GpuScene,
    pipelines: &'a IdPipelines,
    geometry: &SceneGeometry,
    depth: &ImageHandle,
    size: (u32, u32),
) -> ImageHandle {
    let mut ids = graph.create_image(
        "ids",
        TransientImage {
            format: ID_FORMAT,
            width: size.0,
            height: size.1,
        },
    );
    let mut pass = graph.add_pass("ids", PassKind::Raster);
    pass.color(&mut ids, LoadOp::Clear(ClearValue::Color([0.0; 4])));
    pass.depth_read_only(depth);
    read_geometry(&mut pass, geometry);
    let posed = geometry.posed.is_some();
    pass.execute(move |ctx| {
        let tables = [
            StaticDescriptor::buffer(
                ids_vert::FRAME,
                DescriptorKind::UniformBuffer,
                scene.frame.raw,
            ),
            StaticDescriptor::buffer(
                ids_vert::INSTANCES,
                DescriptorKind::StorageBuffer,
                scene.instances.raw,
            ),
            StaticDescriptor::buffer(
                ids_vert::BONES,
                DescriptorKind::StorageBuffer,
                scene.bone_ids.raw,
            ),
        ];
        ctx.bind_index_buffer_u32(scene.indices.raw);
        let mut bound: Option<*const Pipeline> = None;
        for d in scene.draws.iter().filter(|d| d.opaque()) {
            let Some(pipeline) = pipelines
                .pipelines
                .get(&(d.key.double_sided, d.key.mirrored))
            else {
                continue;
            };
            let (buffer, offset) = scene.vertex_source(d, posed);
            ctx.bind_vertex_buffer(buffer, 0);
            if bound != Some(pipeline as *const Pipeline) {
                ctx.bind_pipeline_with(pipeline, &tables)?;
                bound = Some(pipeline as *const Pipeline);
            }
            ctx.push_constants(pipeline, &push_constants(d))?;
            ctx.draw_indexed(d.index_count, d.first_index, offset);
        }
        Ok(())
    });
    ids
}
