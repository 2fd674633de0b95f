//! `sumi-gbuffer`: the G-buffer layout and shading-model encoding, one source of truth for
//! Rust and GLSL (the GLSL header is generated from [`layout`] at build time).
#![warn(missing_docs)]

#[macro_use]
extern crate sumi_core;

use sumi_core::gpu_struct;

pub mod base_pass;
pub mod camera;
pub mod debug_view;
pub mod deform;
pub mod encoding;
pub mod error;
pub mod gpu_types;
pub mod id_pass;
pub mod inspect;
pub mod layout;
pub mod normal;
pub mod pack;
pub mod scene;
pub mod upload;

#[doc(hidden)]
pub mod glsl_gen;

/// The shaders of this crate, compiled from `glsl/gbuffer` at build time.
pub mod shaders {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}

pub use encoding::{GBuffer, ShadingModel};
pub use pack::{pack, target_format, unpack, FieldValues, Texels};
