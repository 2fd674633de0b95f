//! Structure-aware mutations of the glTF JSON: boundary numbers, type swaps, deleted keys,
//! duplicated or truncated arrays, corrupted indices and counts, node cycles, VRM / MToon
//! extension fields and `data:` URIs.

use crate::bytes::{base64_decode, base64_encode};
use crate::rng::Rng;
use serde_json::{json, Map, Number, Value};

/// One step of a path into a JSON value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Step {
    /// An object key.
    Key(String),
    /// An array index.
    Index(usize),
}

/// Keys that hold indices, counts, offsets or enums: where a loader must check.
const TARGET_KEYS: &[&str] = &[
    "count",
    "byteOffset",
    "byteLength",
    "byteStride",
    "componentType",
    "type",
    "bufferView",
    "buffer",
    "children",
    "mesh",
    "material",
    "index",
    "source",
    "sampler",
    "skin",
    "camera",
    "joints",
    "inverseBindMatrices",
    "skeleton",
    "nodes",
    "scene",
    "indices",
    "POSITION",
    "NORMAL",
    "TANGENT",
    "TEXCOORD_0",
    "TEXCOORD_1",
    "COLOR_0",
    "texCoord",
    "mode",
    "node",
    "light",
    "uri",
    "mimeType",
    "min",
    "max",
    "matrix",
    "rotation",
    "scale",
    "translation",
    "normalized",
    "magFilter",
    "minFilter",
    "wrapS",
    "wrapT",
    "targets",
    "weights",
    "row",
    "rows",
    "alphaMode",
    "alphaCutoff",
];

/// Extension objects whose fields the loader reads.
const EXTENSIONS: &[&str] = &[
    "VRM",
    "VRMC_vrm",
    "VRMC_materials_mtoon",
    "SUMI_materials_toon",
    "KHR_lights_punctual",
    "KHR_texture_transform",
    "KHR_materials_emissive_strength",
    "KHR_materials_unlit",
];

/// Every path in `v` (objects and arrays included), at most `cap` of them.
pub fn paths(v: &Value, cap: usize) -> Vec<Vec<Step>> {
    let mut out = Vec::new();
    let mut stack = vec![(Vec::new(), v)];
    while let Some((path, v)) = stack.pop() {
        if out.len() >= cap {
            break;
        }
        match v {
            Value::Object(m) => {
                for (k, child) in m {
                    let mut p = path.clone();
                    p.push(Step::Key(k.clone()));
                    stack.push((p, child));
                }
            }
            Value::Array(a) => {
                for (i, child) in a.iter().enumerate() {
                    let mut p = path.clone();
                    p.push(Step::Index(i));
                    stack.push((p, child));
                }
            }
            _ => {}
        }
        // The root stays an object: replacing it only ever reaches the same error.
        if !path.is_empty() {
            out.push(path);
        }
    }
    out
}

/// The value at `path`.
pub fn get_mut<'a>(v: &'a mut Value, path: &[Step]) -> Option<&'a mut Value> {
    path.iter().try_fold(v, |v, step| match step {
        Step::Key(k) => v.get_mut(k.as_str()),
        Step::Index(i) => v.get_mut(*i),
    })
}

/// The value at `path`, shared.
pub fn get<'a>(v: &'a Value, path: &[Step]) -> Option<&'a Value> {
    path.iter().try_fold(v, |v, step| match step {
        Step::Key(k) => v.get(k.as_str()),
        Step::Index(i) => v.get(*i),
    })
}

/// A boundary number: 0, -1, 1e39 (overflows f32), 2^31, 2^32-1, u64::MAX, tiny, huge...
pub fn boundary_number(rng: &mut Rng, near: Option<f64>) -> Value {
    let fixed: &[fn() -> Value] = &[
        || json!(0),
        || json!(-1),
        || json!(1),
        || json!(2),
        || json!(3),
        || json!(255),
        || json!(256),
        || json!(65535),
        || json!(65536),
        || json!(i32::MAX),
        || json!(1u64 << 31),
        || json!(u32::MAX),
        || json!(1u64 << 32),
        || json!(1u64 << 53),
        || json!(u64::MAX),
        || json!(i64::MIN),
        || json!(16u64 << 20),
        || json!((16u64 << 20) + 1),
        || json!(1e39),
        || json!(-1e39),
        || json!(3.402_823_5e38),
        || json!(1e-45),
        || json!(1e-300),
        || json!(1e308),
        || json!(-0.0),
        || json!(0.5),
        || json!(-0.5),
        || json!(5120),
        || json!(5121),
        || json!(5122),
        || json!(5123),
        || json!(5124),
        || json!(5125),
        || json!(5126),
        || json!(34962),
    ];
    match near {
        Some(n) if rng.chance(1, 3) => {
            let delta = *rng.pick(&[1.0, -1.0, 2.0, -2.0, 4.0, 4096.0, 1e6]);
            let v = if rng.chance(1, 4) {
                n * delta
            } else {
                n + delta
            };
            if v.fract() == 0.0 && v.abs() < 9e15 {
                json!(v as i64)
            } else {
                Number::from_f64(v).map_or(Value::Null, Value::Number)
            }
        }
        _ => rng.pick(fixed)(),
    }
}

