//! Atomic file writes: a temporary file next to the target, flushed, synced and renamed
//! over it (now, or later by the caller, in order), and the probe that an output folder takes
//! new files.

use anyhow::{Context, Result};
use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, ErrorKind, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// How many names `create_unique` tries when a temporary name is taken (a stale file of an
/// earlier process that had the same id).
const NAME_TRIES: u32 = 16;

/// `dir/.name.tmp-<pid>-<n>`: in the target's folder so the rename never crosses file
/// systems, unique per process and per call so concurrent writers never share one.
fn temp_path(path: &Path) -> Result<PathBuf> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = path
        .file_name()
        .with_context(|| format!("{}: not a file path", path.display()))?;
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    Ok(path.with_file_name(format!(
        ".{}.tmp-{}-{n}",
        name.to_string_lossy(),
        std::process::id()
    )))
}

/// Creates a new temporary sibling of `path` (never opening an existing file).
fn create_unique(path: &Path) -> Result<(PathBuf, File)> {
    let mut tries = 0;
    loop {
        let tmp = temp_path(path)?;
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(file) => return Ok((tmp, file)),
            Err(e) if e.kind() == ErrorKind::AlreadyExists && tries < NAME_TRIES => tries += 1,
            Err(e) => {
                return Err(e).with_context(|| {
                    format!(
                        "{}: cannot create the temporary file {}",
                        path.display(),
                        tmp.display()
                    )
                });
            }
        }
    }
}

/// A finished temporary file that is not in place yet: [`PendingFile::commit`] syncs it and
/// renames it onto its target; dropped uncommitted, it is removed.
pub struct PendingFile {
    tmp: PathBuf,
    path: PathBuf,
    file: Option<File>,
}

impl PendingFile {
    /// Syncs the file and renames it onto its target (replacing what was there); on failure
    /// the temporary file is removed and the target is left as it was.
    pub fn commit(mut self) -> Result<()> {
        let io = |e: std::io::Error| anyhow::Error::new(e).context(self.path.display().to_string());
        if let Some(file) = self.file.take() {
            file.sync_all().map_err(io)?;
        }
        fs::rename(&self.tmp, &self.path).with_context(|| {
            format!(
                "{}: cannot move the finished file into place",
                self.path.display()
            )
        })?;
        self.tmp = PathBuf::new();
        Ok(())
    }
}

