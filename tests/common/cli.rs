//! Running the `sumi` binary from CLI tests, with validation on.

use std::process::{Command, Output};

/// Runs `sumi ARGS` with `SUMI_VALIDATION=1` (and no persistent pipeline cache) and returns
/// its output.
pub fn sumi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sumi"))
        .env("SUMI_VALIDATION", "1")
        .env("SUMI_PIPELINE_CACHE", "0")
        .args(args)
        .output()
        .expect("the sumi binary runs")
}
