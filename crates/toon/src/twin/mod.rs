//! Rust twins (glam) of every lighting formula in `glsl/include/toon_*.glsl` and of the
//! forward passes (`glsl/toon/forward.frag`, `outline.vert`). They are the
//! reference of the GPU tests: a lit G-buffer read back must match them pixel by pixel.

pub mod brdf;
pub mod forward;
pub mod lights;
pub mod mtoon;
pub mod shade;

pub use brdf::*;
pub use lights::{light_direction_attenuation, shadow_visibility, ShadowMapView};
pub use shade::{shade_pixel, toon_value, LightingInputs};
