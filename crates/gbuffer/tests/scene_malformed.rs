//! Malformed input: every broken file gets an error that names the file and the problem,
//! never a panic. The files are generated into temp folders by the tests. CPU only.

mod scene_support;

use scene_support::*;
use serde_json::{json, Value};
use sumi_gbuffer::scene::{self, Limits, SceneError};

fn load(path: &std::path::Path) -> Result<scene::Scene, SceneError> {
    scene::load(path, None, &Limits::default())
}

#[test]
fn truncated_glb() {
    let dir = TempDir::new("truncated");
    let doc = one_quad(json!({}));
    let full = glb(&doc, &[]);
    for cut in [3, 11, 20, full.len() / 2, full.len() - 1] {
        let path = dir.write("t.glb", &full[..cut]);
        expect_error(load(&path), "t.glb", &["GLB", "truncated"]);
    }
    // A header whose length is below the header size.
    let mut short = full.clone();
    short[8..12].copy_from_slice(&4u32.to_le_bytes());
    let path = dir.write("short.glb", &short);
    expect_error(load(&path), "short.glb", &["GLB", "length"]);
    // A BIN chunk that claims more than the file holds.
    let mut bin = glb(&doc, &[0u8; 16]);
    let at = bin.len() - 16 - 8;
    bin[at..at + 4].copy_from_slice(&1000u32.to_le_bytes());
    let path = dir.write("bin.glb", &bin);
    expect_error(load(&path), "bin.glb", &["truncated", "chunk 1"]);
}

#[test]
fn bad_json() {
    let dir = TempDir::new("json");
    let path = dir.write(
        "bad.gltf",
        "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [}",
    );
    expect_error(load(&path), "bad.gltf", &["JSON", "line 1"]);
    let path = dir.write(
        "schema.gltf",
        "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 3}",
    );
    expect_error(load(&path), "schema.gltf", &["schema", "scene"]);
}

#[test]
fn accessor_out_of_range() {
    let dir = TempDir::new("range");
    // A buffer view longer than its buffer.
    let mut doc = one_quad(json!({}));
    doc["bufferViews"][0]["byteLength"] = json!(100_000);
    let path = write_json(&dir, "view.gltf", &doc);
    expect_error(load(&path), "view.gltf", &["buffer view 0", "past the end"]);
    // An accessor whose elements run past its buffer view.
    let mut doc = one_quad(json!({}));
    doc["accessors"][0]["count"] = json!(1000);
    let path = write_json(&dir, "count.gltf", &doc);
    expect_error(load(&path), "count.gltf", &["accessor 0", "out of range"]);
    // A hostile stride and offset.
    let mut doc = one_quad(json!({}));
    doc["bufferViews"][0]["byteStride"] = json!(252);
    doc["accessors"][0]["byteOffset"] = json!(4_000_000_000u64);
    let path = write_json(&dir, "stride.gltf", &doc);
    expect_error(load(&path), "stride.gltf", &["accessor 0", "out of range"]);
    // A POSITION accessor that does not exist (gltf-json's validation would index it).
    let mut doc = one_quad(json!({}));
    doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(99);
    let path = write_json(&dir, "missing.gltf", &doc);
    expect_error(load(&path), "missing.gltf", &["accessor 99"]);
    // Buffer data shorter than its byteLength.
    let mut doc = one_quad(json!({}));
    doc["buffers"][0]["byteLength"] = json!(10_000);
    let path = write_json(&dir, "short.gltf", &doc);
    expect_error(load(&path), "short.gltf", &["buffer 0", "shorter"]);
    // Quantised positions.
    let mut doc = one_quad(json!({}));
    doc["accessors"][0]["componentType"] = json!(5123);
    let path = write_json(&dir, "quant.gltf", &doc);
    expect_error(
        load(&path),
        "quant.gltf",
        &["accessor 0", "KHR_mesh_quantization"],
    );
}

