//! The forward passes inside the deferred frame, drawn into the lit HDR image after the
//! lighting pass and before the post passes (`docs/forward.md`):
//! - **hull outlines**: MToon's inverted-hull outline of every opaque material that has one;
//! - **transparent**: BLEND materials, lit with the lighting pass's functions, by render
//!   queue then back to front, premultiplied over the lit image, each followed by its own
//!   hull outline when it has one.

mod passes;
mod pipelines;

pub use passes::{
    add_forward_opaque_pass, add_forward_passes, ForwardInputs, ForwardOpaqueTargets,
    ForwardTargets,
};
pub use pipelines::{ForwardKey, ForwardPipelines, NORMAL_TARGET};
