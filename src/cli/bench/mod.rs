//! `sumi bench`: per-pass GPU time (timestamps) and frame wall time, as a table or JSON —
//! of a model's whole toon pipeline (`--model`), or of the core demo graph; `--soak N`: a
//! long turntable that shows whether memory, Vulkan objects and frame time stay flat.

mod capture;
mod demo;
mod scene;
mod soak;

use anyhow::Result;
use serde::Serialize;
use std::path::PathBuf;
use std::time::Duration;

/// How the lighting pass runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LightingArg {
    /// Full-screen triangles, one per shading-model class (stencil-selected).
    Fullscreen,
    /// One full-screen triangle branching on the shading model.
    Unified,
    /// Compute dispatch.
    Compute,
    /// Opaque surfaces lit as they are drawn when nothing reads the G-buffer, else
    /// deferred as `fullscreen` (the default).
    Forward,
}

/// Arguments of `sumi bench`.
#[derive(clap::Args)]
pub struct BenchArgs {
    /// A glTF / GLB / VRM model: measure its whole pipeline (else the core demo graph).
    #[arg(long)]
    model: Option<PathBuf>,
    /// A look file for the model, or `auto`.
    #[arg(long, requires = "model")]
    look: Option<sumi::auto_look::LookChoice>,
    /// Frame size [default: 1920x1080; 960x540 with --soak].
    #[arg(long, value_parser = super::parse_size)]
    size: Option<(u32, u32)>,
    /// The camera, as `sumi render` takes it (e.g. `--fov 30` for the peer's framing).
    #[command(flatten)]
    camera: super::view_args::CameraArgs,
    /// Measured frames (after warm-up), 1..=100000.
    #[arg(long, default_value_t = 20, value_parser = parse_frames)]
    frames: usize,
    /// Warm-up frames, not measured, 0..=10000.
    #[arg(long, default_value_t = 3, allow_hyphen_values = true, value_parser = parse_warmup)]
    warmup: usize,
    /// Number of lights (1 = one directional light; more adds point lights), 1..=64.
    #[arg(long, default_value_t = 1, value_parser = parse_lights)]
    lights: usize,
    /// Shadow map for the main light.
    #[arg(long)]
    shadows: bool,
    /// Without the post passes (outlines, eyebrows, hair shadow, display transform).
    #[arg(long)]
    no_post: bool,
    /// Also make and read back the display image (the output transform of PNG output and
    /// previews); without it the frame ends at the scene-linear image, as for EXR output.
    #[arg(long, conflicts_with = "no_post")]
    display: bool,
    /// Lighting pass implementation.
    #[arg(long, value_enum, default_value = "forward")]
    lighting: LightingArg,
    /// Also measure capture throughput: a turntable of N frames rendered, then rendered and
    /// written to EXR, three rounds alternated (needs --model), 1..=100000.
    #[arg(long, requires = "model", value_parser = parse_frames)]
    capture: Option<usize>,
    /// EXR compression of the capture measurement.
    #[arg(long, value_enum, default_value = "rle")]
    compression: sumi::capture::ExrCompression,
    /// EXR data window of the capture measurement (as `sumi render --data-window`).
    #[arg(long, value_enum, default_value = "covered")]
    data_window: sumi::capture::DataWindow,
    /// Soak: an N-frame turntable of --model (default assets/demo.glb) with one shadowed
    /// light and every post pass; records RSS, live Vulkan objects, allocated device memory
    /// and frame time after each frame, and reports them at frames 100, N/2 and N with
    /// their slopes per 1000 frames after frame 100. N in 1..=1000000.
    #[arg(long, value_name = "N", conflicts_with = "capture", value_parser = parse_soak)]
    soak: Option<usize>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Motion, as `sumi render` takes it: measured frame N is at clip time N / 30 s, and
    /// the pose evaluation and upload are reported as `cpu: pose`.
    #[command(flatten)]
    motion: super::motion_args::MotionArgs,
}

/// Frames per second of the benchmarks' clip time.
const BENCH_FPS: f32 = 30.0;

impl BenchArgs {
    /// The frame size: `--size`, else 1920x1080.
    fn frame_size(&self) -> (u32, u32) {
        self.size.unwrap_or((1920, 1080))
    }
}

/// One measured figure: its name and the median over the measured frames, in ms.
#[derive(Serialize)]
pub struct Row {
    name: String,
    median_ms: f64,
    min_ms: f64,
    max_ms: f64,
}

impl Row {
    fn new(name: impl Into<String>, mut values: Vec<f64>) -> Row {
        values.sort_by(f64::total_cmp);
        let n = values.len();
        let median = match n {
            0 => 0.0,
            _ if n % 2 == 1 => values[n / 2],
            _ => (values[n / 2 - 1] + values[n / 2]) / 2.0,
        };
        Row {
            name: name.into(),
            median_ms: median,
            min_ms: values.first().copied().unwrap_or(0.0),
            max_ms: values.last().copied().unwrap_or(0.0),
        }
    }
}

/// What a benchmark run measured.
#[derive(Serialize)]
pub struct Report {
    device: String,
    subject: String,
    size: [u32; 2],
    frames: usize,
    steady_state_objects_created: u64,
    rows: Vec<Row>,
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// Runs the benchmark and prints its table or JSON.
pub fn run(args: &BenchArgs) -> Result<()> {
    if let Some(frames) = args.soak {
        return soak::run(args, frames);
    }
    let mut report = match &args.model {
        Some(model) => scene::run(args, model)?,
        None => demo::run(args)?,
    };
    if let (Some(model), Some(frames)) = (&args.model, args.capture) {
        report
            .rows
            .extend(capture::run(args, model, frames.max(1), args.compression)?);
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!(
        "{}  device: {}  size: {}x{}  frames: {} (after {} warm-up)",
        report.subject, report.device, report.size[0], report.size[1], report.frames, args.warmup
    );
    println!(
        "{:<44} {:>10} {:>10} {:>10}",
        "measure", "median ms", "min", "max"
    );
    for r in &report.rows {
        println!(
            "{:<44} {:>10.3} {:>10.3} {:>10.3}",
            r.name, r.median_ms, r.min_ms, r.max_ms
        );
    }
    println!(
        "Vulkan objects created in steady-state frames: {}",
        report.steady_state_objects_created
    );
    Ok(())
}

fn parse_frames(text: &str) -> Result<usize, String> {
    super::parse_count(text, 1, 100_000)
}

fn parse_warmup(text: &str) -> Result<usize, String> {
    super::parse_count(text, 0, 10_000)
}

fn parse_lights(text: &str) -> Result<usize, String> {
    super::parse_count(text, 1, sumi_toon::gpu_types::MAX_LIGHTS)
}

fn parse_soak(text: &str) -> Result<usize, String> {
    super::parse_count(text, 1, 1_000_000)
}
