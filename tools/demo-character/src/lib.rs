//! The generator of sumi's demo character: a stylised anime-style bust, made entirely by
//! this crate's code and written as one GLB (`assets/demo.glb`).
//!
//! It exercises every toon feature on one model: a face with a nose and a pointed chin
//! shaded by a face shadow map baked with `sumi_bake::face_map` from lit masks made here,
//! eyes, eyebrows under a fringe of hair strands (hair model, highlight-band mask), a hair
//! cap, neck, shoulders and a uniform with a collar and a ribbon, ramps baked with
//! `sumi_bake::ramp`, shadow masks, AO, a lines mask; every material carries the
//! `SUMI_materials_toon` extension (see `docs/toon-materials.md`), the root carries the head
//! frame of the "Head" node, and the file places a portrait camera and a key / fill / rim
//! rig of `KHR_lights_punctual` directional lights.
//!
//! The output is deterministic: no hash-map order, no clock, no randomness beyond fixed
//! hashes, JSON written with keys in a fixed order and `f32` numbers in their shortest
//! round-trip form, and all elementary functions computed by [`math`] (not the platform's
//! libm). `docs/assets.md` describes the character, its maps and how to make your own.
//!
//! Coordinates: metres, +Y up, the character faces +Z, its right is -X; the head centre
//! is at [`head::HEAD_CENTER`] (0, 1.5, 0).

#![warn(missing_docs)]

pub mod body;
mod document;
pub mod gltf;
pub mod hair;
pub mod head;
pub mod math;
pub mod mesh;
pub mod textures;

pub use document::{
    build_with_stats, RigLight, Stats, CAMERA_POSITION, CAMERA_YFOV, HEAD_NAME, HEAD_NODE, LIGHTS,
};

/// The GLB bytes of the demo character (the content of `assets/demo.glb`).
pub fn build() -> anyhow::Result<Vec<u8>> {
    build_with_stats().map(|(bytes, _)| bytes)
}
