//! Running the `sumi` binary from CLI tests, with validation on.

use std::process::{Command, Output};

/// Runs `sumi ARGS` with `SUMI_VALIDATION=1` and returns its output.
pub fn sumi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sumi"))
        .env("SUMI_VALIDATION", "1")
        .args(args)
        .output()
        .expect("the sumi binary runs")
}
