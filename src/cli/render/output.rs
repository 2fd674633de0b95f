//! Checks of the output path made before any rendering: the file type, the folder (which
//! must take new files) and the supersampled size.

use anyhow::{bail, Result};
use std::path::Path;
use sumi::capture::check_writable_folder;

/// Refuses an output that cannot be written: not `.exr`/`.png`, a folder that is missing,
/// not a folder or not writable (probed by creating and removing a file there), or a
/// supersampled size over 16384 pixels a side.
pub fn check_output(output: &Path, size: (u32, u32), supersample: u32) -> Result<()> {
    let ext = output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("exr" | "png")) {
        bail!("{}: the output must end in .exr or .png", output.display());
    }
    let folder = output
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    check_writable_folder(folder)?;
    let (w, h) = size;
    if w.saturating_mul(supersample) > 16384 || h.saturating_mul(supersample) > 16384 {
        bail!("--size {w}x{h} with --supersample {supersample} exceeds 16384 pixels");
    }
    Ok(())
}
