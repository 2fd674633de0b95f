//! Writing frames on a background thread, so encoding frame N overlaps rendering N+1.

use anyhow::{anyhow, Result};
use std::path::PathBuf;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;
use sumi::capture::{display_rgba8, write_exr_layers, write_png, ExrCompression, ExrHeader, Layer};

/// One file to write.
pub struct WriteJob {
    /// Where.
    pub path: PathBuf,
    /// Size.
    pub width: u32,
    /// Size.
    pub height: u32,
    /// Layers (beauty first); for PNG only the beauty is used.
    pub layers: Vec<Layer>,
    /// EXR header.
    pub header: ExrHeader,
    /// Also write a PNG preview next to an EXR (same name, .png).
    pub preview: bool,
}

/// How files are encoded.
#[derive(Debug, Clone, Copy)]
pub struct Encoding {
    /// 32-bit float channels.
    pub float: bool,
    /// EXR compression.
    pub compression: ExrCompression,
    /// Exposure of the PNG display transform, in stops.
    pub exposure: f32,
}

/// A writer thread and the queue feeding it (two frames deep).
pub struct Writer {
    sender: Option<SyncSender<WriteJob>>,
    thread: Option<JoinHandle<Result<()>>>,
}

fn beauty_pixels(layer: &Layer) -> Vec<[f32; 4]> {
    let get = |name: &str| {
        layer
            .channels
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v)
    };
    let (Some(r), Some(g), Some(b), Some(a)) = (get("R"), get("G"), get("B"), get("A")) else {
        return Vec::new();
    };
    (0..r.len()).map(|i| [r[i], g[i], b[i], a[i]]).collect()
}

fn write(job: &WriteJob, encoding: Encoding) -> Result<()> {
    let is_png = job
        .path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let png = |path: &std::path::Path| {
        let pixels = job.layers.first().map(beauty_pixels).unwrap_or_default();
        write_png(
            path,
            job.width,
            job.height,
            &display_rgba8(&pixels, encoding.exposure),
        )
    };
    if is_png {
        return png(&job.path);
    }
    write_exr_layers(
        &job.path,
        job.width,
        job.height,
        &job.layers,
        encoding.float,
        encoding.compression,
        &job.header,
    )?;
    if job.preview {
        png(&job.path.with_extension("png"))?;
    }
    Ok(())
}

impl Writer {
    /// Starts the writer thread.
    pub fn start(encoding: Encoding) -> Writer {
        let (sender, receiver) = sync_channel::<WriteJob>(2);
        let thread = std::thread::spawn(move || -> Result<()> {
            for job in receiver {
                write(&job, encoding)?;
            }
            Ok(())
        });
        Writer {
            sender: Some(sender),
            thread: Some(thread),
        }
    }

    /// Queues a frame (blocks while two frames are already waiting).
    pub fn push(&mut self, job: WriteJob) -> Result<()> {
        let sender = self
            .sender
            .as_ref()
            .ok_or_else(|| anyhow!("writer closed"))?;
        if sender.send(job).is_err() {
            return self.finish().and(Err(anyhow!("the writer thread stopped")));
        }
        Ok(())
    }

    /// Waits for every queued frame to be written; returns the first write error.
    pub fn finish(&mut self) -> Result<()> {
        self.sender = None;
        match self.thread.take().map(JoinHandle::join) {
            Some(Ok(result)) => result,
            Some(Err(_)) => Err(anyhow!("the writer thread panicked")),
            None => Ok(()),
        }
    }
}

impl Drop for Writer {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}
