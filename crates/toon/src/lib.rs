//! `sumi-toon`: the deferred toon lighting. A lighting pass decodes the G-buffer and lights
//! each pixel by its shading model (default lit GGX, toon body, face SDF, hair, rim) with
//! directional, point and spot lights and the main light's crisp shadow map. Every formula
//! has a Rust twin in [`twin`].
#![warn(missing_docs)]

#[macro_use]
extern crate sumi_core;

pub mod error;
pub mod forward;
pub mod gpu_types;
pub mod lighting_pass;
pub mod lights;
pub mod rig_variant;
mod shadow_cache;
pub mod twin;

/// The shaders of this crate, compiled from `glsl/toon` at build time.
pub mod shaders {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

pub use error::{Result, ToonError};
pub use forward::{
    add_forward_opaque_pass, add_forward_passes, ForwardInputs, ForwardOpaqueTargets,
    ForwardPipelines, ForwardTargets, NORMAL_TARGET,
};
pub use lighting_pass::{LightingVariant, ToonLighting, HDR_FORMAT};
pub use lights::{LightRig, RigLight, ShadowSettings};
