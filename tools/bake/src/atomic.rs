//! Atomic file writes: write a temporary file next to the target, then rename it over.

use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::BakeError;

/// Writes `path` atomically: `write` fills a temporary file in the same folder, which is
/// flushed, synced and renamed onto `path`. On failure the temporary file is removed and
/// `path` is left as it was.
pub(crate) fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<(), BakeError>,
) -> Result<(), BakeError> {
    let tmp = temp_path(path);
    let result = (|| {
        let file = File::create(&tmp).map_err(|e| BakeError::io(&tmp, e))?;
        let mut out = BufWriter::new(file);
        write(&mut out)?;
        out.flush().map_err(|e| BakeError::io(&tmp, e))?;
        let file = out
            .into_inner()
            .map_err(|e| BakeError::io(&tmp, e.into_error()))?;
        file.sync_all().map_err(|e| BakeError::io(&tmp, e))?;
        drop(file);
        fs::rename(&tmp, path).map_err(|e| BakeError::io(path, e))
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// `dir/.name.tmp-<pid>-<n>`: in the target's folder so the rename never crosses file
/// systems, unique per process and per call so concurrent writers never share one.
fn temp_path(path: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".to_owned());
    path.with_file_name(format!(".{name}.tmp-{}-{n}", std::process::id()))
}
