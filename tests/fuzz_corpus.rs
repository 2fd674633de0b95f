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
    let (tx, rx) = mpsc::channel();
    let (m, l) = (model.to_path_buf(), look.map(Path::to_path_buf));
    std::thread::spawn(move || {
        let result = std::panic::catch_unwind(|| {
            scene::load(&m, l.as_deref(), &Limits::default()).map(|_| ())
        });
        let _ = tx.send(result.map(|r| r.map_err(|e| e.to_string())));
    });
    let shown = format!("{} (look {look:?})", model.display());
    match rx.recv_timeout(Duration::from_secs(secs)) {
        Ok(Ok(result)) => result.is_ok(),
        Ok(Err(_)) => panic!("{shown}: the loader panicked"),
        Err(_) => panic!("{shown}: the loader did not finish in {secs} s"),
    }
}

fn is_model(p: &Path) -> bool {
    matches!(p.extension().and_then(|e| e.to_str()), Some("glb" | "gltf" | "vrm"))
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
        let files = if entry.is_dir() { sorted(&entry) } else { vec![entry] };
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

/// 300 inputs from seed 7 over the generated seeds and the demo model's looks.
#[test]
fn the_mutation_engine_runs_without_findings() {
    let dir = std::env::temp_dir().join(format!("sumi-fuzz-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let demo = demo();
    let seeds = sumi_fuzz::seeds::load(Some(&demo), None, None);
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
    assert!(summary.accepted > 0 && summary.refused > 0, "{}", summary.text());
}
