//! The deform compute pass in the render graph, and the geometry handle every drawing pass
//! declares it reads.

use super::GpuDeform;
use crate::error::Result;
use crate::shaders::{self, deform_comp as d};
use crate::upload::GpuScene;
use sumi_core::graph::{BufferHandle, PassKind, RenderGraph};
use sumi_core::vk;
use sumi_core::{BindingDecl, DescriptorKind, Device, Pipeline};

/// The deform pass's compute pipeline.
pub struct DeformPipeline {
    /// The pipeline.
    pub pipeline: Pipeline,
}

impl DeformPipeline {
    /// Creates the pipeline.
    pub fn new(device: &Device) -> Result<DeformPipeline> {
        let decls: Vec<BindingDecl> = [
            d::REST,
            d::POSED,
            d::INFLUENCES,
            d::MORPH_OFFSETS,
            d::MORPH_ENTRIES,
            d::JOINTS,
            d::WEIGHTS,
        ]
        .into_iter()
        .map(|b| BindingDecl::new(b, DescriptorKind::StorageBuffer))
        .collect();
        Ok(DeformPipeline {
            pipeline: Pipeline::compute(device, "deform", &shaders::DEFORM_COMP, &decls, &[])?,
        })
    }
}

/// What the drawing passes of one frame read as geometry: the scene's rest vertices, and the
/// posed vertices the deform pass wrote this frame (when the scene deforms).
pub struct SceneGeometry {
    /// The posed vertex buffer, as this frame's graph knows it.
    pub posed: Option<BufferHandle>,
}

impl SceneGeometry {
    /// Geometry that never deforms (a scene without skins and morph targets).
    pub const REST: SceneGeometry = SceneGeometry { posed: None };
}

/// Adds the deform pass of `scene` (skinning and morphing its deformed instances into the
/// posed vertex buffer) and returns the geometry the drawing passes bind. Nothing is added
/// when the scene does not deform.
pub fn add_deform_pass<'a>(
    graph: &mut RenderGraph<'a>,
    scene: &'a GpuScene,
    pipeline: Option<&'a DeformPipeline>,
) -> SceneGeometry {
    let (Some(deform), Some(pipeline)) = (scene.deform.as_ref(), pipeline) else {
        return SceneGeometry::REST;
    };
    let GpuDeform {
        posed,
        influences,
        morph_offsets,
        morph_entries,
        joints,
        weights,
        ..
    } = deform;
    let mut handle = graph.import_buffer("posed vertices", posed.raw, posed.desc.size);
    let mut pass = graph.add_pass("deform", PassKind::Compute);
    pass.bind_storage_buffer_write(d::POSED, &mut handle);
    let storage = DescriptorKind::StorageBuffer;
    pass.bind_static_buffer(d::REST, storage, scene.vertices.raw, 0, vk::WHOLE_SIZE);
    pass.bind_static_buffer(d::INFLUENCES, storage, influences.raw, 0, vk::WHOLE_SIZE);
    pass.bind_static_buffer(
        d::MORPH_OFFSETS,
        storage,
        morph_offsets.raw,
        0,
        vk::WHOLE_SIZE,
    );
    pass.bind_static_buffer(
        d::MORPH_ENTRIES,
        storage,
        morph_entries.raw,
        0,
        vk::WHOLE_SIZE,
    );
    pass.bind_static_buffer(d::JOINTS, storage, joints.raw, 0, vk::WHOLE_SIZE);
    pass.bind_static_buffer(d::WEIGHTS, storage, weights.raw, 0, vk::WHOLE_SIZE);
    let jobs: Vec<_> = deform.layout.instances.iter().map(|i| i.job).collect();
    pass.execute(move |ctx| {
        ctx.bind_pipeline(&pipeline.pipeline)?;
        for job in &jobs {
            ctx.push_constants(&pipeline.pipeline, &job.bytes())?;
            ctx.dispatch_2d(job.count, 1, [64, 1]);
        }
        Ok(())
    });
    SceneGeometry {
        posed: Some(handle),
    }
}
