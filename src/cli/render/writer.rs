//! Writing frames on background threads, so turning frame N into layers and encoding it
//! overlaps rendering frame N+1, and syncing frame N's files to the disk and moving them into
//! place (in frame order, on a second thread) overlaps encoding frame N+1.

use super::frame_queue::{frame_queue, FrameSender};
use anyhow::{anyhow, Context, Result};
use std::path::PathBuf;
use std::sync::mpsc::{sync_channel, Receiver};
use std::sync::Arc;
use std::thread::JoinHandle;
use sumi::capture::cryptomatte::{cryptomatte_layers, CryptoNames};
use sumi::capture::{
    deferring_commits, downsample, layers, write_exr_layers, write_exr_streamed, write_png, Aov,
    ExrFormat, ExrHeader, Layer, PendingFile, StreamedExr,
};
use sumi::Frame;
use sumi_post::output::display_bytes;
use sumi_post::OutputParams;

/// One file to write: a rendered frame, turned into layers on the writer thread.
pub struct WriteJob {
    /// Where.
    pub path: PathBuf,
    /// The frame as rendered (`supersample` times the output size).
    pub frame: Frame,
    /// AOV layers to add to an EXR.
    pub aovs: Vec<Aov>,
    /// Box-filter factor down to the output size.
    pub supersample: u32,
    /// EXR header.
    pub header: ExrHeader,
    /// Also write a PNG preview next to an EXR (same name, .png).
    pub preview: bool,
    /// The names the Cryptomatte layers hash (when `aovs` has `Aov::Cryptomatte`).
    pub crypto: Option<Arc<CryptoNames>>,
}

/// How files are encoded.
#[derive(Debug, Clone, Copy)]
pub struct Encoding {
    /// How EXR files store their samples.
    pub exr: ExrFormat,
    /// The display transform of PNG files made on the CPU (supersampled frames; else the
    /// GPU's display image is written).
    pub output: OutputParams,
}

/// Written frames a writer holds for the renderer to take back (`Writer::written_frames`,
/// the batch's `ItemWriter::written_frames`); more are dropped.
pub const RETURNED_FRAMES: usize = 4;

/// A writer thread and the queue feeding it (two frames deep), and the thread that commits
/// the written files in order (two frames deep).
pub struct Writer {
    returned: Receiver<Frame>,
    sender: Option<FrameSender<WriteJob>>,
    thread: Option<JoinHandle<Result<()>>>,
    committer: Option<JoinHandle<Result<()>>>,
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

/// Writes `job` now, on this thread (EXR with its layers, or PNG; each file atomically).
pub fn write_job(job: &WriteJob, encoding: Encoding) -> Result<()> {
    let n = job.supersample.max(1);
    let (width, height) = (job.frame.width / n, job.frame.height / n);
    let is_png = job
        .path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let png = |path: &std::path::Path| {
        if let (1, Some(display)) = (n, job.frame.display.as_ref()) {
            return write_png(path, width, height, display);
        }
        let full = downsample(
            &layers(&job.frame, &[]),
            job.frame.width,
            job.frame.height,
            n,
        );
        let pixels = full.first().map(beauty_pixels).unwrap_or_default();
        let bytes: Vec<u8> = pixels
            .iter()
            .flat_map(|p| display_bytes(glam::Vec4::from(*p), &encoding.output))
            .collect();
        write_png(path, width, height, &bytes)
    };
    if is_png {
        return png(&job.path);
    }
    let crypto_names = job
        .crypto
        .as_deref()
        .filter(|_| job.aovs.contains(&Aov::Cryptomatte) && job.frame.ids.is_some());
    if n == 1 && !encoding.exr.float {
        // The beauty goes to the file as the half floats the GPU wrote, and each block's
        // AOV samples are made as it is written (no full-frame planes).
        let content = StreamedExr {
            frame: &job.frame,
            aovs: &job.aovs,
            crypto: crypto_names,
        };
        write_exr_streamed(&job.path, &content, encoding.exr, &job.header)?;
    } else {
        let mut header = job.header.clone();
        let full = layers(&job.frame, &job.aovs);
        let mut all = downsample(&full, job.frame.width, job.frame.height, n);
        if let (Some(names), Some(ids)) = (crypto_names, &job.frame.ids) {
            let (layers, attributes) =
                cryptomatte_layers(ids, names, width as usize, height as usize, n as usize);
            header.attributes.extend(attributes);
            all.extend(layers);
        }
        write_exr_layers(&job.path, width, height, &all, encoding.exr, &header)?;
    }
    if job.preview {
        png(&job.path.with_extension("png"))?;
    }
    Ok(())
}

impl Writer {
    /// Starts the writer thread (`sumi-writer`, at a lower priority than the renderer's) and
    /// the committer (`sumi-commit`), which syncs and renames each frame's files in frame
    /// order. A frame is in place only when every earlier one is: after the first failure
    /// (written or committed) no later frame's file appears.
    pub fn start(encoding: Encoding) -> Result<Writer> {
        let (sender, receiver) = frame_queue::<WriteJob>(2);
        let (give_back, returned) = sync_channel::<Frame>(RETURNED_FRAMES);
        let (commits, written) = sync_channel::<Vec<PendingFile>>(2);
        let committer = std::thread::Builder::new()
            .name("sumi-commit".into())
            .spawn(move || -> Result<()> {
                for files in written {
                    for file in files {
                        file.commit()?;
                    }
                }
                Ok(())
            })
            .context("cannot start the writer's commit thread")?;
        let thread = std::thread::Builder::new()
            .name("sumi-writer".into())
            .spawn(move || -> Result<()> {
                for job in receiver.into_writer_iter() {
                    let ((), files) = deferring_commits(|| write_job(&job, encoding))?;
                    if commits.send(files).is_err() {
                        // The committer failed: its error is the one to report.
                        break;
                    }
                    // Nobody taking them back (or too many waiting) just drops the frame.
                    let _ = give_back.try_send(job.frame);
                }
                Ok(())
            })
            .context("cannot start the writer thread")?;
        Ok(Writer {
            returned,
            sender: Some(sender),
            thread: Some(thread),
            committer: Some(committer),
        })
    }

    /// The frames written since the last call, for [`sumi::Renderer::recycle`]: their
    /// buffers take the next frames' readbacks.
    pub fn written_frames(&self) -> impl Iterator<Item = Frame> + '_ {
        self.returned.try_iter()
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

    /// Waits for every queued frame to be written and in place; returns the first error
    /// (the committer's first: it concerns an earlier frame than the writer's).
    pub fn finish(&mut self) -> Result<()> {
        self.sender = None;
        let join = |thread: Option<JoinHandle<Result<()>>>, what: &str| match thread
            .map(JoinHandle::join)
        {
            Some(Ok(result)) => result,
            Some(Err(_)) => Err(anyhow!("the {what} thread panicked")),
            None => Ok(()),
        };
        let written = join(self.thread.take(), "writer");
        let committed = join(self.committer.take(), "writer's commit");
        committed.and(written)
    }
}

impl Drop for Writer {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}
