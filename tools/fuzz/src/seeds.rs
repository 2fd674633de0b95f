//! Seeds: shared test models, the demo model, small generated models (embedded PNG/JPEG
//! images, `data:` URIs, a sparse accessor, a VRM 1.0 humanoid) and look files for the demo
//! model. Seeds are parsed once; every input is a mutated copy of one.

use crate::bytes::{base64_encode, frame_glb, split_glb};
use serde_json::{json, Value};
use std::io::Cursor;
use std::path::Path;

/// What a seed is made of.
#[derive(Debug, Clone)]
pub enum Body {
    /// A glTF model: its JSON, its GLB BIN chunk, whether it is GLB, and the files its URIs
    /// name (relative path, bytes).
    Model {
        /// The glTF JSON.
        json: Value,
        /// The GLB BIN chunk.
        bin: Option<Vec<u8>>,
        /// Whether the model is written as GLB (else `.gltf`).
        glb: bool,
        /// Files next to the model.
        sidecars: Vec<(String, Vec<u8>)>,
    },
    /// A look file (TOML) for the demo model, with the images it names.
    Look {
        /// The TOML text.
        text: String,
        /// Files next to the look file.
        sidecars: Vec<(String, Vec<u8>)>,
    },
}

/// One seed.
#[derive(Debug, Clone)]
pub struct Seed {
    /// A short name for reports.
    pub name: String,
    /// Its content.
    pub body: Body,
}

/// A PNG of `w`x`h` texels of one colour.
pub fn png(w: u32, h: u32, rgba: [u8; 4]) -> Vec<u8> {
    let img = image::RgbaImage::from_pixel(w, h, image::Rgba(rgba));
    let mut out = Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .expect("PNG encoding in memory");
    out.into_inner()
}

/// A JPEG of `w`x`h` texels with a gradient.
pub fn jpeg(w: u32, h: u32) -> Vec<u8> {
    let img = image::RgbImage::from_fn(w, h, |x, y| {
        image::Rgb([(x * 16) as u8, (y * 16) as u8, 90])
    });
    let mut out = Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Jpeg)
        .expect("JPEG encoding in memory");
    out.into_inner()
}

/// Builds a BIN buffer with 4-byte aligned buffer views.
#[derive(Default)]
struct Bin {
    bytes: Vec<u8>,
    views: Vec<Value>,
}

impl Bin {
    fn view(&mut self, data: &[u8], stride: Option<usize>) -> usize {
        while self.bytes.len() % 4 != 0 {
            self.bytes.push(0);
        }
        let mut view =
            json!({"buffer": 0, "byteOffset": self.bytes.len(), "byteLength": data.len()});
        if let Some(s) = stride {
            view["byteStride"] = json!(s);
        }
        self.bytes.extend(data);
        self.views.push(view);
        self.views.len() - 1
    }

    fn floats(&mut self, values: &[f32]) -> usize {
        let data: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        self.view(&data, None)
    }
}

