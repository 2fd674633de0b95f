//! An input: a seed plus 1–4 mutations, each with its own sub-seed, so that an input is
//! rebuilt exactly from (seed, mutations) and a mutation can be dropped when minimising.

use crate::bytes::{base64_decode, base64_encode, frame_glb};
use crate::mutate_glb::{mutate_bin, mutate_framing, mutate_text};
use crate::mutate_image::mutate_image;
use crate::mutate_json as mj;
use crate::rng::Rng;
use crate::seeds::{Body, Seed};
use serde_json::{json, Value};

/// What a mutation changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// Any JSON value (boundary numbers, type swaps, deleted keys, arrays).
    Json,
    /// An index, count, offset or enum field.
    Targeted,
    /// A field under VRM, VRMC_vrm, MToon, toon, light or transform extensions.
    Extension,
    /// The node hierarchy (cycles, shared children, deep chains).
    Hierarchy,
    /// A `data:` URI or other URI.
    DataUri,
    /// BIN chunk / `.bin` bytes.
    Bin,
    /// Embedded, `data:` or sidecar image bytes.
    Image,
    /// GLB framing (or `.gltf` text for `.gltf` seeds).
    Framing,
    /// Look file keys and values.
    Toml,
    /// Look file text.
    TomlText,
    /// An array (JSON) or `[[heads]]`/`[[materials]]` (look) repeated thousands of times.
    Inflate,
}

impl Kind {
    /// The order in which kinds apply: JSON first, then bytes, then the file framing.
    fn stage(self) -> u8 {
        match self {
            Kind::Json | Kind::Targeted | Kind::Extension | Kind::Hierarchy | Kind::DataUri => 0,
            Kind::Inflate => 0,
            Kind::Bin | Kind::Image | Kind::Toml => 1,
            Kind::Framing | Kind::TomlText => 2,
        }
    }

    /// A short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Json => "json",
            Kind::Targeted => "targeted",
            Kind::Extension => "extension",
            Kind::Hierarchy => "hierarchy",
            Kind::DataUri => "uri",
            Kind::Bin => "bin",
            Kind::Image => "image",
            Kind::Framing => "framing",
            Kind::Toml => "toml",
            Kind::TomlText => "toml-text",
            Kind::Inflate => "inflate",
        }
    }
}

/// One mutation: its kind and the seed of its own generator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mutation {
    /// What it changes.
    pub kind: Kind,
    /// Its generator's seed.
    pub seed: u64,
}

/// An input to run: seed index and mutations.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Case {
    /// Index into the seed list.
    pub seed: usize,
    /// The mutations, applied in stage order (stable).
    pub mutations: Vec<Mutation>,
}

/// The files of an input, ready to be written.
#[derive(Debug, Clone)]
pub struct Files {
    /// The file to load (relative name).
    pub main: String,
    /// Every file, main included (relative name, bytes).
    pub files: Vec<(String, Vec<u8>)>,
    /// Whether `main` is a look file (applied to the demo model).
    pub look: bool,
}

/// Picks a seed and 1–4 mutations suited to it.
pub fn plan(rng: &mut Rng, seeds: &[Seed]) -> Case {
    let seed = rng.below(seeds.len());
    let kinds: &[(Kind, usize)] = match &seeds[seed].body {
        Body::Model { .. } => &[
            (Kind::Json, 8),
            (Kind::Targeted, 12),
            (Kind::Extension, 6),
            (Kind::Hierarchy, 2),
            (Kind::DataUri, 2),
            (Kind::Bin, 4),
            (Kind::Image, 4),
            (Kind::Framing, 2),
            (Kind::Inflate, 1),
        ],
        // Inflation is rare: its inputs are megabytes and slow to write and parse.
        Body::Look { .. } => &[(Kind::Toml, 24), (Kind::TomlText, 4), (Kind::Inflate, 1)],
    };
    let total: usize = kinds.iter().map(|k| k.1).sum();
    let count = rng.range(1, 4);
    let mutations = (0..count)
        .map(|_| {
            let mut r = rng.below(total);
            let kind = kinds
                .iter()
                .find(|(_, w)| {
                    if r < *w {
                        true
                    } else {
                        r -= w;
                        false
                    }
                })
                .map_or(Kind::Json, |k| k.0);
            Mutation {
                kind,
                seed: rng.fork(),
            }
        })
        .collect();
    Case { seed, mutations }
}

/// Where an image of a model lives.
enum ImageSlot {
    Sidecar(usize),
    BinView {
        start: usize,
        len: usize,
        image: usize,
    },
    DataUri(usize),
}

fn image_slots(json: &Value, bin: Option<&[u8]>, sidecars: &[(String, Vec<u8>)]) -> Vec<ImageSlot> {
    let mut out: Vec<ImageSlot> = sidecars
        .iter()
        .enumerate()
        .filter(|(_, (n, _))| {
            [".png", ".jpg", ".jpeg"]
                .iter()
                .any(|e| n.to_ascii_lowercase().ends_with(e))
        })
        .map(|(i, _)| ImageSlot::Sidecar(i))
        .collect();
    for (i, image) in json["images"].as_array().into_iter().flatten().enumerate() {
        if image["uri"]
            .as_str()
            .is_some_and(|u| u.starts_with("data:"))
        {
            out.push(ImageSlot::DataUri(i));
        } else if let Some(view) = image["bufferView"].as_u64() {
            let v = &json["bufferViews"][view as usize];
            let (start, len) = (
                v["byteOffset"].as_u64().unwrap_or(0),
                v["byteLength"].as_u64().unwrap_or(0),
            );
            let fits = bin.is_some_and(|b| start.saturating_add(len) <= b.len() as u64);
            if fits && v["buffer"].as_u64() == Some(0) {
                out.push(ImageSlot::BinView {
                    start: start as usize,
                    len: len as usize,
                    image: i,
                });
            }
        }
    }
    out
}

