//! The automatic look's cache: one folder per model file, keyed by the file's SHA-256 and
//! the version of the inference and bakers, holding the look file, its images and the
//! bakers' notes. Entries are made in a temporary folder and renamed into place, so a
//! reader never sees half an entry.

use super::MadeImages;
use anyhow::{Context, Result};
use sha2::{Digest, Sha256};
use std::io::Write;
use std::path::{Path, PathBuf};
use sumi_gbuffer::scene::Limits;

/// The environment variable that moves the cache (default `$XDG_CACHE_HOME/sumi`, else
/// `~/.cache/sumi`).
pub const CACHE_ENV: &str = "SUMI_CACHE_DIR";

/// Bumped whenever the inference or the bakers change what they write.
const VERSION: &str = "auto-look-2";

/// The look file's name in an entry.
pub(super) const LOOK_FILE: &str = "look.toml";
/// The bakers' notes in an entry, one per line.
const NOTES_FILE: &str = "notes.txt";

/// The cache's root folder.
pub fn cache_root() -> PathBuf {
    let from_env = |key: &str| {
        std::env::var_os(key)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    if let Some(dir) = from_env(CACHE_ENV) {
        return dir;
    }
    if let Some(dir) = from_env("XDG_CACHE_HOME") {
        return dir.join("sumi");
    }
    if let Some(home) = from_env("HOME") {
        return home.join(".cache").join("sumi");
    }
    std::env::temp_dir().join("sumi-cache")
}

/// The entry folder of `model` under `root` (it may not exist yet).
pub(super) fn entry_for(model: &Path, limits: &Limits, root: &Path) -> Result<PathBuf> {
    let len = std::fs::metadata(model)
        .with_context(|| format!("reading {}", model.display()))?
        .len();
    anyhow::ensure!(
        len <= limits.max_file_bytes,
        "{}: {len} bytes, over the cap of {} bytes",
        model.display(),
        limits.max_file_bytes
    );
    let bytes = std::fs::read(model).with_context(|| format!("reading {}", model.display()))?;
    let mut hash = Sha256::new();
    hash.update(VERSION.as_bytes());
    hash.update(&bytes);
    let hex: String = hash.finalize().iter().map(|b| format!("{b:02x}")).collect();
    Ok(root.join("auto-look").join(hex))
}

/// The notes stored with an entry.
pub(super) fn read_notes(entry: &Path) -> Vec<String> {
    std::fs::read_to_string(entry.join(NOTES_FILE))
        .map(|t| t.lines().map(str::to_string).collect())
        .unwrap_or_default()
}

/// Stores an entry: the look text, the images and the notes, renamed into place.
pub(super) fn store(entry: &Path, look: &str, made: &MadeImages, notes: &[String]) -> Result<()> {
    let parent = entry
        .parent()
        .context("the cache entry has no parent folder")?;
    std::fs::create_dir_all(parent)
        .with_context(|| format!("creating the cache folder {}", parent.display()))?;
    let staging = parent.join(format!(
        ".{}.{}.tmp",
        entry
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("entry"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&staging);
    std::fs::create_dir(&staging).with_context(|| format!("creating {}", staging.display()))?;
    let fill = || -> Result<()> {
        for image in &made.files {
            write_file(&staging.join(&image.file), &image.png)?;
        }
        write_file(&staging.join(NOTES_FILE), notes.join("\n").as_bytes())?;
        write_file(&staging.join(LOOK_FILE), look.as_bytes())
    };
    if let Err(e) = fill() {
        let _ = std::fs::remove_dir_all(&staging);
        return Err(e);
    }
    if std::fs::rename(&staging, entry).is_err() {
        // Another process stored the same entry first: theirs is as good as ours.
        let _ = std::fs::remove_dir_all(&staging);
        anyhow::ensure!(
            entry.join(LOOK_FILE).is_file(),
            "could not store the automatic look in {}",
            entry.display()
        );
    }
    Ok(())
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut f =
        std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
    f.write_all(bytes)
        .and_then(|()| f.sync_all())
        .with_context(|| format!("writing {}", path.display()))
}