/// A small model with every loader path a seed can reach cheaply: two primitives (indexed
/// and not), normals, UVs, colours, a sparse accessor, a texture per image, a camera, a
/// light, a node hierarchy and a toon material with a head.
fn generated_model(embed_images: bool) -> (Value, Vec<u8>) {
    let mut bin = Bin::default();
    let pos = bin.floats(&[0., 0., 0., 1., 0., 0., 0., 1., 0., 1., 1., 0.]);
    let nrm = bin.floats(&[0., 0., 1., 0., 0., 1., 0., 0., 1., 0., 0., 1.]);
    let uv = bin.floats(&[0., 0., 1., 0., 0., 1., 1., 1.]);
    let col = bin.view(
        &[
            255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
        ],
        None,
    );
    let idx: Vec<u8> = [0u16, 1, 2, 2, 1, 3]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let idx = bin.view(&idx, None);
    let sparse_idx = bin.view(&[1, 0, 0, 0], None);
    let sparse_val = bin.floats(&[0.5, 0.5, 0.0]);
    let png_bytes = png(4, 4, [200, 120, 90, 255]);
    let jpg_bytes = jpeg(8, 8);
    let images = if embed_images {
        let a = bin.view(&png_bytes, None);
        let b = bin.view(&jpg_bytes, None);
        json!([
            {"bufferView": a, "mimeType": "image/png", "name": "skin"},
            {"bufferView": b, "mimeType": "image/jpeg"}
        ])
    } else {
        json!([
            {"uri": format!("data:image/png;base64,{}", base64_encode(&png_bytes))},
            {"uri": format!("data:image/jpeg;base64,{}", base64_encode(&jpg_bytes))}
        ])
    };
    let doc = json!({
        "asset": {"version": "2.0", "generator": "sumi-fuzz"},
        "extensionsUsed": ["KHR_lights_punctual", "KHR_texture_transform", "SUMI_materials_toon"],
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"name": "Root", "children": [1, 2, 3], "translation": [0, 1, 0]},
            {"name": "Head", "mesh": 0, "rotation": [0, 0, 0, 1], "scale": [1, 1, 1]},
            {"name": "Cam", "camera": 0, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,5,1]},
            {"name": "Lamp", "children": [4], "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"name": "Leaf", "mesh": 1}
        ],
        "meshes": [
            {"name": "Quad", "primitives": [{
                "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "COLOR_0": 3},
                "indices": 4, "material": 0
            }]},
            {"primitives": [{"attributes": {"POSITION": 5, "TEXCOORD_1": 2}, "mode": 5, "material": 1}]}
        ],
        "accessors": [
            {"bufferView": pos, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": nrm, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": uv, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": col, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC4"},
            {"bufferView": idx, "componentType": 5123, "count": 6, "type": "SCALAR"},
            {"bufferView": pos, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0],
             "sparse": {"count": 1,
                        "indices": {"bufferView": sparse_idx, "componentType": 5125},
                        "values": {"bufferView": sparse_val}}}
        ],
        "bufferViews": bin.views,
        "buffers": [{"byteLength": bin.bytes.len()}],
        "images": images,
        "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 33071, "wrapT": 10497}],
        "textures": [{"source": 0, "sampler": 0}, {"source": 1}],
        "materials": [
            {"name": "Face", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0,
                "extensions": {"KHR_texture_transform": {"scale": [2, 2], "texCoord": 1}}}},
             "normalTexture": {"index": 1}, "alphaMode": "MASK", "alphaCutoff": 0.3,
             "extensions": {"SUMI_materials_toon": {"model": "face", "head": "head",
                "faceShadowMap": {"index": 1}, "ramp": {"index": 0, "row": 0, "rows": 2},
                "rimColor": [1, 0.8, 0.7], "outlineWidth": 1.5}}},
            {"name": "Hair", "emissiveFactor": [0.1, 0, 0], "doubleSided": true,
             "extensions": {"SUMI_materials_toon": {"model": "hair", "highlightEdges": [0.4, 0.6]}}}
        ],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100, "aspectRatio": 1.5}}],
        "extensions": {
            "KHR_lights_punctual": {"lights": [{"type": "spot", "color": [1, 1, 1], "intensity": 3,
                "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}}]},
            "SUMI_materials_toon": {"heads": [{"name": "head", "node": 1, "front": [0, 0, 1]}]}
        }
    });
    let mut bytes = bin.bytes;
    while bytes.len() % 4 != 0 {
        bytes.push(0);
    }
    let mut doc = doc;
    doc["buffers"][0]["byteLength"] = json!(bytes.len());
    (doc, bytes)
}