/// A value of another JSON type than `v`.
pub fn type_swap(rng: &mut Rng, v: &Value) -> Value {
    let options = [
        json!(null),
        json!(true),
        json!(0),
        json!("x"),
        json!(""),
        json!([]),
        json!({}),
        json!([v.clone()]),
        json!({"value": v.clone()}),
        json!(["a", 1, null]),
        json!("\u{0}\u{feff}\u{10ffff}"),
    ];
    loop {
        let o = rng.pick(&options).clone();
        if std::mem::discriminant(&o) != std::mem::discriminant(v) || rng.chance(1, 4) {
            return o;
        }
    }
}

/// A hostile string for a URI or name field.
pub fn hostile_string(rng: &mut Rng) -> Value {
    let long = "a/".repeat(2048);
    let options: Vec<String> = vec![
        "../../etc/passwd".into(),
        "/etc/passwd".into(),
        "file:///etc/passwd".into(),
        "http://example.com/x.bin".into(),
        "C:\\Windows\\win.ini".into(),
        "sub/../../x.bin".into(),
        "a%00b.png".into(),
        "a%2".into(),
        "%2e%2e/%2e%2e/x".into(),
        ".".into(),
        "".into(),
        "mesh.bin/".into(),
        "nonexistent.png".into(),
        "input.glb".into(),
        "input.gltf".into(),
        "data:".into(),
        "data:,".into(),
        "data:;base64,!!!!".into(),
        "data:application/octet-stream;base64,AAAA====".into(),
        "data:image/png;base64,iVBORw0KGgo".into(),
        "data:application/gltf-buffer,%zz".into(),
        format!("data:application/octet-stream;base64,{}", "A".repeat(4097)),
        long,
        "\u{202e}evil".into(),
        "*".into(),
        "[".into(),
        "{a,".into(),
    ];
    json!(rng.pick(&options))
}

/// An integer index around the sizes of the document's arrays.
fn index_like(rng: &mut Rng, root: &Value) -> Value {
    let lens: Vec<usize> = root
        .as_object()
        .map(|m| {
            m.values()
                .filter_map(|v| v.as_array().map(Vec::len))
                .collect()
        })
        .unwrap_or_default();
    let n = if lens.is_empty() { 0 } else { *rng.pick(&lens) };
    match rng.below(6) {
        0 => json!(n),
        1 => json!(n.saturating_sub(1)),
        2 => json!(n + 1),
        3 => json!(rng.below(n.max(1))),
        4 => json!(-1),
        _ => boundary_number(rng, Some(n as f64)),
    }
}

/// One generic mutation at a random path.
pub fn mutate_generic(rng: &mut Rng, root: &mut Value) {
    let all = paths(root, 200_000);
    if all.is_empty() {
        return;
    }
    let path = rng.pick(&all).clone();
    mutate_at(rng, root, &path);
}

/// One mutation of the value at `path` (chosen by its type).
pub fn mutate_at(rng: &mut Rng, root: &mut Value, path: &[Step]) {
    let index = index_like(rng, root);
    let Some(v) = get_mut(root, path) else { return };
    match rng.below(10) {
        0 => *v = type_swap(rng, v),
        1 => *v = index,
        2 => *v = hostile_string(rng),
        _ => match v {
            Value::Number(n) => *v = boundary_number(rng, n.as_f64()),
            Value::String(_) => {
                *v = if rng.chance(1, 2) {
                    hostile_string(rng)
                } else {
                    type_swap(rng, v)
                }
            }
            Value::Bool(b) => *b = !*b,
            Value::Null => *v = boundary_number(rng, None),
            Value::Array(a) => mutate_array(rng, a),
            Value::Object(m) => mutate_object(rng, m),
        },
    }
}

fn mutate_array(rng: &mut Rng, a: &mut Vec<Value>) {
    match rng.below(7) {
        0 if !a.is_empty() => {
            let i = rng.below(a.len());
            let copies = *rng.pick(&[1usize, 2, 16, 1000]);
            for _ in 0..copies {
                a.insert(i, a[i].clone());
            }
        }
        1 => a.truncate(rng.below(a.len() + 1)),
        2 if !a.is_empty() => {
            a.remove(rng.below(a.len()));
        }
        3 if a.len() >= 2 => {
            let (i, j) = (rng.below(a.len()), rng.below(a.len()));
            a.swap(i, j);
        }
        4 => a.clear(),
        5 if !a.is_empty() => {
            let i = rng.below(a.len());
            a[i] = boundary_number(rng, a[i].as_f64());
        }
        _ => a.push(boundary_number(rng, None)),
    }
}

