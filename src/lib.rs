//! `sumi`: the facade over sumi's crates and the frame capture used by the `sumi` CLI.
#![warn(missing_docs)]

pub mod auto_look;
pub mod capture;
pub mod heap;
pub mod renderer;

pub use renderer::{Frame, FrameRequest, GBufferData, HostImage, Renderer};

pub use sumi_core as core;
pub use sumi_gbuffer as gbuffer;
pub use sumi_toon as toon;
