//! The fuzz corpus (`tests/fuzz_corpus/`): every saved fuzzer finding and regression input
//! must load or fail with an error, never panic or hang; plus the generated regressions too
//! large to store, and a short fixed-seed run of the fuzzer's own mutation engine.

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;
use sumi_gbuffer::scene::{self, Limits};

#[global_allocator]
static ALLOC: sumi_fuzz::alloc::Counting = sumi_fuzz::alloc::Counting;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn demo() -> PathBuf {
    root().join("assets/demo.glb")
}

/// Loads on a thread; fails the test on a panic or after `secs` seconds. Returns whether it
/// loaded.
fn load_bounded(model: &Path, look: Option<&Path>, secs: u64) -> bool {
    load_bounded_with(model, look, secs, Limits::default()).is_ok()
}

/// [`load_bounded`] with `limits`, returning the error message.
fn load_bounded_with(
    model: &Path,
    look: Option<&Path>,
    secs: u64,
    limits: Limits,
) -> Result<(), String> {
    let (tx, rx) = mpsc::channel();
    let (m, l) = (model.to_path_buf(), look.map(Path::to_path_buf));
    std::thread::spawn(move || {
        let result =
            std::panic::catch_unwind(|| scene::load(&m, l.as_deref(), &limits).map(|_| ()));
        let _ = tx.send(result.map(|r| r.map_err(|e| e.to_string())));
    });
    let shown = format!("{} (look {look:?})", model.display());
    match rx.recv_timeout(Duration::from_secs(secs)) {
        Ok(Ok(result)) => result,
        Ok(Err(_)) => panic!("{shown}: the loader panicked"),
        Err(_) => panic!("{shown}: the loader did not finish in {secs} s"),
    }
}

fn is_model(p: &Path) -> bool {
    matches!(
        p.extension().and_then(|e| e.to_str()),
        Some("glb" | "gltf" | "vrm")
    )
}

fn is_look(p: &Path) -> bool {
    p.extension().and_then(|e| e.to_str()) == Some("toml")
}

fn sorted(dir: &Path) -> Vec<PathBuf> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("corpus entry").path())
        .collect();
    entries.sort();
    entries
}

/// Top-level files are inputs; a folder is one input with its sidecar files (its models
/// and looks are the inputs, images and buffers are what they name).
#[test]
fn every_corpus_input_loads_or_fails_cleanly() {
    let corpus = root().join("tests/fuzz_corpus");
    let mut inputs = 0;
    for entry in sorted(&corpus) {
        let files = if entry.is_dir() {
            sorted(&entry)
        } else {
            vec![entry]
        };
        for file in files {
            if is_model(&file) {
                load_bounded(&file, None, 20);
                inputs += 1;
            } else if is_look(&file) {
                load_bounded(&demo(), Some(&file), 20);
                inputs += 1;
            }
        }
    }
    assert!(inputs > 0, "the corpus is empty");
}

/// A temp folder for one test, emptied first.
fn temp(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sumi-fuzz-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp folder");
    dir
}

fn write_json(path: &Path, doc: &serde_json::Value) {
    std::fs::write(path, serde_json::to_vec(doc).expect("JSON")).expect("writing a regression");
}

/// Regressions too large to store (megabytes): inputs whose cost grew quadratically with
/// a list (found by the fuzzer's inflation mutation, or by review while fixing it).
#[test]
fn generated_regressions_finish() {
    use serde_json::json;
    let dir = temp("regressions");
    // 200 000 toon head frames: the duplicate-name check was quadratic (minutes).
    let heads: Vec<_> = (0..200_000)
        .map(|i| json!({"name": format!("h{i}"), "node": 0}))
        .collect();
    let path = dir.join("heads.gltf");
    write_json(
        &path,
        &json!({
            "asset": {"version": "2.0"},
            "nodes": [{"name": "n"}],
            "scenes": [{"nodes": [0]}],
            "extensions": {"SUMI_materials_toon": {"heads": heads}}
        }),
    );
    assert!(
        load_bounded(&path, None, 20),
        "200k distinct heads are valid"
    );
    // 40 000 materials and VRM 0.x materialProperties matched by name: quadratic counts.
    let n = 40_000;
    let path = dir.join("matprops.gltf");
    write_json(
        &path,
        &json!({
            "asset": {"version": "2.0"},
            "extensionsUsed": ["VRM"],
            "materials": (0..n).map(|i| json!({"name": format!("m{i}")})).collect::<Vec<_>>(),
            "extensions": {"VRM": {"materialProperties": (0..n)
                .map(|i| json!({"name": format!("m{i}"), "shader": "VRM_USE_GLTFSHADER"}))
                .collect::<Vec<_>>()}}
        }),
    );
    load_bounded(&path, None, 20);
    // Look files: over the entry cap, and over the size cap.
    let look = dir.join("many-heads.look.toml");
    let text: String = (0..5000)
        .map(|i| format!("[[heads]]\nname = \"h{i}\"\nnode = \"Head\"\n"))
        .collect();
    std::fs::write(&look, text).expect("look");
    assert!(
        !load_bounded(&demo(), Some(&look), 20),
        "over the cap of look entries"
    );
    let look = dir.join("huge.look.toml");
    std::fs::write(&look, format!("# {}\n", "x".repeat(5 << 20))).expect("look");
    assert!(
        !load_bounded(&demo(), Some(&look), 20),
        "over the look-file size cap"
    );
    // One small PNG named by 100 image entries: each decodes on its own, so the decoded
    // bytes of all images together are capped (max_image_bytes).
    std::fs::write(
        dir.join("tile.png"),
        sumi_fuzz::seeds::png(64, 64, [9, 9, 9, 255]),
    )
    .expect("png");
    let path = dir.join("many-images.gltf");
    write_json(
        &path,
        &json!({
            "asset": {"version": "2.0"},
            "images": (0..100).map(|_| json!({"uri": "tile.png"})).collect::<Vec<_>>()
        }),
    );
    let limits = Limits {
        max_image_bytes: 64 * 64 * 4 * 10,
        ..Limits::default()
    };
    let error = load_bounded_with(&path, None, 20, limits).expect_err("over max_image_bytes");
    assert!(error.contains("max_image_bytes"), "{error}");
    assert!(load_bounded(&path, None, 20), "within the default cap");
    // The run-3 hang (Suzanne with its images array inflated to 1002 entries naming its two
    // PNGs: each decoded again): images with the same source now decode once.
    std::fs::write(
        dir.join("big.png"),
        sumi_fuzz::seeds::png(512, 512, [9, 9, 9, 255]),
    )
    .expect("png");
    let path = dir.join("aliased-images.gltf");
    write_json(
        &path,
        &json!({
            "asset": {"version": "2.0"},
            "images": (0..1000).map(|_| json!({"uri": "big.png"})).collect::<Vec<_>>()
        }),
    );
    let scene = scene::load(&path, None, &Limits::default()).expect("1000 copies of 1 MiB fit");
    assert_eq!(scene.images.len(), 1000);
    assert!(scene
        .images
        .iter()
        .all(|i| i.rgba8 == scene.images[0].rgba8 && i.width == 512));
    let _ = std::fs::remove_dir_all(&dir);
}

