//! `manifest.jsonl`: one line per work item (its inputs, its outputs with their SHA-256, its
//! status or one-line error), appended and flushed as items finish so a killed batch loses
//! nothing already written; rewritten sorted at the end. Resuming skips the items whose
//! outputs are all present with the checksums the manifest lists.

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// One output file of an item.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq, Eq)]
pub struct OutputFile {
    /// Path relative to the output folder.
    pub path: String,
    /// SHA-256 of the file, lowercase hex.
    pub sha256: String,
}

/// One manifest line.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct Entry {
    /// Position in the job's work list.
    pub index: usize,
    /// The model file as the job resolved it.
    pub model: String,
    /// The view's index in the job's expanded camera list.
    pub view: usize,
    /// The light setup's preset.
    #[serde(default)]
    pub lights: String,
    /// The pose's name.
    pub pose: String,
    /// `"ok"`, `"error"`, or `"skipped"` (a humanoid pose on a model without a humanoid).
    pub status: String,
    /// The error, one line, when `status` is `"error"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The files written.
    #[serde(default)]
    pub outputs: Vec<OutputFile>,
}

/// SHA-256 of a file, lowercase hex.
pub fn sha256_of(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    Ok(Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// The entries of the manifest at `path` by index (a missing file is empty; a line that does
/// not parse, such as one cut short by a kill, is ignored; a later line for an index wins).
pub fn read(path: &Path) -> BTreeMap<usize, Entry> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return BTreeMap::new();
    };
    text.lines()
        .filter_map(|l| serde_json::from_str::<Entry>(l).ok())
        .map(|e| (e.index, e))
        .collect()
}

/// Whether `entry` is done: skipped (a pose the model cannot take), or written without error
/// and every output present with its checksum.
pub fn is_done(folder: &Path, entry: &Entry) -> bool {
    if entry.status == "skipped" {
        return true;
    }
    entry.status == "ok"
        && !entry.outputs.is_empty()
        && entry
            .outputs
            .iter()
            .all(|o| sha256_of(&folder.join(&o.path)).is_ok_and(|s| s == o.sha256))
}

/// Appends entries to a manifest file, one flushed line each.
pub struct Appender {
    file: std::fs::File,
}

impl Appender {
    /// Opens `path` for appending (created if missing).
    pub fn open(path: &Path) -> Result<Appender> {
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .with_context(|| format!("cannot open the manifest {}", path.display()))?;
        Ok(Appender { file })
    }

    /// Appends `entry` and flushes it to the file.
    pub fn push(&mut self, entry: &Entry) -> Result<()> {
        let mut line = serde_json::to_string(entry)?;
        line.push('\n');
        self.file.write_all(line.as_bytes())?;
        self.file.sync_data()?;
        Ok(())
    }
}

/// Rewrites `path` with `entries` sorted by index, atomically.
pub fn rewrite(path: &Path, entries: &BTreeMap<usize, Entry>) -> Result<()> {
    let mut text = String::new();
    for e in entries.values() {
        text.push_str(&serde_json::to_string(e)?);
        text.push('\n');
    }
    sumi::capture::write_atomically(path, |f| Ok(f.write_all(text.as_bytes())?))
}
