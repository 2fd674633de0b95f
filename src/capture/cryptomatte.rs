//! Cryptomatte (Psyop's open ID-matte standard, specification 1.2): per pixel the ids of
//! the names covering it, ranked by coverage, as float-encoded MurmurHash3 values paired
//! with their coverage in `<Layer>00.RGBA` and, when supersampled (a pixel then holds several
//! names), `<Layer>01.RGBA` (two ranks per RGBA), plus the
//! `cryptomatte/<key>/{name,hash,conversion,manifest}` header attributes that Nuke, Blender,
//! Houdini and Fusion read to pick mattes by name.

use super::Layer;
use std::collections::BTreeMap;
use sumi_gbuffer::scene::Scene;

/// The names Cryptomatte layers hash: materials by index, objects (the instance's node) by
/// `Scene::instances` index.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CryptoNames {
    /// Material names.
    pub materials: Vec<String>,
    /// Per instance, its node's name (`"node N"` when unnamed).
    pub objects: Vec<String>,
}

impl CryptoNames {
    /// The names of `scene`.
    pub fn of(scene: &Scene) -> CryptoNames {
        CryptoNames {
            materials: scene.materials.iter().map(|m| m.name.clone()).collect(),
            objects: scene
                .instances
                .iter()
                .map(|i| match scene.nodes.get(i.node) {
                    Some(n) if !n.name.is_empty() => n.name.clone(),
                    _ => format!("node {}", i.node),
                })
                .collect(),
        }
    }
}

/// The Cryptomatte layers (material, then object) and header attributes of an ID image of
/// `width` x `height` output pixels of `n` x `n` samples each (`ids` as
/// `sumi::Frame::ids`).
pub fn cryptomatte_layers(
    ids: &[[u32; 3]],
    names: &CryptoNames,
    width: usize,
    height: usize,
    n: usize,
) -> (Vec<Layer>, Vec<(String, String)>) {
    let mut layers = Vec::new();
    let mut attributes = Vec::new();
    let object_names: Vec<String> = {
        let mut unique: Vec<String> = names.objects.clone();
        unique.sort();
        unique.dedup();
        unique
    };
    let object_of: Vec<Option<usize>> = names
        .objects
        .iter()
        .map(|o| object_names.binary_search(o).ok())
        .collect();
    for (kind, word) in [(CryptoKind::Material, 2), (CryptoKind::Object, 0)] {
        let samples: Vec<u32> = ids
            .iter()
            .map(|p| {
                let name = p[word].checked_sub(1).and_then(|i| match kind {
                    CryptoKind::Material => Some(i as usize),
                    CryptoKind::Object => object_of.get(i as usize).copied().flatten(),
                });
                name.map_or(NO_NAME, |n| n as u32)
            })
            .collect();
        let list = match kind {
            CryptoKind::Material => &names.materials,
            CryptoKind::Object => &object_names,
        };
        let (l, a) = cryptomatte(kind, &samples, list, width, height, n);
        layers.extend(l);
        attributes.extend(a);
    }
    (layers, attributes)
}

/// MurmurHash3, x86 32-bit variant, of `bytes` with `seed`.
pub fn murmur3_32(bytes: &[u8], seed: u32) -> u32 {
    const C1: u32 = 0xcc9e_2d51;
    const C2: u32 = 0x1b87_3593;
    let mut h = seed;
    let mut chunks = bytes.chunks_exact(4);
    for c in &mut chunks {
        let mut k = u32::from_le_bytes([c[0], c[1], c[2], c[3]]);
        k = k.wrapping_mul(C1).rotate_left(15).wrapping_mul(C2);
        h ^= k;
        h = h.rotate_left(13).wrapping_mul(5).wrapping_add(0xe654_6b64);
    }
    let tail = chunks.remainder();
    if !tail.is_empty() {
        let mut k = 0u32;
        for (i, &b) in tail.iter().enumerate() {
            k |= u32::from(b) << (8 * i);
        }
        h ^= k.wrapping_mul(C1).rotate_left(15).wrapping_mul(C2);
    }
    h ^= bytes.len() as u32;
    h ^= h >> 16;
    h = h.wrapping_mul(0x85eb_ca6b);
    h ^= h >> 13;
    h = h.wrapping_mul(0xc2b2_ae35);
    h ^ (h >> 16)
}

/// A name's Cryptomatte id: its MurmurHash3 with the exponent's lowest bit flipped when the
/// exponent is all zeros or all ones, so the id read as a float is never a denormal, an
/// infinity or a NaN (the specification's `uint32_to_float32`).
pub fn name_id(name: &str) -> u32 {
    let h = murmur3_32(name.as_bytes(), 0);
    let exponent = (h >> 23) & 255;
    if exponent == 0 || exponent == 255 {
        h ^ (1 << 23)
    } else {
        h
    }
}

/// The float a Cryptomatte id is stored as.
pub fn id_float(id: u32) -> f32 {
    f32::from_bits(id)
}

/// The metadata key of a Cryptomatte layer: the first seven hex digits of its name's hash.
pub fn layer_key(layer: &str) -> String {
    format!("{:08x}", murmur3_32(layer.as_bytes(), 0))[..7].to_string()
}

/// A sample covered by no name.
pub const NO_NAME: u32 = u32::MAX;