/// A tiny VRM 1.0 (`VRMC_vrm`) humanoid with MToon materials and expressions.
fn generated_vrm1() -> (Value, Vec<u8>) {
    let (mut doc, bin) = generated_model(true);
    let bones = [
        "hips",
        "spine",
        "chest",
        "neck",
        "head",
        "leftUpperLeg",
        "leftLowerLeg",
        "leftFoot",
        "rightUpperLeg",
        "rightLowerLeg",
        "rightFoot",
        "leftUpperArm",
        "leftLowerArm",
        "leftHand",
        "rightUpperArm",
        "rightLowerArm",
        "rightHand",
    ];
    let first = doc["nodes"].as_array().map_or(0, Vec::len);
    let mut human = serde_json::Map::new();
    for (k, bone) in bones.iter().enumerate() {
        let children = if k + 1 < bones.len() {
            json!([first + k + 1])
        } else {
            json!([])
        };
        doc["nodes"]
            .as_array_mut()
            .expect("nodes")
            .push(json!({"name": bone, "children": children, "translation": [0, 0.1, 0]}));
        human.insert((*bone).into(), json!({"node": first + k}));
    }
    doc["nodes"][0]["children"]
        .as_array_mut()
        .expect("children")
        .push(json!(first));
    doc["meshes"][0]["primitives"][0]["targets"] = json!([{"POSITION": 0}]);
    doc["extensionsUsed"] = json!(["VRMC_vrm", "VRMC_materials_mtoon", "KHR_texture_transform"]);
    doc["materials"][1]["extensions"] = json!({"VRMC_materials_mtoon": {
        "specVersion": "1.0", "shadeColorFactor": [0.5, 0.4, 0.4],
        "shadeMultiplyTexture": {"index": 0}, "shadingShiftFactor": -0.1,
        "outlineWidthMode": "worldCoordinates", "outlineWidthFactor": 0.01,
        "rimMultiplyTexture": {"index": 1}, "matcapTexture": {"index": 0},
        "uvAnimationScrollXSpeedFactor": 0.5
    }});
    doc["extensions"]["VRMC_vrm"] = json!({
        "specVersion": "1.0",
        "meta": {"name": "fuzz", "authors": ["sumi"], "licenseUrl": "https://vrm.dev/licenses/1.0/",
                 "avatarPermission": "onlyAuthor", "commercialUsage": "personalNonProfit"},
        "humanoid": {"humanBones": human},
        "firstPerson": {"meshAnnotations": [{"node": 1, "type": "auto"}]},
        "lookAt": {"type": "bone", "offsetFromHeadBone": [0, 0.06, 0],
                   "rangeMapHorizontalInner": {"inputMaxValue": 90, "outputScale": 10}},
        "expressions": {"preset": {"happy": {
            "morphTargetBinds": [{"node": 1, "index": 0, "weight": 1}],
            "materialColorBinds": [{"material": 0, "type": "color", "targetValue": [1, 0, 0, 1]}],
            "textureTransformBinds": [{"material": 1, "scale": [1, 1], "offset": [0, 0]}],
            "isBinary": false, "overrideBlink": "none"
        }}, "custom": {"wink": {"morphTargetBinds": []}}}
    });
    (doc, bin)
}

/// Look files for `assets/demo.glb` (materials Face, Skin, Eye, Eyebrow, Hair, Cloth...;
/// nodes Head, Face...), following `docs/toon-materials.md`.
const LOOKS: &[&str] = &[
    r#"[[heads]]
name = "head"
node = "Head"
front = [0.0, 0.0, 1.0]
right = [-1.0, 0.0, 0.0]

[[materials]]
match = "*"
model = "body"
ramp = { image = "ramp.png", row = 0, rows = 3 }
outline_width = 1.5

[[materials]]
match = "*Face*"
model = "face"
head = "head"
face_shadow_map = { image = "sdf.png", tex_coord = 0 }
face_shadow_smoothing = 0.02
shadow_mask = "mask.png"
shadow_mask_alpha = 0.5

[[materials]]
match = "*Hair*"
model = "hair"
ramp = { image = "ramp.png", row = 1, rows = 3 }
highlight_mask = "mask.png"
shininess = 48.0
highlight_edges = [0.45, 0.55]

[[materials]]
match = "*brow*"
model = "eyebrow"
"#,
    r#"[[materials]]
match = "{Skin,Cloth}"
model = "body"
ramp = "ramp.png"
ao = { image = "mask.png", tex_coord = 1 }
ao_intensity = 0.8
rim_color = [0.3, 0.2, 0.1]
rim_exponent = 4.0
rim_threshold = 0.5
outline_color = [0.05, 0.05, 0.05]
receives_shadows = true
"#,
    r#"[[materials]]
match = "Hai?"
model = "hair"
hair_mask = true
outline = false
lines_mask = "mask.png"
highlight_intensity = 2.0

[[materials]]
match = "Face"
receives_hair_shadow = false
"#,
    r#"[[heads]]
node = "Face"

[[materials]]
match = "[FE]*"
model = "face"
"#,
];

