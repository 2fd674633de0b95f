//! Helpers of the VRM tests: the shared VRM files, and a GLB re-packer that edits a file's
//! JSON chunk and frames it again (chunk lengths and 4-byte padding recomputed).
#![allow(dead_code)]

use serde_json::Value;
use std::path::{Path, PathBuf};

// Also reached through `scene_support` in the tests that use both helpers.
#[allow(clippy::duplicate_mod)]
#[path = "../glb_frame/mod.rs"]
mod glb_frame;

/// The VRM 0.x test avatar.
pub const GODETTE: &str = "vrm0/Godette_vrm_v4.vrm";
/// The VRM 1.0 test avatar.
pub const VRM1: &str = "vrm1/VRMC_materials_mtoon_UV_Animation_Test.vrm";
/// three-vrm's VRMC_vrm cube (a `.gltf` with three `.bin` files).
pub const CUBE: &str = "three-vrm/core/cube.gltf";

/// A GLB split into its JSON (parsed) and its BIN chunk.
pub struct Glb {
    /// The JSON chunk.
    pub json: Value,
    /// The BIN chunk (empty when absent).
    pub bin: Vec<u8>,
}

fn le32(bytes: &[u8], at: usize) -> usize {
    u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize
}

/// Reads and splits the GLB at `path`.
pub fn read_glb(path: &Path) -> Glb {
    let data = std::fs::read(path).unwrap();
    assert_eq!(&data[..4], b"glTF", "{} is a GLB", path.display());
    let json_len = le32(&data, 12);
    assert_eq!(le32(&data, 16), 0x4E4F_534A, "first chunk is JSON");
    let json = serde_json::from_slice(&data[20..20 + json_len]).unwrap();
    let mut bin = Vec::new();
    let next = 20 + json_len;
    if data.len() >= next + 8 && le32(&data, next + 4) == 0x004E_4942 {
        let len = le32(&data, next);
        bin = data[next + 8..next + 8 + len].to_vec();
    }
    Glb { json, bin }
}

/// Reads the GLB `source`, lets `edit` change its JSON, and writes it as `dir/name`.
pub fn mutate_glb(source: &Path, dir: &Path, name: &str, edit: impl FnOnce(&mut Value)) -> PathBuf {
    let mut glb = read_glb(source);
    edit(&mut glb.json);
    let path = dir.join(name);
    std::fs::write(&path, glb_frame::glb(&glb.json, &glb.bin)).unwrap();
    path
}

/// Copies the cube's `.gltf` with `edit` applied, and its `.bin` files, into `dir`. The
/// shared folder lacks the cube's `thumbnail.png`: an image file it names but does not have
/// is written as a 1x1 PNG.
pub fn mutate_cube(cube: &Path, dir: &Path, name: &str, edit: impl FnOnce(&mut Value)) -> PathBuf {
    let folder = cube.parent().unwrap();
    for entry in std::fs::read_dir(folder).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "bin") {
            std::fs::copy(&p, dir.join(p.file_name().unwrap())).unwrap();
        }
    }
    let mut json: Value = serde_json::from_slice(&std::fs::read(cube).unwrap()).unwrap();
    for image in json["images"].as_array().into_iter().flatten() {
        let Some(uri) = image["uri"].as_str() else {
            continue;
        };
        if !folder.join(uri).exists() {
            let png = image::RgbaImage::from_pixel(1, 1, image::Rgba([255, 255, 255, 255]));
            png.save(dir.join(uri)).unwrap();
        }
    }
    edit(&mut json);
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    path
}