/// Most (id, coverage) ranks written per layer (two when not supersampled).
pub const RANKS: usize = 4;

/// What a Cryptomatte layer tells apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CryptoKind {
    /// Materials: `CryptoMaterial`.
    Material,
    /// Objects (nodes): `CryptoObject`.
    Object,
}

impl CryptoKind {
    /// The layer's name.
    pub fn layer(self) -> &'static str {
        match self {
            CryptoKind::Material => "CryptoMaterial",
            CryptoKind::Object => "CryptoObject",
        }
    }

    /// The names of its RGBA levels (two ranks each).
    fn levels(self) -> [&'static str; RANKS / 2] {
        match self {
            CryptoKind::Material => ["CryptoMaterial00", "CryptoMaterial01"],
            CryptoKind::Object => ["CryptoObject00", "CryptoObject01"],
        }
    }
}

/// The channels of the Cryptomatte layer of `kind` for an output of `width` x `height`
/// pixels, each covering `n` x `n` samples of `samples` (row-major over `width * n` columns;
/// `None` for no name), and its header attributes. `names[i]` is the name of sample value
/// `i`.
pub fn cryptomatte(
    kind: CryptoKind,
    samples: &[u32],
    names: &[String],
    width: usize,
    height: usize,
    n: usize,
) -> (Vec<Layer>, Vec<(String, String)>) {
    let ids: Vec<u32> = names.iter().map(|s| name_id(s)).collect();
    // One sample a pixel can hold one name: the second level would be all zeros.
    let levels = if n > 1 { RANKS / 2 } else { 1 };
    let mut planes = vec![vec![0.0f32; width * height]; levels * 4];
    let weight = 1.0 / (n * n) as f32;
    let mut counts: Vec<(usize, u32)> = Vec::with_capacity(n * n);
    for y in 0..height {
        for x in 0..width {
            counts.clear();
            for sy in 0..n {
                for sx in 0..n {
                    let s = samples
                        .get((y * n + sy) * width * n + x * n + sx)
                        .map(|&i| i as usize);
                    if let Some(name) = s.filter(|&i| i < ids.len()) {
                        match counts.iter_mut().find(|(k, _)| *k == name) {
                            Some((_, c)) => *c += 1,
                            None => counts.push((name, 1)),
                        }
                    }
                }
            }
            counts.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
            for (rank, &(name, count)) in counts.iter().take(levels * 2).enumerate() {
                planes[rank * 2][y * width + x] = id_float(ids[name]);
                planes[rank * 2 + 1][y * width + x] = count as f32 * weight;
            }
        }
    }
    let mut planes = planes.into_iter();
    let layers = kind
        .levels()
        .into_iter()
        .take(levels)
        .map(|name| Layer {
            name,
            channels: ["R", "G", "B", "A"]
                .into_iter()
                .map(|c| (c, planes.next().unwrap_or_default()))
                .collect(),
        })
        .collect();
    let layer = kind.layer();
    let manifest: BTreeMap<&str, String> = names
        .iter()
        .zip(&ids)
        .map(|(n, id)| (n.as_str(), format!("{id:08x}")))
        .collect();
    let key = layer_key(layer);
    let attributes = vec![
        (
            format!("cryptomatte/{key}/conversion"),
            "uint32_to_float32".into(),
        ),
        (format!("cryptomatte/{key}/hash"), "MurmurHash3_32".into()),
        (
            format!("cryptomatte/{key}/manifest"),
            serde_json::to_string(&manifest).unwrap_or_default(),
        ),
        (format!("cryptomatte/{key}/name"), layer.to_string()),
    ];
    (layers, attributes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn murmur3_matches_the_reference_vectors() {
        assert_eq!(murmur3_32(b"", 0), 0);
        assert_eq!(murmur3_32(b"", 1), 0x514e_28b7);
        assert_eq!(murmur3_32(b"hello", 0), 0x248b_fa47);
        assert_eq!(
            murmur3_32(b"The quick brown fox jumps over the lazy dog", 0),
            0x2e4f_f723
        );
    }

    #[test]
    fn ids_are_never_denormal_infinite_or_nan() {
        for name in (0..20_000).map(|i| format!("object {i}")) {
            let f = id_float(name_id(&name));
            assert!(f.is_finite() && (f == 0.0 || f.is_normal()), "{name}: {f}");
        }
    }

    #[test]
    fn coverage_ranks_split_a_pixel_between_names() {
        // One output pixel of 2x2 samples: three of "a", one of "b".
        let names = vec!["a".to_string(), "b".to_string()];
        let samples = [0, 0, 1, 0];
        let (layers, attributes) = cryptomatte(CryptoKind::Object, &samples, &names, 1, 1, 2);
        let get = |l: usize, c: usize| layers[l].channels[c].1[0];
        assert_eq!(get(0, 0).to_bits(), name_id("a"));
        assert_eq!(get(0, 1), 0.75);
        assert_eq!(get(0, 2).to_bits(), name_id("b"));
        assert_eq!(get(0, 3), 0.25);
        assert_eq!(get(1, 1), 0.0);
        assert_eq!(attributes.len(), 4);
        assert!(attributes[2]
            .1
            .contains(&format!("\"a\":\"{:08x}\"", name_id("a"))));
    }
}
