//! The batch's writer thread: EXR (and PNG) files, the sidecar and their checksums are
//! written off the render thread, one item behind at most two, and each finished item's
//! manifest entry comes back to the render thread, which appends it to the manifest only
//! once every file of the item is in place.

use super::manifest::{sha256_of, Entry, OutputFile};
use crate::cli::render::writer::{write_job, Encoding, WriteJob, RETURNED_FRAMES};
use anyhow::{anyhow, Context, Result};
use std::path::PathBuf;
use std::sync::mpsc::{channel, sync_channel, Receiver, SyncSender};
use std::thread::JoinHandle;
use sumi::Frame;

/// One item's files to write.
pub struct ItemFiles {
    /// The frame and its EXR (and PNG).
    pub frame: WriteJob,
    /// The sidecar's path and JSON text.
    pub sidecar: (PathBuf, String),
    /// The output folder the manifest's paths are relative to.
    pub root: PathBuf,
    /// The files to checksum, relative to `root`.
    pub files: Vec<String>,
    /// The item's manifest entry, its outputs to be filled in.
    pub entry: Entry,
}

fn write_item(item: ItemFiles, encoding: Encoding, give_back: &SyncSender<Frame>) -> Result<Entry> {
    write_job(&item.frame, encoding)?;
    // Nobody taking it back (or too many waiting) just drops the frame.
    let _ = give_back.try_send(item.frame.frame);
    let (path, text) = &item.sidecar;
    sumi::capture::write_atomically(path, |f| {
        use std::io::Write;
        f.write_all(text.as_bytes())
            .with_context(|| path.display().to_string())
    })?;
    let mut entry = item.entry;
    entry.outputs = item
        .files
        .into_iter()
        .map(|path| {
            let sha256 = sha256_of(&item.root.join(&path))?;
            Ok(OutputFile { path, sha256 })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(entry)
}

/// The writer thread and its two queues.
pub struct ItemWriter {
    sender: Option<SyncSender<ItemFiles>>,
    finished: Receiver<Result<Entry>>,
    returned: Receiver<Frame>,
    thread: Option<JoinHandle<()>>,
}

impl ItemWriter {
    /// Starts the thread.
    pub fn start(encoding: Encoding) -> Result<ItemWriter> {
        let (sender, receiver) = sync_channel::<ItemFiles>(2);
        let (done, finished) = channel();
        let (give_back, returned) = sync_channel::<Frame>(RETURNED_FRAMES);
        let thread = std::thread::Builder::new()
            .name("sumi-batch-writer".into())
            .spawn(move || {
                for item in receiver {
                    let result = write_item(item, encoding, &give_back);
                    let failed = result.is_err();
                    if done.send(result).is_err() || failed {
                        return;
                    }
                }
            })
            .context("cannot start the batch writer thread")?;
        Ok(ItemWriter {
            sender: Some(sender),
            finished,
            returned,
            thread: Some(thread),
        })
    }

    /// Queues an item (blocks while two are waiting).
    pub fn push(&mut self, item: ItemFiles) -> Result<()> {
        let sender = self
            .sender
            .as_ref()
            .ok_or_else(|| anyhow!("the batch writer is closed"))?;
        sender
            .send(item)
            .map_err(|_| anyhow!("the batch writer thread stopped"))
    }

    /// The frames written since the last call, for [`sumi::Renderer::recycle`].
    pub fn written_frames(&self) -> impl Iterator<Item = Frame> + '_ {
        self.returned.try_iter()
    }

    /// The entries of the items written since the last call (an error if a write failed).
    pub fn finished(&mut self) -> Result<Vec<Entry>> {
        self.finished.try_iter().collect()
    }

    /// Waits for every queued item; returns their entries.
    pub fn finish(&mut self) -> Result<Vec<Entry>> {
        self.sender = None;
        let entries: Result<Vec<Entry>> = self.finished.iter().collect();
        if let Some(t) = self.thread.take() {
            t.join()
                .map_err(|_| anyhow!("the batch writer thread panicked"))?;
        }
        entries
    }
}
