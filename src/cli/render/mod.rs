//! `sumi render`: frames of a model to EXR (multi-layer AOVs) or PNG, single stills, frame
//! ranges and turntables, written on a background thread while the next frame renders.
//! The output folder is probed before rendering; Ctrl-C stops a sequence after the frame in
//! flight is written (exit code 130); `docs/faults.md` says what each fault does.

mod frame_queue;
mod frames;
mod interrupt;
mod output;
mod priority;
mod values;
pub(crate) mod writer;

use super::view_args::{CameraArgs, LightArgs};
use anyhow::{Context, Result};
use frames::{frame_path, parse_range, FrameRange};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use sumi::auto_look::LookChoice;
use sumi::capture::cryptomatte::CryptoNames;
use sumi::capture::{Aov, DataWindow, ExrCompression, ExrFormat, ExrHeader};
use sumi::FrameRequest;
use sumi_core::{Device, DeviceOptions};
use sumi_gbuffer::scene::motion::MotionPlayer;
use sumi_gbuffer::scene::Pose;
use sumi_post::{PostSettings, Tonemap};
use writer::{Encoding, WriteJob, Writer};

/// Arguments of `sumi render`.
#[derive(clap::Args)]
pub struct RenderArgs {
    /// The model: glTF (.gltf with its files), GLB or VRM.
    input: PathBuf,
    /// The look: a look file (TOML) assigning toon materials by material-name globs, or
    /// `auto` to infer one from the model (cached by the file's hash).
    #[arg(long)]
    look: Option<LookChoice>,
    /// Output file, .exr (scene-linear) or .png (display-transformed); several frames need a
    /// `#` run in the name for the zero-padded frame number, e.g. `out/turn_###.exr`.
    #[arg(short, long)]
    output: PathBuf,
    /// Image size `WIDTHxHEIGHT`, each side 1..=16384 (times `--supersample` within the
    /// device's largest image, 16384 on lavapipe, and its memory).
    #[arg(long, default_value = "1920x1080", value_parser = super::parse_size)]
    size: (u32, u32),
    #[command(flatten)]
    camera: CameraArgs,
    #[command(flatten)]
    light: LightArgs,
    /// Frames to render, `A..B` inclusive or one frame `N` (frames of a turntable, or
    /// repeated stills): frame numbers 0..=999999, at most 100000 frames.
    #[arg(long, value_name = "A..B", value_parser = parse_range)]
    frames: Option<FrameRange>,
    /// A turntable of N frames, 1..=100000: the camera orbits a full turn (light rig fixed).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(values::TURNTABLE_FRAMES))]
    turntable: Option<u32>,
    /// Scene time of frame 0 in seconds (drives MToon UV animation), 0..=86400.
    #[arg(long, default_value_t = 0.0, value_parser = super::parse_time)]
    time: f32,
    /// Frames per second of a frame range: frame N is at `--time` + N / fps, 1..=1000.
    #[arg(long, default_value_t = 30.0, value_parser = super::parse_fps)]
    fps: f32,
    /// AOV layers to add to EXR files (comma separated).
    #[arg(long, value_enum, value_delimiter = ',')]
    aov: Vec<Aov>,
    /// Every AOV.
    #[arg(long, conflicts_with = "aov")]
    all_aovs: bool,
    /// Render N times larger and box-filter down (anti-aliased stills), 1..=8.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(values::SUPERSAMPLE))]
    supersample: u32,
    /// 32-bit float EXR channels instead of half.
    #[arg(long)]
    float: bool,
    /// EXR compression (all lossless).
    #[arg(long, value_enum, default_value = "rle")]
    compression: ExrCompression,
    /// The EXR data window: `covered`, the rectangle holding every pixel that is not
    /// transparent black (readers take the rest of the frame as 0), or the `full` frame.
    #[arg(long, value_enum, default_value = "covered")]
    data_window: DataWindow,
    /// Also write a PNG preview next to each EXR.
    #[arg(long)]
    preview: bool,
    /// Exposure of the display transform (PNG), in stops, -32..=32.
    #[arg(long, value_name = "STOPS", default_value_t = 0.0, allow_hyphen_values = true, value_parser = values::parse_exposure)]
    exposure: f32,
    /// Tone mapping of the display transform (PNG); EXR stays scene-linear.
    #[arg(long, value_enum, default_value = "none")]
    tonemap: TonemapArg,
    /// Composite PNG output over this sRGB colour, `RRGGBB` hex (e.g. 808080); default: a
    /// transparent background. EXR output keeps its alpha.
    #[arg(long, value_parser = parse_hex_color)]
    background: Option<glam::Vec3>,
    #[command(flatten)]
    features: FeatureArgs,
    #[command(flatten)]
    motion: super::motion_args::MotionArgs,
}