#[test]
fn index_beyond_vertex_count() {
    let dir = TempDir::new("index");
    let mut b = Builder::default();
    let (attributes, _) = quad(&mut b);
    let idx = b.indices(&[0, 1, 2, 0, 2, 4], 5121);
    let doc = b.embed(json!({
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": idx}]}]
    }));
    let path = write_json(&dir, "idx.gltf", &doc);
    expect_error(load(&path), "idx.gltf", &["index 5 is 4", "vertex count 4"]);
}

#[test]
fn missing_image_file() {
    let dir = TempDir::new("image");
    let mut doc = one_quad(json!({}));
    doc["images"] = json!([{"uri": "textures/gone.png"}]);
    let path = write_json(&dir, "img.gltf", &doc);
    let message = expect_error(load(&path), "gone.png", &["cannot read"]);
    assert!(message.contains("img.gltf"), "{message}");
}

#[test]
fn unsupported_primitive_mode() {
    let dir = TempDir::new("mode");
    let doc = one_quad(json!({"mode": 0}));
    let path = write_json(&dir, "points.gltf", &doc);
    expect_error(
        load(&path),
        "points.gltf",
        &["unsupported primitive mode", "POINTS"],
    );
    let doc = one_quad(json!({"mode": 3}));
    let path = write_json(&dir, "lines.gltf", &doc);
    expect_error(load(&path), "lines.gltf", &["LINE_STRIP"]);
}

#[test]
fn uri_outside_the_model_folder() {
    let dir = TempDir::new("uri");
    dir.write("secret.bin", [0u8; 256]);
    let mut doc = one_quad(json!({}));
    let data = doc["buffers"][0]["byteLength"].clone();
    for uri in [
        "../secret.bin",
        "a/../../secret.bin",
        "%2E%2E/secret.bin",
        "http://example.com/x.bin",
        "file:///etc/passwd",
    ] {
        doc["buffers"] = json!([{"byteLength": data, "uri": uri}]);
        let path = write_json(&dir, "model/m.gltf", &doc);
        expect_error(load(&path), "m.gltf", &["is not allowed"]);
    }
    let absolute = dir.path().join("secret.bin");
    doc["buffers"] = json!([{"byteLength": 16, "uri": absolute.to_str().unwrap()}]);
    let path = write_json(&dir, "model/m.gltf", &doc);
    expect_error(load(&path), "m.gltf", &["absolute"]);
    // A symbolic link inside the folder that points out of it.
    #[cfg(unix)]
    {
        let link = dir.path().join("model/link.bin");
        std::os::unix::fs::symlink(&absolute, &link).unwrap();
        doc["buffers"] = json!([{"byteLength": 16, "uri": "link.bin"}]);
        let path = write_json(&dir, "model/m.gltf", &doc);
        expect_error(load(&path), "m.gltf", &["outside the folder"]);
    }
}

#[test]
fn unknown_key_in_toon_extension() {
    let dir = TempDir::new("toonkey");
    let mut doc = one_quad(json!({"material": 0}));
    doc["materials"] = json!([{"name": "Face", "extensions": {"SUMI_materials_toon": {
        "model": "face", "shadowMaskAlfa": 0.5
    }}}]);
    let path = write_json(&dir, "toon.gltf", &doc);
    expect_error(
        load(&path),
        "toon.gltf",
        &["material 0 (Face)", "shadowMaskAlfa"],
    );
    // A bad model name and a missing texture.
    doc["materials"][0]["extensions"]["SUMI_materials_toon"] = json!({"model": "cel"});
    let path = write_json(&dir, "model.gltf", &doc);
    expect_error(load(&path), "model.gltf", &["unknown variant", "cel"]);
    doc["materials"][0]["extensions"]["SUMI_materials_toon"] =
        json!({"model": "face", "faceShadowMap": {"index": 7}});
    let path = write_json(&dir, "tex.gltf", &doc);
    expect_error(load(&path), "tex.gltf", &["texture 7 does not exist"]);
    // A material naming a head the scene lacks.
    doc["materials"][0]["extensions"]["SUMI_materials_toon"] =
        json!({"model": "face", "head": "nobody"});
    let path = write_json(&dir, "head.gltf", &doc);
    expect_error(load(&path), "head.gltf", &["nobody"]);
    // Numbers out of range, named in the extension's camelCase.
    doc["materials"][0]["extensions"]["SUMI_materials_toon"] =
        json!({"model": "hair", "rimExponent": -1.0});
    let path = write_json(&dir, "rim.gltf", &doc);
    expect_error(load(&path), "rim.gltf", &["rimExponent is -1", "0..=1000"]);
    doc["materials"][0]["extensions"]["SUMI_materials_toon"] =
        json!({"model": "face", "outlineColor": [0.1, 0.2, 1e39]});
    let path = write_json(&dir, "colour.gltf", &doc);
    expect_error(load(&path), "colour.gltf", &["outlineColor[2] is inf"]);
    // A root head on a node that does not exist.
    doc["materials"][0]["extensions"]["SUMI_materials_toon"] = json!({"model": "face"});
    doc["extensions"] = json!({"SUMI_materials_toon": {"heads": [{"name": "h", "node": 9}]}});
    let path = write_json(&dir, "rootnode.gltf", &doc);
    expect_error(load(&path), "rootnode.gltf", &["node 9 does not exist"]);
}

