//! `sumi batch` on lavapipe with validation: a job of two models x five views, its outputs,
//! sidecars (a surface point reprojected with the sidecar's matrices lands on its pixel, at
//! its depth, in the OpenCV and the OpenGL conventions) and manifest; shards whose union is
//! byte-identical to one run; resuming after outputs are deleted or corrupted, and after
//! SIGKILLs at random moments; bad job files refused before any rendering.

mod common;

use common::cli::sumi;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const SIZE: usize = 48;

fn fresh_dir(name: &str) -> PathBuf {
    let dir = common::cli::fresh_dir(&format!("batch-{name}"));
    std::fs::create_dir_all(dir.join("models")).unwrap();
    dir
}

/// Two small models and a job over them into `out`.
fn job(dir: &Path, out: &str, extra: &str) -> PathBuf {
    let a = [("Panel", [0.0f32, 0.0, 0.0], 0.5f32, 0.8f32)];
    let b = [
        ("Left", [-0.4f32, 0.0, 0.0], 0.3f32, 0.3f32),
        ("Right", [0.4, 0.1, 0.1], 0.3, 0.5),
    ];
    let two_sided = [r#"{"name":"Panel_mat","doubleSided":true}"#.to_string()];
    std::fs::write(
        dir.join("models/a.glb"),
        common::glb::quads_glb_with_materials(&a, &two_sided),
    )
    .unwrap();
    std::fs::write(dir.join("models/b.glb"), common::glb::quads_glb(&b)).unwrap();
    let text = format!(
        r#"version = 1
output = "{out}"
size = [{SIZE}, {SIZE}]
layers = ["depth", "normal"]
normalize = "unit-box"
{extra}
[[models]]
glob = "models/*.glb"

[[views]]
orbit = {{ count = 3, elevation = 10.0 }}

[[views]]
random = {{ count = 2, seed = 42, yaw = [-30.0, 30.0], pitch = [-10.0, 20.0], distance = [2.0, 3.0], fov = [25.0, 40.0] }}
"#
    );
    let path = dir.join("job.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run(args: &[&str]) -> std::process::Output {
    let mut all = vec!["batch"];
    all.extend_from_slice(args);
    sumi(&all)
}

/// The run succeeded, with no validation message (the loader and writer threads share the
/// device with the render thread).
fn ok(out: &std::process::Output) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let clean = ["VUID", "SYNC-HAZARD", "THREADING"]
        .iter()
        .all(|m| !stderr.contains(m));
    assert!(clean, "{stderr}");
}

/// Every visible file under `dir` (relative path -> bytes), manifests apart; none when the
/// folder does not exist yet (a batch killed before it made it).
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            if p.is_dir() {
                stack.push(p);
            } else if !name.starts_with('.') && !name.starts_with("manifest") {
                let rel = p.strip_prefix(dir).unwrap().to_string_lossy().to_string();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

fn manifest(path: &Path) -> Vec<serde_json::Value> {
    common::cli::read_jsonl(path)
}

/// Channel `name` of an EXR's first layer, indexed by pixel of the full frame.
fn channel(path: &Path, name: &str) -> Vec<f32> {
    let outside = if name == "Z" { f32::INFINITY } else { 0.0 };
    common::forward::exr_frame_channel(path, name, outside)
}

fn matrix(v: &serde_json::Value) -> [[f64; 4]; 4] {
    let mut m = [[0.0; 4]; 4];
    for (r, row) in m.iter_mut().enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = v[r][c].as_f64().unwrap();
        }
    }
    m
}

fn apply(m: &[[f64; 4]; 4], p: [f64; 4]) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (r, o) in out.iter_mut().enumerate() {
        *o = (0..4).map(|c| m[r][c] * p[c]).sum();
    }
    out
}