/// Display curve choices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TonemapArg {
    /// Clamp (flat toon colours stay exact).
    None,
    /// ACES fitted.
    Aces,
    /// AgX.
    Agx,
}

/// Per-feature switches.
#[derive(clap::Args, Debug, Clone)]
pub struct FeatureArgs {
    /// No lines at all (post outlines and MToon hull outlines).
    #[arg(long)]
    no_outlines: bool,
    /// No inner (normal-crease) lines.
    #[arg(long)]
    no_inner_lines: bool,
    /// No colour lines from the lines mask.
    #[arg(long)]
    no_color_lines: bool,
    /// No eyebrows through hair.
    #[arg(long)]
    no_eyebrows: bool,
    /// No hair shadow on the face.
    #[arg(long)]
    no_hair_shadow: bool,
    /// Outline width multiplier, 0..=16.
    #[arg(long, value_name = "X", default_value_t = 1.0, allow_hyphen_values = true, value_parser = values::parse_line_width)]
    line_width: f32,
}

impl FeatureArgs {
    /// Whether hull outlines are drawn (not with `--no-outlines`).
    pub fn hull_outlines(&self) -> bool {
        !self.no_outlines
    }

    /// The post settings these switches give.
    pub fn post(&self, exposure: f32, tonemap: TonemapArg) -> PostSettings {
        let mut post = PostSettings::default();
        post.outline.enabled = !self.no_outlines;
        post.outline.inner.enabled = !self.no_inner_lines;
        post.outline.color_lines.enabled = !self.no_color_lines;
        post.outline.outer.width_scale *= self.line_width;
        post.outline.inner.width_scale *= self.line_width;
        post.outline.color_lines.width_scale *= self.line_width;
        post.eyebrow.enabled = !self.no_eyebrows;
        post.hair_shadow.enabled = !self.no_hair_shadow;
        post.output.exposure = exposure;
        post.output.tonemap = match tonemap {
            TonemapArg::None => Tonemap::None,
            TonemapArg::Aces => Tonemap::AcesFitted,
            TonemapArg::Agx => Tonemap::AgX,
        };
        post
    }
}