fn look_fixture(dir: &TempDir) -> std::path::PathBuf {
    let mut doc = one_quad(json!({"material": 0}));
    doc["materials"] = json!([{"name": "Skin"}, {"name": "Hair"}]);
    doc["nodes"][0]["name"] = json!("Head");
    write_json(dir, "m.gltf", &doc)
}

#[test]
fn unknown_look_key() {
    let dir = TempDir::new("lookkey");
    let model = look_fixture(&dir);
    let look = dir.write(
        "bad.toml",
        "[[materials]]\nmatch = \"Skin\"\nmodel = \"body\"\nrim_colour = [1.0, 0.0, 0.0]\n",
    );
    expect_error(
        scene::load(&model, Some(&look), &Limits::default()),
        "bad.toml",
        &["rim_colour", "line 4"],
    );
    let look = dir.write("top.toml", "[[material]]\nmatch = \"Skin\"\n");
    expect_error(
        scene::load(&model, Some(&look), &Limits::default()),
        "top.toml",
        &["material"],
    );
    let look = dir.write("syntax.toml", "[[materials]\nmatch = \"Skin\"\n");
    expect_error(
        scene::load(&model, Some(&look), &Limits::default()),
        "syntax.toml",
        &["line 1"],
    );
    let look = dir.write(
        "model.toml",
        "[[materials]]\nmatch = \"Skin\"\nmodel = \"cel\"\n",
    );
    expect_error(
        scene::load(&model, Some(&look), &Limits::default()),
        "model.toml",
        &["cel", "line 3"],
    );
    let look = dir.write(
        "nomodel.toml",
        "[[materials]]\nmatch = \"Skin\"\nshininess = 3.0\n",
    );
    expect_error(
        scene::load(&model, Some(&look), &Limits::default()),
        "nomodel.toml",
        &["Skin", "no `model`"],
    );
}

#[test]
fn look_glob_matching_nothing() {
    let dir = TempDir::new("lookglob");
    let model = look_fixture(&dir);
    let look = dir.write(
        "g.toml",
        "[[materials]]\nmatch = \"*Face*\"\nmodel = \"face\"\n",
    );
    expect_error(
        scene::load(&model, Some(&look), &Limits::default()),
        "g.toml",
        &["*Face*", "matches no material", "Skin", "Hair"],
    );
}

#[test]
fn look_head_node_not_found_and_look_image_outside() {
    let dir = TempDir::new("lookhead");
    let model = look_fixture(&dir);
    let look = dir.write("h.toml", "[[heads]]\nnode = \"J_Bip_C_Head\"\n");
    expect_error(
        scene::load(&model, Some(&look), &Limits::default()),
        "h.toml",
        &["J_Bip_C_Head", "not found", "Head"],
    );
    let look = dir.write(
        "looks/i.toml",
        "[[materials]]\nmatch = \"Skin\"\nmodel = \"body\"\nao = \"../m.gltf\"\n",
    );
    expect_error(
        scene::load(&model, Some(&look), &Limits::default()),
        "i.toml",
        &["not allowed"],
    );
}

