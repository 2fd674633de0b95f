//! Helpers of the scene loader tests: temp folders, a tiny glTF builder, GLB framing, the
//! shared assets folder.
#![allow(dead_code)]

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

#[path = "../glb_frame/mod.rs"]
mod glb_frame;
#[allow(unused_imports)] // not every test file frames GLBs
pub use glb_frame::glb;

/// A temp folder removed on drop.
pub struct TempDir(PathBuf);

impl TempDir {
    /// A new empty folder named after `tag`.
    pub fn new(tag: &str) -> TempDir {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("sumi-scene-{}-{n}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.0
    }

    /// Writes `bytes` to `name` in the folder (creating subfolders) and returns its path.
    pub fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let path = self.0.join(name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).unwrap();
        }
        std::fs::write(&path, bytes).unwrap();
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The shared third-party assets folder, or `None` (with a message) when it is absent.
pub fn shared_assets() -> Option<PathBuf> {
    let dir = std::env::var_os("SUMI_SHARED_ASSETS")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../..")
                .join("../shared/assets")
        });
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "skipping: shared assets folder {} not found (set SUMI_SHARED_ASSETS)",
            dir.display()
        );
        None
    }
}

/// Standard base64 with padding.
pub fn base64(data: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in data.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A small PNG of `w` x `h` texels of one colour.
pub fn png(w: u32, h: u32, rgba: [u8; 4]) -> Vec<u8> {
    let img = image::RgbaImage::from_pixel(w, h, image::Rgba(rgba));
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

/// CRC-32 (IEEE), for hand-made PNG chunks.
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &byte in data {
        crc ^= u32::from(byte);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A PNG (signature, IHDR, empty IDAT, IEND) that claims `w` x `h` texels and has no data.
pub fn png_header(w: u32, h: u32) -> Vec<u8> {
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(w.to_be_bytes());
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    for chunk in [ihdr, b"IDAT".to_vec(), b"IEND".to_vec()] {
        out.extend((chunk.len() as u32 - 4).to_be_bytes());
        out.extend(&chunk);
        out.extend(crc32(&chunk).to_be_bytes());
    }
    out
}

/// Binary data with accessors, built up piece by piece.
#[derive(Default)]
pub struct Builder {
    pub bin: Vec<u8>,
    pub views: Vec<Value>,
    pub accessors: Vec<Value>,
}

impl Builder {
    /// A buffer view of `bytes` (4-byte aligned in the buffer).
    pub fn view(&mut self, bytes: &[u8]) -> usize {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        self.views.push(json!({
            "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()
        }));
        self.bin.extend(bytes);
        self.views.len() - 1
    }

    /// A FLOAT accessor of `dims` components per element.
    pub fn floats(&mut self, values: &[f32], dims: usize) -> usize {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes);
        let ty = ["SCALAR", "VEC2", "VEC3", "VEC4"][dims - 1];
        let count = values.len() / dims;
        let mut a = json!({
            "bufferView": view, "componentType": 5126, "count": count, "type": ty
        });
        if dims == 3 {
            let (mut min, mut max) = ([f32::MAX; 3], [f32::MIN; 3]);
            for p in values.chunks(3) {
                for k in 0..3 {
                    min[k] = min[k].min(p[k]);
                    max[k] = max[k].max(p[k]);
                }
            }
            a["min"] = json!(min);
            a["max"] = json!(max);
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    /// An accessor over `bytes` with any component type, type and normalisation.
    pub fn raw(
        &mut self,
        bytes: &[u8],
        component: u32,
        count: usize,
        ty: &str,
        normalized: bool,
    ) -> usize {
        let view = self.view(bytes);
        self.accessors.push(json!({
            "bufferView": view, "componentType": component, "count": count, "type": ty,
            "normalized": normalized
        }));
        self.accessors.len() - 1
    }

    /// An index accessor of the given component type (5121, 5123, 5125).
    pub fn indices(&mut self, values: &[u32], component: u32) -> usize {
        let bytes: Vec<u8> = match component {
            5121 => values.iter().map(|&v| v as u8).collect(),
            5123 => values
                .iter()
                .flat_map(|&v| (v as u16).to_le_bytes())
                .collect(),
            _ => values.iter().flat_map(|v| v.to_le_bytes()).collect(),
        };
        let view = self.view(&bytes);
        self.accessors.push(json!({
            "bufferView": view, "componentType": component, "count": values.len(),
            "type": "SCALAR"
        }));
        self.accessors.len() - 1
    }

    /// The `buffers`, `bufferViews` and `accessors` of a document whose buffer is a
    /// `data:` URI, merged into `doc`.
    pub fn embed(&self, mut doc: Value) -> Value {
        doc["buffers"] = json!([{
            "byteLength": self.bin.len(),
            "uri": format!("data:application/octet-stream;base64,{}", base64(&self.bin))
        }]);
        doc["bufferViews"] = json!(self.views);
        doc["accessors"] = json!(self.accessors);
        if doc.get("asset").is_none() {
            doc["asset"] = json!({"version": "2.0"});
        }
        doc
    }
}

/// A unit quad (two triangles, z = 0) with positions, normals and UVs: returns the
/// builder and the primitive's `attributes` and `indices` accessor indices.
pub fn quad(b: &mut Builder) -> (Value, usize) {
    let pos = b.floats(
        &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0],
        3,
    );
    let nrm = b.floats(&[0.0, 0.0, 1.0].repeat(4), 3);
    let uv = b.floats(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0], 2);
    let idx = b.indices(&[0, 1, 2, 0, 2, 3], 5123);
    (
        json!({"POSITION": pos, "NORMAL": nrm, "TEXCOORD_0": uv}),
        idx,
    )
}

/// A one-quad document with `primitive` fields merged over a default primitive.
pub fn one_quad(extra: Value) -> Value {
    let mut b = Builder::default();
    let (attributes, indices) = quad(&mut b);
    let mut primitive = json!({"attributes": attributes, "indices": indices});
    if let Value::Object(extra) = extra {
        for (k, v) in extra {
            primitive[k] = v;
        }
    }
    b.embed(json!({
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [primitive]}]
    }))
}

/// Writes `doc` as `name` in `dir`.
pub fn write_json(dir: &TempDir, name: &str, doc: &Value) -> PathBuf {
    dir.write(name, serde_json::to_vec_pretty(doc).unwrap())
}

/// Asserts `result` is an error whose message names `file` and contains every keyword
/// (case-insensitive), and returns the message.
pub fn expect_error<T>(
    result: Result<T, sumi_gbuffer::scene::SceneError>,
    file: &str,
    keywords: &[&str],
) -> String {
    let message = match result {
        Ok(_) => panic!("expected an error naming {file} with {keywords:?}, but it loaded"),
        Err(e) => e.to_string(),
    };
    assert!(
        message.contains(file),
        "error does not name {file:?}: {message}"
    );
    let lower = message.to_lowercase();
    for k in keywords {
        assert!(
            lower.contains(&k.to_lowercase()),
            "error lacks {k:?}: {message}"
        );
    }
    message
}