fn mutate_model_image(
    rng: &mut Rng,
    json: &mut Value,
    bin: &mut Option<Vec<u8>>,
    sidecars: &mut [(String, Vec<u8>)],
) {
    let slots = image_slots(json, bin.as_deref(), sidecars);
    if slots.is_empty() {
        return;
    }
    match &slots[rng.below(slots.len())] {
        ImageSlot::Sidecar(i) => mutate_image(rng, &mut sidecars[*i].1),
        ImageSlot::BinView { start, len, image } => {
            let Some(bin) = bin.as_mut() else { return };
            let mut bytes = bin[*start..start + len].to_vec();
            mutate_image(rng, &mut bytes);
            let n = bytes.len().min(*len);
            bin[*start..start + n].copy_from_slice(&bytes[..n]);
            if n < *len {
                let view = json["images"][*image]["bufferView"].as_u64().unwrap_or(0) as usize;
                json["bufferViews"][view]["byteLength"] = json!(n);
            }
        }
        ImageSlot::DataUri(i) => {
            let uri = json["images"][*i]["uri"]
                .as_str()
                .unwrap_or_default()
                .to_string();
            if let Some((header, payload)) = uri.split_once(',') {
                if let Some(mut bytes) = base64_decode(payload) {
                    mutate_image(rng, &mut bytes);
                    json["images"][*i]["uri"] =
                        json!(format!("{header},{}", base64_encode(&bytes)));
                }
            }
        }
    }
}

/// Builds the files of `case` from `seeds`.
pub fn build(seeds: &[Seed], case: &Case) -> Files {
    let mut order = case.mutations.clone();
    order.sort_by_key(|m| m.kind.stage());
    match &seeds[case.seed].body {
        Body::Model {
            json,
            bin,
            glb,
            sidecars,
        } => {
            let (mut json, mut bin, mut sidecars) = (json.clone(), bin.clone(), sidecars.clone());
            let mut framing = Vec::new();
            for m in &order {
                let rng = &mut Rng::new(m.seed);
                match m.kind {
                    Kind::Json => mj::mutate_generic(rng, &mut json),
                    Kind::Targeted => mj::mutate_targeted(rng, &mut json),
                    Kind::Extension => mj::mutate_extension(rng, &mut json),
                    Kind::Hierarchy => mj::mutate_hierarchy(rng, &mut json),
                    Kind::DataUri => mj::mutate_data_uri(rng, &mut json),
                    Kind::Inflate => mj::mutate_inflate(rng, &mut json),
                    Kind::Bin => {
                        let target = if *glb {
                            bin.as_mut()
                        } else {
                            sidecars
                                .iter_mut()
                                .find(|(n, _)| n.ends_with(".bin"))
                                .map(|s| &mut s.1)
                        };
                        if let Some(b) = target {
                            mutate_bin(rng, &json, b);
                        }
                    }
                    Kind::Image => mutate_model_image(rng, &mut json, &mut bin, &mut sidecars),
                    Kind::Framing | Kind::Toml | Kind::TomlText => framing.push(m.seed),
                }
            }
            let text = serde_json::to_vec(&json).expect("JSON in memory");
            let (main, mut bytes) = if *glb {
                ("input.glb", frame_glb(&text, bin.as_deref()))
            } else {
                ("input.gltf", text)
            };
            for seed in framing {
                let rng = &mut Rng::new(seed);
                if *glb {
                    mutate_framing(rng, &mut bytes);
                } else {
                    mutate_text(rng, &mut bytes);
                }
            }
            sidecars.insert(0, (main.to_string(), bytes));
            Files {
                main: main.into(),
                files: sidecars,
                look: false,
            }
        }
        Body::Look { text, sidecars } => {
            let mut text = text.clone().into_bytes();
            for m in &order {
                let rng = &mut Rng::new(m.seed);
                match m.kind {
                    Kind::TomlText => mutate_text(rng, &mut text),
                    Kind::Inflate => {
                        let s = String::from_utf8_lossy(&text).into_owned();
                        text = crate::mutate_toml::inflate_look(rng, &s).into_bytes();
                    }
                    _ => {
                        let s = String::from_utf8_lossy(&text).into_owned();
                        text = crate::mutate_toml::mutate_look(rng, &s).into_bytes();
                    }
                }
            }
            let mut files = sidecars.clone();
            files.insert(0, ("look.toml".to_string(), text));
            Files {
                main: "look.toml".into(),
                files,
                look: true,
            }
        }
    }
}

/// `"seed-name [kind,kind]"`, for reports.
pub fn describe(seeds: &[Seed], case: &Case) -> String {
    let kinds: Vec<&str> = case.mutations.iter().map(|m| m.kind.name()).collect();
    format!("{} [{}]", seeds[case.seed].name, kinds.join(","))
}