#[test]
fn image_header_claims_100000_squared() {
    let dir = TempDir::new("huge");
    dir.write("huge.png", png_header(100_000, 100_000));
    let mut doc = one_quad(json!({}));
    doc["images"] = json!([{"uri": "huge.png"}]);
    let path = write_json(&dir, "huge.gltf", &doc);
    expect_error(load(&path), "huge.gltf", &["too large", "100000x100000"]);
    // An image that is not PNG or JPEG, and a corrupt PNG.
    dir.write("x.png", b"GIF89a not really");
    doc["images"] = json!([{"uri": "x.png"}]);
    let path = write_json(&dir, "gif.gltf", &doc);
    expect_error(load(&path), "gif.gltf", &["image 0", "format"]);
    let mut corrupt = png(4, 4, [1, 2, 3, 4]);
    let n = corrupt.len();
    corrupt.truncate(n - 20);
    dir.write("c.png", corrupt);
    doc["images"] = json!([{"uri": "c.png"}]);
    let path = write_json(&dir, "corrupt.gltf", &doc);
    expect_error(load(&path), "corrupt.gltf", &["image 0 (c.png)"]);
}

#[test]
fn many_buffers_naming_one_file_are_capped_in_total() {
    // Found by the fuzzer: 102 301 buffer entries naming one 590 KB file were each read
    // (60 GB in all). The declared lengths are now capped together, before any read.
    let dir = TempDir::new("buffers");
    let mut doc = one_quad(json!({}));
    dir.write("shared.bin", vec![0u8; 600]);
    let buffers: Vec<Value> = (0..2000)
        .map(|_| json!({"byteLength": 600, "uri": "shared.bin"}))
        .collect();
    doc["buffers"] = Value::Array(buffers);
    let path = write_json(&dir, "buffers.gltf", &doc);
    let limits = Limits {
        max_file_bytes: 1 << 20,
        ..Limits::default()
    };
    let start = std::time::Instant::now();
    expect_error(
        scene::load(&path, None, &limits),
        "buffers.gltf",
        &["2000 buffers", "more bytes together", "max_file_bytes"],
    );
    assert!(start.elapsed().as_secs() < 5, "refused before reading");
}

#[test]
fn file_larger_than_the_limit() {
    let dir = TempDir::new("limit");
    let doc = one_quad(json!({}));
    let path = write_json(&dir, "big.gltf", &doc);
    let limits = Limits {
        max_file_bytes: 100,
        ..Limits::default()
    };
    expect_error(
        scene::load(&path, None, &limits),
        "big.gltf",
        &["too large", "max_file_bytes"],
    );
    // Vertex and index caps.
    let limits = Limits {
        max_vertices: 3,
        ..Limits::default()
    };
    expect_error(
        scene::load(&path, None, &limits),
        "big.gltf",
        &["too large", "limit"],
    );
    let limits = Limits {
        max_indices: 5,
        ..Limits::default()
    };
    expect_error(
        scene::load(&path, None, &limits),
        "big.gltf",
        &["too large", "limit"],
    );
}

#[test]
fn node_cycle() {
    let dir = TempDir::new("cycle");
    let mut doc = one_quad(json!({}));
    doc["nodes"] = json!([{"mesh": 0, "children": [1]}, {"children": [0]}]);
    let path = write_json(&dir, "cycle.gltf", &doc);
    expect_error(load(&path), "cycle.gltf", &["cycle"]);
    doc["nodes"] = json!([{"mesh": 0, "children": [0]}]);
    let path = write_json(&dir, "self.gltf", &doc);
    expect_error(load(&path), "self.gltf", &["cycle"]);
    // A deep chain is fine up to the cap, then an error (and no stack overflow).
    let chain: Vec<_> = (0..5000)
        .map(|i| {
            if i < 4999 {
                json!({"children": [i + 1]})
            } else {
                json!({"mesh": 0})
            }
        })
        .collect();
    doc["nodes"] = json!(chain);
    let path = write_json(&dir, "deep.gltf", &doc);
    expect_error(load(&path), "deep.gltf", &["deeper than"]);
}

