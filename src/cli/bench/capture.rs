//! `sumi bench --model M --capture N`: capture throughput. N frames of a turntable rendered
//! and read back (render only), then the same N frames also written to EXR through the
//! background writer of `sumi render`, in alternated rounds; plus the time from nothing
//! (device creation) to the first frame on disk.

use super::super::render::writer::{Encoding, WriteJob, Writer};
use super::{BenchArgs, Row};
use anyhow::{Context, Result};
use std::path::Path;
use std::time::Instant;
use sumi::capture::{ExrCompression, ExrFormat, ExrHeader};
use sumi::{FrameRequest, Renderer};
use sumi_core::{Device, DeviceOptions};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::motion::MotionPlayer;
use sumi_toon::LightRig;

fn header() -> ExrHeader {
    ExrHeader {
        world_to_camera: [0.0; 16],
        world_to_ndc: [0.0; 16],
        settings: "bench".into(),
        attributes: Vec::new(),
    }
}

fn job(path: std::path::PathBuf, frame: sumi::Frame) -> WriteJob {
    WriteJob {
        path,
        frame,
        aovs: Vec::new(),
        supersample: 1,
        header: header(),
        preview: false,
        crypto: None,
    }
}

/// The view of frame `frame` of a `frames`-frame turntable around the model's front.
pub(super) fn turntable_view(
    renderer: &Renderer,
    frame: usize,
    frames: usize,
    w: u32,
    h: u32,
) -> View {
    let front = renderer.scene().front;
    let yaw = front.x.atan2(front.z) + frame as f32 / frames.max(1) as f32 * std::f32::consts::TAU;
    View::framing(
        &renderer.scene().bounds,
        yaw,
        0.0,
        35f32.to_radians(),
        1.05,
        w,
        h,
    )
}

/// Rounds of the capture measurement: each renders the turntable without writing, then
/// renders and writes it; the ratio is taken within each round (the machine's speed drifts
/// between rounds more than between the two halves of one) and its median reported.
const CAPTURE_ROUNDS: usize = 3;

/// Measures capture throughput (medians over [`CAPTURE_ROUNDS`] alternated rounds); returns
/// rows for the report.
pub fn run(
    args: &BenchArgs,
    model: &Path,
    frames: usize,
    compression: ExrCompression,
) -> Result<Vec<Row>> {
    let (w, h) = args.frame_size();
    let dir = std::env::temp_dir().join(format!("sumi-bench-capture-{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let encoding = Encoding {
        exr: ExrFormat {
            float: false,
            compression,
            window: args.data_window,
        },
        output: sumi_post::OutputParams::default(),
    };
    // As `sumi render` writing EXR: no display image (only PNG output and previews make it).
    let mut request = FrameRequest::new(w, h);
    request.post.output.enabled = false;

    // Startup: device, load, upload, pipelines, first frame, first file written.
    let start = Instant::now();
    let device = Device::new(&DeviceOptions::default()).context("creating the Vulkan device")?;
    let mut renderer = crate::cli::look::load_renderer(&device, model, args.look.as_ref())?;
    renderer.set_lights(&LightRig::key_fill_rim())?;
    renderer.set_view(&turntable_view(&renderer, 0, frames, w, h))?;
    let first = renderer.render(&request)?;
    let mut writer = Writer::start(encoding)?;
    writer.push(job(dir.join("first.exr"), first))?;
    writer.finish()?;
    let startup = start.elapsed().as_secs_f64() * 1e3;

    let mut motion = match args.motion.spec(renderer.scene())? {
        Some(spec) => Some(MotionPlayer::new(renderer.scene(), spec)?),
        None => None,
    };
    let mut pose = |renderer: &mut Renderer, f: usize| -> Result<()> {
        if let Some(player) = &mut motion {
            let pose = player.pose_at(renderer.scene(), f as f32 / super::BENCH_FPS, None)?;
            renderer.set_pose(&pose)?;
        }
        Ok(())
    };
    let (mut render_fps, mut capture_fps, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for round in 0..CAPTURE_ROUNDS {
        let render_only = Instant::now();
        for f in 0..frames {
            renderer.set_view(&turntable_view(&renderer, f, frames, w, h))?;
            pose(&mut renderer, f)?;
            let frame = std::hint::black_box(renderer.render(&request)?);
            renderer.recycle(frame);
        }
        let rendered = frames as f64 / render_only.elapsed().as_secs_f64();

        let folder = dir.join(format!("round{round}"));
        std::fs::create_dir_all(&folder)
            .with_context(|| format!("{}: cannot create", folder.display()))?;
        let capture = Instant::now();
        let mut writer = Writer::start(encoding)?;
        for f in 0..frames {
            renderer.set_view(&turntable_view(&renderer, f, frames, w, h))?;
            pose(&mut renderer, f)?;
            for written in writer.written_frames() {
                renderer.recycle(written);
            }
            let frame = renderer.render(&request)?;
            writer.push(job(folder.join(format!("turn_{f:04}.exr")), frame))?;
        }
        writer.finish()?;
        let captured = frames as f64 / capture.elapsed().as_secs_f64();
        for written in writer.written_frames() {
            renderer.recycle(written);
        }
        let _ = std::fs::remove_dir_all(&folder);
        render_fps.push(rendered);
        capture_fps.push(captured);
        ratios.push(captured / rendered);
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(vec![
        Row::new("startup to first EXR on disk (ms)", vec![startup]),
        Row::new(
            format!("render-only turntable ({frames} frames, fps)"),
            render_fps,
        ),
        Row::new(
            format!(
                "capture to EXR {compression:?} {:?} ({frames} frames, fps)",
                args.data_window
            ),
            capture_fps,
        ),
        Row::new("capture / render-only (ratio)", ratios),
    ])
}