fn mutate_object(rng: &mut Rng, m: &mut Map<String, Value>) {
    let keys: Vec<String> = m.keys().cloned().collect();
    match rng.below(4) {
        0 | 1 if !keys.is_empty() => {
            m.remove(rng.pick(&keys));
        }
        2 => {
            let key = rng.pick(&["extras", "extensions", "unknownKey", "name", "uri", "index"]);
            m.insert((*key).into(), boundary_number(rng, None));
        }
        _ => {
            m.clear();
        }
    }
}

fn last_key(path: &[Step]) -> Option<&str> {
    path.iter().rev().find_map(|s| match s {
        Step::Key(k) => Some(k.as_str()),
        Step::Index(_) => None,
    })
}

/// One mutation of an index, count, offset or enum field (accessors, buffer views,
/// buffers, nodes, meshes, materials, textures, images, samplers, skins, scenes).
pub fn mutate_targeted(rng: &mut Rng, root: &mut Value) {
    let all = paths(root, 200_000);
    let targets: Vec<&Vec<Step>> = all
        .iter()
        .filter(|p| last_key(p).is_some_and(|k| TARGET_KEYS.contains(&k)))
        .collect();
    if targets.is_empty() {
        return mutate_generic(rng, root);
    }
    let path = (*rng.pick(&targets)).clone();
    let key = last_key(&path).unwrap_or_default().to_string();
    let index = index_like(rng, root);
    let Some(v) = get_mut(root, &path) else {
        return;
    };
    *v = match key.as_str() {
        "type" if rng.chance(1, 2) => json!(rng.pick(&[
            "SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4", "VEC5", "scalar", ""
        ])),
        "mode" if rng.chance(1, 2) => json!(rng.below(9)),
        "componentType" if rng.chance(2, 3) => {
            json!(rng.pick(&[5120, 5121, 5122, 5123, 5124, 5125, 5126, 5127, 0]))
        }
        "uri" | "mimeType" => hostile_string(rng),
        "count" | "byteLength" | "byteOffset" | "byteStride" if rng.chance(1, 2) => {
            boundary_number(rng, v.as_f64())
        }
        _ => match v {
            Value::Array(a) if !a.is_empty() && rng.chance(1, 2) => {
                let i = rng.below(a.len());
                a[i] = index;
                return;
            }
            Value::Array(a) => {
                mutate_array(rng, a);
                return;
            }
            _ if rng.chance(1, 5) => type_swap(rng, v),
            _ => index,
        },
    };
}

/// One mutation of a field under an extension the loader reads (VRM humanoid bones,
/// expression binds, materialProperties, VRMC_vrm, MToon, toon, lights, transforms).
pub fn mutate_extension(rng: &mut Rng, root: &mut Value) {
    let all = paths(root, 200_000);
    let inside: Vec<&Vec<Step>> = all
        .iter()
        .filter(|p| {
            p.iter()
                .any(|s| matches!(s, Step::Key(k) if EXTENSIONS.contains(&k.as_str())))
        })
        .collect();
    if inside.is_empty() {
        return mutate_targeted(rng, root);
    }
    let path = (*rng.pick(&inside)).clone();
    mutate_at(rng, root, &path);
}

/// Node hierarchy corruption: a child pointing at an ancestor or itself, a shared child, or
/// a very deep chain.
pub fn mutate_hierarchy(rng: &mut Rng, root: &mut Value) {
    let Some(nodes) = root.get_mut("nodes").and_then(Value::as_array_mut) else {
        if let Some(m) = root.as_object_mut() {
            m.insert("nodes".into(), json!([{"children": [0]}]));
        }
        return;
    };
    if nodes.is_empty() {
        nodes.push(json!({"children": [0]}));
        return;
    }
    let n = nodes.len();
    let parent_of = |nodes: &[Value], c: usize| {
        nodes.iter().position(|node| {
            node["children"]
                .as_array()
                .is_some_and(|a| a.iter().any(|x| x.as_u64() == Some(c as u64)))
        })
    };
    let add_child = |nodes: &mut Vec<Value>, at: usize, child: usize| {
        if !nodes[at].is_object() {
            nodes[at] = json!({});
        }
        match nodes[at].get_mut("children").and_then(Value::as_array_mut) {
            Some(a) => a.push(json!(child)),
            None => nodes[at]["children"] = json!([child]),
        }
    };
    match rng.below(4) {
        0 => {
            // A descendant names an ancestor: walk up from a random node.
            let start = rng.below(n);
            let mut ancestor = start;
            for _ in 0..rng.range(1, 8) {
                match parent_of(nodes, ancestor) {
                    Some(p) if p != start => ancestor = p,
                    _ => break,
                }
            }
            add_child(nodes, start, ancestor);
        }
        1 => {
            let (a, b) = (rng.below(n), rng.below(n));
            add_child(nodes, a, b);
        }
        2 => {
            let start = rng.below(n);
            add_child(nodes, start, start);
        }
        _ => {
            let depth = *rng.pick(&[1000usize, 1030, 5000]);
            let first = nodes.len();
            for k in 0..depth {
                nodes.push(json!({"children": [first + k + 1]}));
            }
            nodes.push(json!({"mesh": 0}));
            if let Some(scene) = root
                .pointer_mut("/scenes/0/nodes")
                .and_then(Value::as_array_mut)
            {
                scene.push(json!(first));
            }
        }
    }
}