#[test]
fn a_batch_writes_outputs_sidecars_and_a_manifest_whose_cameras_reproject() {
    let dir = fresh_dir("basic");
    let job = job(&dir, "out", "");
    ok(&run(&[job.to_str().unwrap()]));
    let out = dir.join("out");
    let entries = manifest(&out.join("manifest.jsonl"));
    assert_eq!(entries.len(), 10, "2 models x 5 views");
    for (i, e) in entries.iter().enumerate() {
        assert_eq!(e["index"], i);
        assert_eq!(e["status"], "ok");
        for o in e["outputs"].as_array().unwrap() {
            let path = out.join(o["path"].as_str().unwrap());
            assert!(path.is_file(), "{path:?}");
        }
    }
    // Model a's panel centre (model space (0, 0, 0)) seen by every view of model a.
    for e in &entries[..5] {
        let outputs = e["outputs"].as_array().unwrap();
        let exr = out.join(outputs[0]["path"].as_str().unwrap());
        let json = out.join(outputs[1]["path"].as_str().unwrap());
        let side: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let n = matrix(&side["normalization"]);
        let world = apply(&n, [0.0, 0.0, 0.0, 1.0]);
        let cv = apply(&matrix(&side["world_to_camera_opencv"]), world);
        let k = &side["k"];
        let f = |r: usize, c: usize| k[r][c].as_f64().unwrap();
        let (u, v) = (
            f(0, 0) * cv[0] / cv[2] + f(0, 2),
            f(1, 1) * cv[1] / cv[2] + f(1, 2),
        );
        let gl = apply(&matrix(&side["world_to_camera_opengl"]), world);
        let clip = apply(&matrix(&side["projection_opengl"]), gl);
        let (gx, gy) = (
            (clip[0] / clip[3] + 1.0) * 0.5 * SIZE as f64 - 0.5,
            (1.0 - clip[1] / clip[3]) * 0.5 * SIZE as f64 - 0.5,
        );
        assert!(
            (u - gx).abs() < 1e-3 && (v - gy).abs() < 1e-3,
            "{u},{v} vs {gx},{gy}"
        );
        assert!(
            (cv[2] + gl[2]).abs() < 1e-5,
            "depth along the view in both conventions"
        );
        let px = v.round() as usize * SIZE + u.round() as usize;
        let alpha = channel(&exr, "A");
        assert!(
            alpha[px] > 0.99,
            "{exr:?}: pixel ({u:.1}, {v:.1}) is not covered"
        );
        // Z is the camera depth in the normalised frame, the sidecar's z.
        let z = channel(&exr, "Z")[px] as f64;
        // (within the depth change over the half pixel between the point and the centre)
        assert!((z - cv[2]).abs() < 0.03 * cv[2], "Z {z} vs {}", cv[2]);
        assert!(n[0][0] < 1.0, "the 1.6 m panel is scaled into the unit box");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shards_union_to_the_single_run_and_a_rerun_redoes_only_missing_or_corrupt_outputs() {
    let dir = fresh_dir("shards");
    let whole = job(&dir, "whole", "");
    ok(&run(&[whole.to_str().unwrap()]));
    let sharded = job(&dir, "sharded", "");
    for k in ["1/3", "2/3", "3/3"] {
        ok(&run(&[sharded.to_str().unwrap(), "--shard", k]));
    }
    ok(&run(&[sharded.to_str().unwrap(), "--merge-shards", "3"]));
    assert_eq!(files(&dir.join("whole")), files(&dir.join("sharded")));
    assert_eq!(
        std::fs::read(dir.join("whole/manifest.jsonl")).unwrap(),
        std::fs::read(dir.join("sharded/manifest.jsonl")).unwrap()
    );

    // Resume: one output deleted, one corrupted; the rest is kept as it is.
    let out = dir.join("whole");
    let entries = manifest(&out.join("manifest.jsonl"));
    let gone = out.join(entries[1]["outputs"][0]["path"].as_str().unwrap());
    let bad = out.join(entries[6]["outputs"][1]["path"].as_str().unwrap());
    std::fs::remove_file(&gone).unwrap();
    std::fs::write(&bad, b"{}").unwrap();
    let before = files(&out);
    let whole = job(&dir, "whole", "");
    let rerun = run(&[whole.to_str().unwrap()]);
    ok(&rerun);
    let stderr = String::from_utf8_lossy(&rerun.stderr);
    assert!(stderr.contains("2 written, 8 already done"), "{stderr}");
    let after = files(&out);
    assert_eq!(after, files(&dir.join("sharded")), "restored byte for byte");
    assert_eq!(before.len() + 1, after.len());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_batch_killed_at_random_moments_resumes_to_the_uninterrupted_result() {
    // Three seeds, three SIGKILLs each, then a resume.
    let dir = fresh_dir("kill");
    let reference = job(&dir, "reference", "");
    let start = std::time::Instant::now();
    ok(&run(&[reference.to_str().unwrap()]));
    // Kill moments spread over the length of a whole run.
    let whole_ms = start.elapsed().as_millis().max(200) as u64;
    for (round, first_seed) in [0x5eed_u64, 0xbeef, 0x1234_5678].into_iter().enumerate() {
        let name = format!("killed{round}");
        let killed = job(&dir, &name, "");
        let mut seed = first_seed;
        for _ in 0..3 {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let delay = (seed >> 33) % whole_ms;
            let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sumi"))
                .env("SUMI_VALIDATION", "1")
                .env("SUMI_PIPELINE_CACHE", "0")
                .args(["batch", killed.to_str().unwrap()])
                .stderr(std::process::Stdio::null())
                .spawn()
                .unwrap();
            std::thread::sleep(std::time::Duration::from_millis(delay));
            let _ = child.kill();
            let _ = child.wait();
            // Every visible output is whole: EXRs read, sidecars parse.
            for (file, bytes) in files(&dir.join(&name)) {
                if file.ends_with(".json") {
                    serde_json::from_slice::<serde_json::Value>(&bytes)
                        .unwrap_or_else(|e| panic!("{file}: {e}"));
                } else if file.ends_with(".exr") {
                    exr::prelude::read_all_flat_layers_from_file(dir.join(&name).join(&file))
                        .unwrap_or_else(|e| panic!("{file}: {e}"));
                }
            }
        }
        ok(&run(&[killed.to_str().unwrap()]));
        assert_eq!(
            files(&dir.join("reference")),
            files(&dir.join(&name)),
            "seed {first_seed:#x}"
        );
        assert_eq!(
            std::fs::read(dir.join("reference/manifest.jsonl")).unwrap(),
            std::fs::read(dir.join(&name).join("manifest.jsonl")).unwrap(),
            "seed {first_seed:#x}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The job's `compression` is the EXR files' compression; the pixels are the same.
#[test]
fn the_job_compression_is_the_files_compression() {
    let dir = fresh_dir("compression");
    std::fs::create_dir_all(dir.join("models")).unwrap();
    let rle = job(&dir, "rle", "");
    ok(&run(&[rle.to_str().unwrap()]));
    let none = job(&dir, "none", "compression = \"none\"");
    ok(&run(&[none.to_str().unwrap()]));
    let exr = |out: &str| dir.join(out).join("m0000_a/p00_rest/v0000.exr");
    let compression = |path: &Path| {
        let meta = exr::meta::MetaData::read_from_file(path, false).unwrap();
        meta.headers[0].compression
    };
    assert_eq!(compression(&exr("rle")), exr::compression::Compression::RLE);
    assert_eq!(
        compression(&exr("none")),
        exr::compression::Compression::Uncompressed
    );
    for name in ["R", "A", "Z", "N.X"] {
        let (a, b) = (channel(&exr("rle"), name), channel(&exr("none"), name));
        assert!(
            a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "{name}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_job_files_are_one_line_errors_naming_the_key_before_any_rendering() {
    let dir = fresh_dir("bad");
    let good = std::fs::read_to_string(job(&dir, "out", "")).unwrap();
    let cases: Vec<(String, &str)> = vec![
        (good.replace("layers", "layerz"), "layerz"),
        (
            good.replace("count = 3", "count = 0"),
            "views[0].orbit.count",
        ),
        (
            good.replace("pitch = [-10.0, 20.0]", "pitch = [20.0, -10.0]"),
            "views[1].random.pitch",
        ),
        (
            good.replace("models/*.glb", "nothing/*.vrm"),
            "models[0].glob",
        ),
        (
            good.replace("\"depth\", \"normal\"", "\"depth\", \"cryptic\""),
            "cryptic",
        ),
        (good.replace("version = 1", "version = 7"), "version = 7"),
        (
            good.replace("normalize", "compression = \"lzma\"\nnormalize"),
            "compression",
        ),
        (good.replace("size = [48, 48]", "size = [0, 48]"), "size"),
        (
            good.replace(
                "normalize = \"unit-box\"",
                "normalize = \"unit-box\"\nlook = \"nope.toml\"",
            ),
            "look: ",
        ),
    ];
    for (text, expect) in cases {
        let path = dir.join("bad.toml");
        std::fs::write(&path, &text).unwrap();
        let out = run(&[path.to_str().unwrap()]);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(expect), "{expect}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    // An output folder that cannot take files.
    let blocked = dir.join("blocked");
    std::fs::write(&blocked, b"a file").unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(
        &path,
        good.replace("output = \"out\"", "output = \"blocked/x\""),
    )
    .unwrap();
    let out = run(&[path.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("output"));
    assert!(!dir.join("out").exists(), "nothing rendered");
    let _ = std::fs::remove_dir_all(&dir);
}
