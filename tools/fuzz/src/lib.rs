//! sumi-fuzz: a structure-aware mutation fuzzer of `sumi_gbuffer::scene::load`.
//!
//! Seeds (shared test models, the demo model, small generated files and look files) are
//! parsed, mutated where their structure is (glTF JSON fields, GLB framing, BIN bytes,
//! embedded images, `data:` URIs, look-file keys), written to a scratch folder and loaded on
//! a worker thread under `catch_unwind`, with a watchdog for hangs and a counting allocator
//! for memory. See `docs/fuzzing.md`.

pub mod alloc;
pub mod bytes;
pub mod case;
pub mod mutate_glb;
pub mod mutate_image;
pub mod mutate_json;
pub mod mutate_toml;
pub mod report;
pub mod rng;
pub mod run;
pub mod seeds;
