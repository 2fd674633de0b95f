//! Ctrl-C (SIGINT) during a render: the first one asks the frame loop to stop after the frame
//! in flight is written; a second one ends the process at once (exit code 130).

use anyhow::{Context, Result};
use std::path::PathBuf;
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

/// What an interrupted render wrote, on one line:
/// `wrote 3 of 200 frames (0..2: out/f_000.exr .. out/f_002.exr)`.
pub fn summary(frames: &[u32], paths: &[PathBuf], total: usize) -> String {
    match (frames, paths) {
        ([first, .., last], [first_path, .., last_path]) => format!(
            "wrote {} of {total} frames ({first}..{last}: {} .. {})",
            frames.len(),
            first_path.display(),
            last_path.display()
        ),
        ([one], [path]) => format!("wrote 1 of {total} frames ({one}: {})", path.display()),
        _ => format!("wrote 0 of {total} frames"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_lists_the_frames_written() {
        let paths: Vec<PathBuf> = ["f_0.exr", "f_1.exr", "f_2.exr"].map(PathBuf::from).into();
        assert_eq!(
            summary(&[0, 1, 2], &paths, 9),
            "wrote 3 of 9 frames (0..2: f_0.exr .. f_2.exr)"
        );
        assert_eq!(
            summary(&[4], &paths[..1], 9),
            "wrote 1 of 9 frames (4: f_0.exr)"
        );
        assert_eq!(summary(&[], &[], 9), "wrote 0 of 9 frames");
    }
}
