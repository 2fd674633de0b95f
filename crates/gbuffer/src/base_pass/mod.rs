//! The base pass: meshes and materials into the G-buffer, depth and stencil, plus the
//! eyebrow custom depth and the hair depth.

mod passes;
mod pipelines;

pub use passes::{
    add_base_passes, add_base_passes_with, add_depth_pass, add_depth_pass_into, push_constants,
    read_geometry, record_draws, DepthPass, DrawBinding, GBufferTargets, GBufferWrites,
};
pub use pipelines::{
    material_specialization, raster_state, scene_depth_format, vertex_input, BasePipelines,
    CUSTOM_DEPTH_FORMAT, DEPTH_FORMAT, FORWARD_DEPTH_FORMAT, MATERIAL_FEATURES_CONSTANT_ID,
    SLOT_BINDINGS, TABLE_BINDINGS,
};
