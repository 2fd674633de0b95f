//! Offline asset bakers for sumi.
//!
//! Four bakers, each a library API that a CLI (`sumi bake ...`) or a host tool can call:
//!
//! - [`face_map`]: builds the face shadow map (the "SDF threshold map" of feature 4) from a
//!   few hand-painted binary lit masks, one per light angle, by blending the signed distance
//!   fields of consecutive masks. The result is a 16-bit grayscale PNG whose value at each
//!   texel is the fraction of the light sweep at which that texel becomes lit.
//! - [`face_mesh`]: builds the same face shadow map from the face mesh itself (its normals
//!   bent towards an ellipsoid standing in for the head), with no hand-painted input.
//! - [`hair_band`]: builds the mask of the "angel ring" highlight band from the hair meshes.
//! - [`ramp`]: builds a toon ramp atlas (the ramp texture of feature 2) from a TOML file of
//!   named rows of colour stops, with hard steps or feathered transitions blended in linear
//!   light, plus a sidecar TOML listing the row names.
//!
//! [`edt`] holds the exact Euclidean distance transform the face-map baker is built on, and
//! [`mask`] the binary mask type it reads. Every function that writes a file writes it
//! atomically (a temporary file in the same folder, then a rename). `docs/bakers.md` describes
//! the conventions and the file formats for artists and shader authors.

#![warn(missing_docs)]

mod atomic;
pub mod edt;
mod error;
pub mod face_map;
pub mod face_mesh;
mod gutter;
pub mod hair_band;
mod head_mesh;
pub mod mask;
mod png;
pub mod ramp;
mod uv_raster;

pub use error::BakeError;
