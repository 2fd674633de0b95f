//! `sumi render`, `inspect` and `bench` refuse frames that cannot fit the device (lavapipe:
//! one 2 GiB heap, images up to 16384) quickly, with one line stating the size, the
//! estimate and the limit, and write nothing.

use std::path::PathBuf;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn demo() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("assets/demo.glb")
        .to_string_lossy()
        .into_owned()
}

/// Runs sumi; returns its output and how long it took.
fn sumi(args: &[&str]) -> (Output, Duration) {
    let start = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_sumi"))
        .env("SUMI_VALIDATION", "1")
        .env("SUMI_PIPELINE_CACHE", "0")
        .args(args)
        .output()
        .unwrap();
    (out, start.elapsed())
}

/// The one-line error of a refused run.
fn refusal(out: &Output) -> String {
    assert!(!out.status.success(), "the frame was not refused");
    let err = String::from_utf8_lossy(&out.stderr).trim().to_string();
    let lines: Vec<&str> = err.lines().filter(|l| !l.contains("INFO")).collect();
    assert_eq!(lines.len(), 1, "one line: {err}");
    lines[0].to_string()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sumi-budget-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_frame_over_the_heap_is_refused_quickly_with_the_estimate() {
    let dir = scratch("heap");
    let out = dir.join("big.exr");
    let (output, took) = sumi(&[
        "render",
        &demo(),
        "--size",
        "16384x16384",
        "-o",
        &out.to_string_lossy(),
    ]);
    let line = refusal(&output);
    assert!(
        line.contains("16384x16384: the frame needs an estimated")
            && line.contains("GiB of device memory; the device heap holds 2.0 GiB"),
        "{line}"
    );
    assert!(took < Duration::from_secs(60), "refused after {took:?}");
    assert!(!out.exists(), "nothing is written");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_inspector_and_the_benchmark_are_refused_too() {
    let (output, _) = sumi(&[
        "inspect",
        &demo(),
        "--size",
        "16384x16384",
        "--pixel",
        "8,8",
    ]);
    let line = refusal(&output);
    assert!(
        line.contains("16384x16384: the frame needs an estimated"),
        "{line}"
    );
    let (output, _) = sumi(&[
        "bench",
        "--model",
        &demo(),
        "--size",
        "16384x16384",
        "--frames",
        "1",
        "--warmup",
        "0",
    ]);
    let line = refusal(&output);
    assert!(line.contains("the device heap holds"), "{line}");
}

#[test]
fn a_side_above_max_image_dimension_is_refused() {
    let dir = scratch("side");
    let out = dir.join("wide.exr");
    let (output, took) = sumi(&[
        "render",
        &demo(),
        "--size",
        "8192x8192",
        "--supersample",
        "4",
        "-o",
        &out.to_string_lossy(),
    ]);
    let line = refusal(&output);
    assert!(
        line.contains("8192x8192") && line.contains("16384"),
        "{line}"
    );
    assert!(took < Duration::from_secs(60), "refused after {took:?}");
    assert!(!out.exists(), "nothing is written");
    let _ = std::fs::remove_dir_all(&dir);
}