/// Corruption of a `data:` URI (or turning a URI into a broken one): truncation, bad
/// characters, wrong media types, missing `;base64`, percent-escapes, a mutated payload.
pub fn mutate_data_uri(rng: &mut Rng, root: &mut Value) {
    let all = paths(root, 200_000);
    let uris: Vec<&Vec<Step>> = all.iter().filter(|p| last_key(p) == Some("uri")).collect();
    if uris.is_empty() {
        if let Some(b) = root
            .pointer_mut("/buffers/0")
            .and_then(Value::as_object_mut)
        {
            b.insert("uri".into(), hostile_string(rng));
        }
        return;
    }
    let path = (*rng.pick(&uris)).clone();
    let Some(Value::String(uri)) = get_mut(root, &path) else {
        return;
    };
    let (header, payload) = match uri.split_once(',') {
        Some((h, p)) if uri.starts_with("data:") => (h.to_string(), p.to_string()),
        _ => {
            *uri = match rng.below(3) {
                0 => format!(
                    "data:application/octet-stream;base64,{}",
                    base64_encode(b"\x00\x01junk")
                ),
                1 => format!(
                    "data:image/png;base64,{}",
                    base64_encode(&[0x89, b'P', b'N', b'G'])
                ),
                _ => "data:application/octet-stream,%41%4".into(),
            };
            return;
        }
    };
    *uri = match rng.below(8) {
        0 => format!("{header},{}", &payload[..rng.below(payload.len() + 1)]),
        1 => {
            let mut p = payload.into_bytes();
            if !p.is_empty() {
                let i = rng.below(p.len());
                p[i] = *rng.pick(b"!=%-_ \n\x7f");
            }
            format!("{header},{}", String::from_utf8_lossy(&p))
        }
        2 => format!(
            "{},{payload}",
            rng.pick(&[
                "data:",
                "data:;base64",
                "data:image/png",
                "data:text/plain;charset=utf-8;base64",
                "DATA:application/octet-stream;BASE64"
            ])
        ),
        3 => format!("{},{payload}", header.trim_end_matches(";base64")),
        4 => format!("{header},{payload}===="),
        5 => format!("{header}{payload}"),
        6 => match base64_decode(&payload) {
            Some(mut bytes) => {
                crate::mutate_image::mutate_bytes(rng, &mut bytes);
                format!("{header},{}", base64_encode(&bytes))
            }
            None => format!("{header},"),
        },
        _ => format!("{header},{payload}{payload}"),
    };
}

/// Inflation: one element of an array repeated thousands of times, its `name` made unique
/// per copy, to find work that grows faster than the input (quadratic look-ups).
pub fn mutate_inflate(rng: &mut Rng, root: &mut Value) {
    let all = paths(root, 200_000);
    let arrays: Vec<&Vec<Step>> = all
        .iter()
        .filter(|p| get(root, p).is_some_and(|v| v.as_array().is_some_and(|a| !a.is_empty())))
        .collect();
    if arrays.is_empty() {
        return;
    }
    let path = (*rng.pick(&arrays)).clone();
    let Some(Value::Array(a)) = get_mut(root, &path) else {
        return;
    };
    let element = a[rng.below(a.len())].clone();
    let size = serde_json::to_vec(&element).map_or(1, |v| v.len().max(1));
    let wanted = *rng.pick(&[1_000usize, 10_000, 60_000, 150_000]);
    let copies = wanted.min((4 << 20) / size);
    let name = element
        .get("name")
        .and_then(Value::as_str)
        .map(str::to_string);
    a.reserve(copies);
    for k in 0..copies {
        let mut copy = element.clone();
        if let (Some(name), Some(m)) = (&name, copy.as_object_mut()) {
            m.insert("name".into(), json!(format!("{name}#{k}")));
        }
        a.push(copy);
    }
}