/// 300 inputs from seed 7 over the generated models and a look of the demo model.
#[test]
fn the_mutation_engine_runs_without_findings() {
    let dir = temp("engine");
    let demo = demo();
    // The demo model is left out as a seed, and one look of four kept: a debug build loads
    // the demo model slowly (every look input loads it), and the release fuzzer covers it.
    let seeds: Vec<_> = sumi_fuzz::seeds::load(Some(&demo), None, None)
        .into_iter()
        .filter(|s| s.name.starts_with("gen-") || s.name == "look-1.toml")
        .collect();
    assert_eq!(seeds.len(), 5);
    let config = sumi_fuzz::run::Config {
        seconds: None,
        max_execs: Some(300),
        seed: 7,
        scratch: dir.join("scratch"),
        save: dir.join("found"),
        large: dir.join("found"),
        max_save_bytes: 64 << 10,
        demo: Some(demo),
        hang_after: Duration::from_secs(10),
        limits: Limits::default(),
        verbose: false,
        summary: None,
    };
    let summary = sumi_fuzz::run::fuzz(&config, &seeds);
    let _ = std::fs::remove_dir_all(&dir);
    println!("{}", summary.text());
    assert_eq!(summary.execs, 300);
    assert!(summary.counted, "the counting allocator is installed");
    assert_eq!(
        (summary.panics, summary.hangs, summary.over_limit),
        (0, 0, 0),
        "findings: {:?}",
        summary.findings
    );
    assert!(
        summary.accepted > 0 && summary.refused > 0,
        "{}",
        summary.text()
    );
}

/// Godette (VRM 0.x) with 40 000 more materials and one expression binding each by name:
/// the name look-up per bind was a scan of every material. Skipped without the shared assets.
#[test]
fn vrm0_material_binds_by_name_finish() {
    use serde_json::json;
    let godette = root().join("../shared/assets/vrm0/Godette_vrm_v4.vrm");
    let Ok(data) = std::fs::read(&godette) else {
        eprintln!("skipping: {} not found", godette.display());
        return;
    };
    let (json_bytes, bin) = sumi_fuzz::bytes::split_glb(&data).expect("Godette is GLB");
    let mut doc: serde_json::Value = serde_json::from_slice(json_bytes).expect("Godette JSON");
    let n = 40_000;
    let materials = doc["materials"].as_array_mut().expect("materials");
    materials.extend((0..n).map(|i| json!({"name": format!("fz{i}")})));
    let groups = doc
        .pointer_mut("/extensions/VRM/blendShapeMaster/blendShapeGroups")
        .and_then(serde_json::Value::as_array_mut)
        .expect("blendShapeGroups");
    groups.push(json!({
        "name": "fuzz",
        "presetName": "unknown",
        "binds": [],
        "materialValues": (0..n).map(|i| json!({
            "materialName": format!("fz{i}"), "propertyName": "_Color", "targetValue": [1, 1, 1, 1]
        })).collect::<Vec<_>>()
    }));
    let dir = temp("vrm0-binds");
    let path = dir.join("godette-binds.vrm");
    std::fs::write(&path, sumi_fuzz::seeds::glb_bytes(&doc, bin)).expect("writing");
    assert!(load_bounded(&path, None, 20), "the model stays valid");
    let _ = std::fs::remove_dir_all(&dir);
}
