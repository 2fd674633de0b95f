//! Ctrl-C (SIGINT) during a render: the first one asks the frame loop to stop after the frame
//! in flight is written; a second one ends the process at once (exit code 130).

use anyhow::{Context, Result};
use std::sync::atomic::{AtomicBool, Ordering};

/// The exit code of a render stopped by SIGINT (128 + the signal number, as shells report).
pub const EXIT_CODE: i32 = 130;

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Installs the SIGINT handler (once per process).
pub fn install() -> Result<()> {
    ctrlc::set_handler(|| {
        if REQUESTED.swap(true, Ordering::SeqCst) {
            std::process::exit(EXIT_CODE);
        }
    })
    .context("installing the Ctrl-C handler")
}

/// Whether a stop was asked for.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}