fn shared_seed(path: &Path, name: String) -> Option<Seed> {
    let data = std::fs::read(path).ok()?;
    if let Some((json, bin)) = split_glb(&data) {
        let json: Value = serde_json::from_slice(json).ok()?;
        return Some(Seed {
            name,
            body: Body::Model {
                json,
                bin: bin.map(<[u8]>::to_vec),
                glb: true,
                sidecars: Vec::new(),
            },
        });
    }
    let json: Value = serde_json::from_slice(&data).ok()?;
    let folder = path.parent()?;
    let mut sidecars = Vec::new();
    for list in ["buffers", "images"] {
        for item in json[list].as_array().into_iter().flatten() {
            let Some(uri) = item["uri"].as_str() else {
                continue;
            };
            let safe = !uri.starts_with("data:") && !uri.contains("..") && !uri.starts_with('/');
            if safe && !sidecars.iter().any(|(n, _): &(String, Vec<u8>)| n == uri) {
                match std::fs::read(folder.join(uri)) {
                    Ok(bytes) => sidecars.push((uri.to_string(), bytes)),
                    // A file the seed names but the assets lack (a thumbnail): a stand-in.
                    Err(_) if list == "images" => {
                        sidecars.push((uri.to_string(), png(2, 2, [1, 2, 3, 255])))
                    }
                    Err(_) => {}
                }
            }
        }
    }
    Some(Seed {
        name,
        body: Body::Model {
            json,
            bin: None,
            glb: false,
            sidecars,
        },
    })
}

fn walk(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            walk(&path, out);
        } else if matches!(
            path.extension().and_then(|e| e.to_str()),
            Some("glb" | "gltf" | "vrm" | "vrma")
        ) {
            out.push(path);
        }
    }
}

/// The seeds: generated ones always; `demo` (the demo model) and every model under
/// `shared` and `corpus` when given.
pub fn load(demo: Option<&Path>, shared: Option<&Path>, corpus: Option<&Path>) -> Vec<Seed> {
    let mut seeds = Vec::new();
    let (json, bin) = generated_model(true);
    seeds.push(Seed {
        name: "gen-embedded.glb".into(),
        body: Body::Model {
            json,
            bin: Some(bin),
            glb: true,
            sidecars: Vec::new(),
        },
    });
    let (json, bin) = generated_model(false);
    let mut json = json;
    json["buffers"][0]["uri"] = json!(format!(
        "data:application/octet-stream;base64,{}",
        base64_encode(&bin)
    ));
    seeds.push(Seed {
        name: "gen-data-uri.gltf".into(),
        body: Body::Model {
            json,
            bin: None,
            glb: false,
            sidecars: Vec::new(),
        },
    });
    let (mut json, bin) = generated_model(false);
    json["buffers"][0]["uri"] = json!("mesh.bin");
    json["images"] = json!([{"uri": "skin.png"}, {"uri": "tex/detail.jpg"}]);
    let sidecars = vec![
        ("mesh.bin".to_string(), bin),
        ("skin.png".to_string(), png(4, 4, [10, 20, 30, 255])),
        ("tex/detail.jpg".to_string(), jpeg(8, 8)),
    ];
    seeds.push(Seed {
        name: "gen-files.gltf".into(),
        body: Body::Model {
            json,
            bin: None,
            glb: false,
            sidecars,
        },
    });
    let (json, bin) = generated_vrm1();
    seeds.push(Seed {
        name: "gen-vrm1.vrm".into(),
        body: Body::Model {
            json,
            bin: Some(bin),
            glb: true,
            sidecars: Vec::new(),
        },
    });
    if let Some(demo) = demo {
        if let Some(seed) = shared_seed(demo, "demo.glb".into()) {
            seeds.push(seed);
        }
        let sidecars = vec![
            ("ramp.png".to_string(), png(4, 3, [90, 160, 220, 255])),
            ("sdf.png".to_string(), png(8, 8, [128, 128, 128, 255])),
            ("mask.png".to_string(), png(4, 4, [255, 255, 255, 255])),
        ];
        for (i, text) in LOOKS.iter().enumerate() {
            seeds.push(Seed {
                name: format!("look-{i}.toml"),
                body: Body::Look {
                    text: (*text).to_string(),
                    sidecars: sidecars.clone(),
                },
            });
        }
    }
    for (root, prefix) in [(shared, "shared"), (corpus, "corpus")] {
        let Some(root) = root else { continue };
        let mut files = Vec::new();
        walk(root, &mut files);
        for path in files {
            let name = format!(
                "{prefix}/{}",
                path.strip_prefix(root).unwrap_or(&path).display()
            );
            if let Some(seed) = shared_seed(&path, name) {
                seeds.push(seed);
            }
        }
    }
    seeds
}

/// Frames a model seed's JSON and BIN as a GLB file (for tests and the corpus generators).
pub fn glb_bytes(json: &Value, bin: Option<&[u8]>) -> Vec<u8> {
    frame_glb(&serde_json::to_vec(json).expect("JSON in memory"), bin)
}