impl Drop for PendingFile {
    fn drop(&mut self) {
        if !self.tmp.as_os_str().is_empty() {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// Fills a new temporary file in `path`'s folder with `write` and flushes it, without
/// syncing or renaming it; on failure the temporary file is removed.
pub fn write_pending(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<()>,
) -> Result<PendingFile> {
    let (tmp, file) = create_unique(path)?;
    let mut pending = PendingFile {
        tmp,
        path: path.to_path_buf(),
        file: None,
    };
    let mut out = BufWriter::new(file);
    write(&mut out)?;
    let io = |e: std::io::Error| anyhow::Error::new(e).context(path.display().to_string());
    out.flush().map_err(io)?;
    pending.file = Some(out.into_inner().map_err(|e| io(e.into_error()))?);
    Ok(pending)
}

thread_local! {
    /// Where [`write_atomically`] leaves its files on this thread inside [`deferring_commits`].
    static DEFERRED: std::cell::RefCell<Option<Vec<PendingFile>>> =
        const { std::cell::RefCell::new(None) };
}

/// Runs `f` with every [`write_atomically`] on this thread written but not committed, and
/// returns `f`'s result with those files in the order they were written, for the caller to
/// commit in that order (on another thread, so the syncs overlap the next encoding). When `f`
/// fails its files are removed and none is returned.
pub fn deferring_commits<T>(f: impl FnOnce() -> Result<T>) -> Result<(T, Vec<PendingFile>)> {
    /// Ends the deferral however `f` ends (a panic included), removing what it left.
    struct Deferral;
    impl Drop for Deferral {
        fn drop(&mut self) {
            DEFERRED.with(|d| d.borrow_mut().take());
        }
    }
    DEFERRED.with(|d| *d.borrow_mut() = Some(Vec::new()));
    let deferral = Deferral;
    let result = f();
    let pending = DEFERRED.with(|d| d.borrow_mut().take()).unwrap_or_default();
    drop(deferral);
    result.map(|value| (value, pending))
}

/// Writes `path` atomically: `write` fills a new temporary file in the same folder, which
/// is flushed, synced and renamed onto `path`. On failure the temporary file is removed and
/// `path` is left as it was; readers only ever see the old or the new complete file. Inside
/// [`deferring_commits`] the sync and the rename are left to the caller.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<()>,
) -> Result<()> {
    let pending = write_pending(path, write)?;
    let pending = DEFERRED.with(|d| match d.borrow_mut().as_mut() {
        Some(list) => {
            list.push(pending);
            None
        }
        None => Some(pending),
    });
    match pending {
        Some(p) => p.commit(),
        None => Ok(()),
    }
}

/// Checks that new files can be made in `folder` (it exists, is a folder, and a probe file
/// can be created and removed there), so an unwritable output is refused before any work.
pub fn check_writable_folder(folder: &Path) -> Result<()> {
    let shown = if folder.as_os_str().is_empty() {
        Path::new(".")
    } else {
        folder
    };
    if !shown.exists() {
        anyhow::bail!("{}: the output folder does not exist", shown.display());
    }
    if !shown.is_dir() {
        anyhow::bail!("{}: the output folder is not a folder", shown.display());
    }
    let probe = temp_path(&shown.join("sumi-probe"))?;
    let file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(|e| {
            anyhow::anyhow!(
                "{}: the output folder is not writable: {e}",
                shown.display()
            )
        })?;
    drop(file);
    fs::remove_file(&probe).with_context(|| {
        format!(
            "{}: cannot remove the probe file {}",
            shown.display(),
            probe.display()
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_are_hidden_siblings_unique_per_call() {
        let a = temp_path(Path::new("out/f.exr")).unwrap();
        let b = temp_path(Path::new("out/f.exr")).unwrap();
        assert_ne!(a, b);
        assert_eq!(a.parent(), Some(Path::new("out")));
        let name = a.file_name().unwrap().to_string_lossy().into_owned();
        assert!(
            name.starts_with(".f.exr.tmp-") && name.contains(&std::process::id().to_string()),
            "{name}"
        );
    }

    #[test]
    fn concurrent_writes_of_one_path_never_show_a_torn_file() {
        let dir = std::env::temp_dir().join(format!("sumi-atomic-race-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("shared.bin");
        let contents = [vec![b'a'; 256 << 10], vec![b'b'; 256 << 10]];
        let done = std::sync::atomic::AtomicBool::new(false);
        std::thread::scope(|scope| {
            let writers: Vec<_> = contents
                .iter()
                .map(|content| {
                    let target = &target;
                    scope.spawn(move || {
                        for _ in 0..6 {
                            write_atomically(target, |out| {
                                for chunk in content.chunks(32 << 10) {
                                    out.write_all(chunk)?;
                                    out.flush()?;
                                    std::thread::sleep(std::time::Duration::from_millis(1));
                                }
                                Ok(())
                            })
                            .unwrap();
                        }
                    })
                })
                .collect();
            let reader = scope.spawn(|| {
                while !done.load(Ordering::SeqCst) {
                    if let Ok(bytes) = fs::read(&target) {
                        assert!(contents.contains(&bytes), "torn: {} bytes", bytes.len());
                    }
                }
            });
            for writer in writers {
                writer.join().unwrap();
            }
            done.store(true, Ordering::SeqCst);
            reader.join().unwrap();
        });
        assert!(contents.contains(&fs::read(&target).unwrap()));
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1, "no temporary file");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn deferred_writes_appear_only_when_committed_and_vanish_when_dropped() {
        let dir = std::env::temp_dir().join(format!("sumi-atomic-defer-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("a.bin"), dir.join("b.bin"));
        let ((), mut pending) = deferring_commits(|| {
            write_atomically(&a, |out| Ok(out.write_all(b"a")?))?;
            write_atomically(&b, |out| Ok(out.write_all(b"b")?))
        })
        .unwrap();
        assert_eq!(pending.len(), 2);
        assert!(
            !a.exists() && !b.exists(),
            "nothing in place before the commit"
        );
        let second = pending.pop().unwrap();
        pending.pop().unwrap().commit().unwrap();
        assert_eq!(fs::read(&a).unwrap(), b"a");
        drop(second);
        assert!(!b.exists());
        assert_eq!(
            fs::read_dir(&dir).unwrap().count(),
            1,
            "the dropped file is removed"
        );
        // A failed body leaves nothing, and later writes commit at once again.
        let failed = deferring_commits(|| -> Result<()> {
            write_atomically(&b, |out| Ok(out.write_all(b"b")?))?;
            anyhow::bail!("stopped")
        });
        assert!(failed.is_err());
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        write_atomically(&b, |out| Ok(out.write_all(b"now")?)).unwrap();
        assert_eq!(fs::read(&b).unwrap(), b"now");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_write_leaves_neither_the_target_nor_a_temporary_file() {
        let dir = std::env::temp_dir().join(format!("sumi-atomic-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("x.bin");
        let failed = write_atomically(&target, |out| {
            out.write_all(b"half")?;
            anyhow::bail!("stopped")
        });
        assert!(failed.is_err());
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 0);
        write_atomically(&target, |out| Ok(out.write_all(b"whole")?)).unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"whole");
        check_writable_folder(&dir).unwrap();
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        assert!(check_writable_folder(&target).is_err());
        assert!(check_writable_folder(&dir.join("missing")).is_err());
        fs::remove_dir_all(&dir).unwrap();
    }
}