#[test]
fn texture_source_out_of_range_and_required_extension() {
    let dir = TempDir::new("misc");
    let mut doc = one_quad(json!({}));
    doc["textures"] = json!([{"source": 3}]);
    let path = write_json(&dir, "tex.gltf", &doc);
    expect_error(load(&path), "tex.gltf", &["textures[0].source"]);
    let mut doc = one_quad(json!({}));
    doc["extensionsUsed"] = json!(["KHR_mesh_quantization"]);
    doc["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
    let path = write_json(&dir, "req.gltf", &doc);
    expect_error(
        load(&path),
        "req.gltf",
        &["KHR_mesh_quantization", "not support"],
    );
}

#[test]
fn garbage_never_panics() {
    // Deterministic pseudo-random mutations of a valid GLB: each must load or fail cleanly.
    let dir = TempDir::new("fuzz");
    let doc = one_quad(json!({}));
    let mut b = Builder::default();
    let (attributes, indices) = quad(&mut b);
    let mut glb_doc = doc.clone();
    glb_doc["buffers"] = json!([{"byteLength": b.bin.len()}]);
    glb_doc["meshes"] = json!([{"primitives": [{"attributes": attributes, "indices": indices}]}]);
    let base = glb(&glb_doc, &b.bin);
    let mut seed = 0x2545_F491_4F6C_DD1Du64;
    for round in 0..300 {
        let mut data = base.clone();
        for _ in 0..1 + round % 8 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let at = (seed % data.len() as u64) as usize;
            data[at] = (seed >> 32) as u8;
        }
        let path = dir.write("f.glb", &data);
        let _ = load(&path);
    }
}

#[test]
fn odd_uris_fail_cleanly() {
    let dir = TempDir::new("odduri");
    let mut doc = one_quad(json!({}));
    for (uri, keyword) in [
        ("dät€:x", "cannot read"),
        ("data€;base64,AAAA", "cannot read"),
        ("data:application/octet-stream;base64,@@@@", "base64"),
        ("data:application/octet-stream;bäse64", "comma"),
        ("data:;base64,AAAA", "shorter"),
        ("bad%zzescape.bin", "percent"),
        ("", "empty"),
    ] {
        doc["buffers"] = json!([{"byteLength": 16, "uri": uri}]);
        let path = write_json(&dir, "u.gltf", &doc);
        expect_error(load(&path), "u.gltf", &[keyword]);
    }
}

#[test]
fn non_unorm_uvs_are_refused() {
    let dir = TempDir::new("uvint");
    let mut b = Builder::default();
    let (mut attributes, indices) = quad(&mut b);
    attributes["TEXCOORD_0"] = json!(b.raw(&[0u8; 8], 5121, 4, "VEC2", false));
    let doc = b.embed(json!({
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices}]}]
    }));
    let path = write_json(&dir, "uv.gltf", &doc);
    expect_error(load(&path), "uv.gltf", &["TEXCOORD_0", "normalized"]);
}

#[test]
fn decoded_images_are_capped_in_total() {
    // One small PNG named by 50 image entries decodes 50 times: the total is capped.
    let dir = TempDir::new("image-total");
    dir.write("tile.png", png(32, 32, [9, 9, 9, 255]));
    let images: Vec<_> = (0..50).map(|_| json!({"uri": "tile.png"})).collect();
    let path = write_json(
        &dir,
        "many.gltf",
        &json!({"asset": {"version": "2.0"}, "images": images}),
    );
    let limits = Limits {
        max_image_bytes: 32 * 32 * 4 * 10,
        ..Limits::default()
    };
    expect_error(
        scene::load(&path, None, &limits),
        "many.gltf",
        &["too large", "max_image_bytes", "image 10"],
    );
    assert_eq!(
        load(&path).expect("within the default cap").images.len(),
        50
    );
}
