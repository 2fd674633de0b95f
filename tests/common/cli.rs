//! Running the `sumi` binary from CLI tests, with validation on.

use std::process::{Command, Output};

/// Runs `sumi ARGS` with `SUMI_VALIDATION=1` (and no persistent pipeline cache) and returns
/// its output.
pub fn sumi(args: &[&str]) -> Output {
    sumi_with(args, &[])
}

/// [`sumi`] with extra environment variables.
pub fn sumi_with(args: &[&str], env: &[(&str, &std::path::Path)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_sumi"));
    command
        .env("SUMI_VALIDATION", "1")
        .env("SUMI_PIPELINE_CACHE", "0")
        .args(args);
    for (key, value) in env {
        command.env(key, value);
    }
    command.output().expect("the sumi binary runs")
}

/// [`sumi`], asserting that it succeeded (the assertion message is its stderr).
pub fn sumi_ok(args: &[&str]) -> Output {
    let out = sumi(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A new empty folder under the system's temporary folder, named after `name` and this
/// process.
pub fn fresh_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("sumi-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    dir
}

/// The JSON objects of a JSON-lines file (a batch manifest).
pub fn read_jsonl(path: &std::path::Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .expect("a JSON-lines file")
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect()
}