/// An sRGB `RRGGBB` hex colour (an optional leading `#`), as a linear colour.
fn parse_hex_color(text: &str) -> std::result::Result<glam::Vec3, String> {
    let hex = text.trim().trim_start_matches('#');
    let value = u32::from_str_radix(hex, 16)
        .ok()
        .filter(|_| hex.len() == 6)
        .ok_or_else(|| format!("{text:?} is not an RRGGBB hex colour"))?;
    let linear = |shift: u32| {
        let c = ((value >> shift) & 255) as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    Ok(glam::Vec3::new(linear(16), linear(8), linear(0)))
}

/// Renders the requested frames. A Ctrl-C stops after the frame in flight is written: the
/// frames written are listed on stderr and the process exits with code 130.
pub fn run(args: &RenderArgs) -> Result<()> {
    output::check_output(&args.output)?;
    let frames: Vec<u32> = match (args.frames, args.turntable) {
        (Some(r), _) => (r.first..=r.last).collect(),
        (None, Some(n)) => (0..n).collect(),
        (None, None) => vec![0],
    };
    let paths = frames
        .iter()
        .map(|&f| frame_path(&args.output, f, frames.len()))
        .collect::<Result<Vec<_>>>()?;
    interrupt::install()?;
    let start = std::time::Instant::now();
    let written = render_frames(args, &frames, &paths)?;
    let seconds = start.elapsed().as_secs_f64();
    if interrupt::requested() {
        eprintln!(
            "sumi: interrupted: {}",
            interrupt::summary(&frames[..written], &paths[..written], paths.len())
        );
        std::process::exit(interrupt::EXIT_CODE);
    }
    let (w, h) = args.size;
    match paths.as_slice() {
        [one] => eprintln!("wrote {} ({w}x{h}, {seconds:.2} s)", one.display()),
        many => eprintln!(
            "wrote {} frames to {} ({:.2} frames/s)",
            many.len(),
            folder_of(&args.output).display(),
            many.len() as f64 / seconds
        ),
    }
    Ok(())
}

/// The folder an output path writes into.
fn folder_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Renders and writes `frames` to `paths` in order, until done or interrupted; returns how
/// many were written (every one of them complete).
fn render_frames(args: &RenderArgs, frames: &[u32], paths: &[PathBuf]) -> Result<usize> {
    let device = Device::new(&DeviceOptions::default()).context("creating the Vulkan device")?;
    let mut renderer = crate::cli::look::load_renderer(&device, &args.input, args.look.as_ref())?;
    let (w, h) = args.size;
    let n = args.supersample;
    let rig = args.light.rig(renderer.scene(), args.camera.yaw)?;
    renderer.set_lights(&rig)?;
    let mut motion = match args.motion.spec(renderer.scene())? {
        Some(spec) => Some(MotionPlayer::new(renderer.scene(), spec)?),
        None => None,
    };
    // The camera frames the pose of frame 0 (at `--time`), whichever frames are rendered: a
    // fixed camera over the sequence, the same for every chunk of a range.
    let framing_pose = match &mut motion {
        Some(player) => player.pose_at(renderer.scene(), args.time, None)?,
        None => Pose::rest(renderer.scene()),
    };
    renderer.set_pose(&framing_pose)?;
    let framing_bounds = renderer.bounds();
    let framing_worlds = framing_pose.world_transforms(renderer.scene());
    let mut aovs = if args.all_aovs {
        Aov::ALL.to_vec()
    } else {
        args.aov.clone()
    };
    aovs.sort();
    aovs.dedup();
    let mut post = args.features.post(args.exposure, args.tonemap);
    post.output.background = args.background;
    // The GPU's display image is only for PNG files (the output, or the EXR's preview).
    let png = args
        .output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    post.output.enabled = png || args.preview;
    let request = FrameRequest {
        gbuffer: aovs.iter().any(|a| a.needs_gbuffer()),
        emission: aovs.contains(&Aov::Emission),
        ids: aovs.iter().any(|a| a.needs_ids()),
        gbuffer_targets: Some(sumi::capture::gbuffer_targets(&aovs)),
        hull_outlines: args.features.hull_outlines(),
        post,
        supersample: n,
        ..FrameRequest::new(w * n, h * n)
    };
    let encoding = Encoding {
        exr: ExrFormat {
            float: args.float,
            compression: args.compression,
            window: args.data_window,
        },
        output: post.output,
    };
    let progress = (frames.len() > 1 && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(frames.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} frames {elapsed} eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let crypto = aovs
        .contains(&Aov::Cryptomatte)
        .then(|| std::sync::Arc::new(CryptoNames::of(renderer.scene())));
    let mut writer = Writer::start(encoding)?;
    let mut queued = 0;
    let result = (|| -> Result<()> {
        for (i, (frame, path)) in frames.iter().zip(paths).enumerate() {
            if interrupt::requested() {
                break;
            }
            // The last frame frees the G-buffer and post images before its readbacks are
            // copied: the peak of a still is then their size lower.
            renderer.keep_frame_images(i + 1 < frames.len());
            let turn = match args.turntable {
                Some(t) => *frame as f32 / t as f32,
                None => 0.0,
            };
            let mut view = args.camera.view_posed(
                renderer.scene(),
                &framing_bounds,
                &framing_worlds,
                turn,
                w * n,
                h * n,
            )?;
            view.time = args.time + *frame as f32 / args.fps;
            renderer.set_view(&view)?;
            if let Some(player) = &mut motion {
                let target = args.motion.look_target(&view);
                let pose = player.pose_at(renderer.scene(), view.time, target)?;
                renderer.set_pose(&pose)?;
            }
            for written in writer.written_frames() {
                renderer.recycle(written);
            }
            let rendered = renderer.render(&request)?;
            let header = ExrHeader {
            world_to_camera: view.view.to_cols_array(),
            world_to_ndc: view.view_proj().to_cols_array(),
            settings: format!(
                "renderer=sumi {}\ninput={}\nframe={frame}\ntime={}\nsize={w}x{h}\nsupersample={n}\nlights={:?}\nshadows={}\nyaw={}\npitch={}\nfov={}",
                env!("CARGO_PKG_VERSION"),
                args.input.display(),
                view.time,
                args.light.lights,
                !args.light.no_shadows,
                args.camera.yaw + turn * 360.0,
                args.camera.pitch,
                args.camera.fov
            ),
            attributes: Vec::new(),
        };
            let mut header = header;
            if aovs.contains(&Aov::Bone) {
                header.settings.push('\n');
                header.settings.push_str(&sumi::capture::bone_legend());
            }
            writer.push(WriteJob {
                path: path.clone(),
                frame: rendered,
                aovs: aovs.clone(),
                supersample: n,
                header,
                preview: args.preview,
                crypto: crypto.clone(),
            })?;
            queued += 1;
            if let Some(bar) = &progress {
                bar.inc(1);
            }
        }
        Ok(())
    })();
    // The GPU's images, buffers and textures are no longer needed while the last frames are
    // written.
    drop(renderer);
    let result = result.and_then(|()| writer.finish());
    if let Some(bar) = progress {
        bar.finish_and_clear();
    }
    result.map(|()| queued)
}
