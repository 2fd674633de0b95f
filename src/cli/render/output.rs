//! Checks of the output path made before any rendering: the file type and the folder (which
//! must take new files). The supersampled size is checked against the device's limits and
//! memory by the renderer, before the first frame.

use anyhow::{bail, Result};
use std::path::Path;
use sumi::capture::check_writable_folder;

/// Refuses an output that cannot be written: not `.exr`/`.png`, a folder that is missing,
/// not a folder or not writable (probed by creating and removing a file there).
pub fn check_output(output: &Path) -> Result<()> {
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
    Ok(())
}
