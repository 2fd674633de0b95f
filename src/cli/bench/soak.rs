//! `sumi bench --soak N`: an N-frame turntable of a model (one shadowed light, every post
//! pass) that records, after every frame, the resident memory, the device's live Vulkan
//! objects, the allocated device memory and the frame time, and reports them at frames 100,
//! N/2 and N with their least-squares slopes after frame 100: whether a long run is flat.

use super::BenchArgs;
use anyhow::{Context, Result};
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;
use sumi::FrameRequest;
use sumi_core::{Device, DeviceOptions};

/// Frame size of a soak unless `--size` says otherwise.
pub const SOAK_SIZE: (u32, u32) = (960, 540);
/// The frame after which a soak is steady (slopes and object creation count from here).
const WARM_FRAMES: usize = 100;
/// The RSS slope (KiB per 1000 frames) below which a run counts as flat.
const FLAT_RSS_KIB_PER_1000: f64 = 1024.0;

/// What was measured after one frame.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Sample {
    /// Frames rendered so far (1-based).
    frame: usize,
    /// Resident set size of the process, KiB (`VmRSS` of `/proc/self/status`).
    rss_kib: u64,
    /// Vulkan objects sumi created on the device and has not destroyed.
    live_objects: u64,
    /// Vulkan objects sumi created on the device so far.
    objects_created: u64,
    /// Device memory held by sumi's images and buffers, bytes.
    allocated_bytes: u64,
    /// Device memory of gpu-allocator's blocks, bytes.
    allocator_capacity_bytes: u64,
    /// Wall time of the frame (view update, render, readback), ms.
    frame_ms: f64,
}

/// Least-squares slopes after the warm-up, per 1000 frames.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Slopes {
    /// Resident memory, KiB per 1000 frames.
    rss_kib: f64,
    /// Live Vulkan objects per 1000 frames.
    live_objects: f64,
    /// Allocated device memory, bytes per 1000 frames.
    allocated_bytes: f64,
    /// Frame time, ms per 1000 frames.
    frame_ms: f64,
}

/// The result of a soak.
#[derive(Serialize)]
pub struct SoakReport {
    device: String,
    model: String,
    size: [u32; 2],
    frames: usize,
    /// The frame the slopes start from.
    warm_frame: usize,
    /// Samples after the warm-up frame, frame N/2 and frame N.
    checkpoints: Vec<Sample>,
    /// Slopes after the warm-up frame.
    slopes_per_1000_frames: Slopes,
    frame_ms_median: f64,
    /// Least and most resident memory after the warm-up frame, KiB.
    rss_kib_range: [u64; 2],
    /// Least and most live Vulkan objects after the warm-up frame.
    live_objects_range: [u64; 2],
    /// Least and most allocated device memory after the warm-up frame, bytes.
    allocated_bytes_range: [u64; 2],
    /// Vulkan objects created after the warm-up frame (steady state: must be 0).
    steady_state_objects_created: u64,
    /// No object created or leaked and no device memory change after the warm-up, and an
    /// RSS slope under 1 MiB per 1000 frames.
    flat: bool,
}

fn rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("VmRSS:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        })
        .unwrap_or(0)
}

/// Slope of `y` over `x` by least squares (0 for fewer than two points).
pub fn slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    if points.len() < 2 {
        return 0.0;
    }
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = points.iter().fold((0.0, 0.0), |(num, den), (x, y)| {
        (num + (x - mx) * (y - my), den + (x - mx) * (x - mx))
    });
    if den == 0.0 {
        0.0
    } else {
        num / den
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[n / 2],
        n => (v[n / 2 - 1] + v[n / 2]) / 2.0,
    }
}

fn default_model() -> PathBuf {
    let here = PathBuf::from("assets/demo.glb");
    if here.is_file() {
        return here;
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/demo.glb")
}

/// Runs the soak of `frames` frames and prints its figures (a table, or JSON).
pub fn run(args: &BenchArgs, frames: usize) -> Result<()> {
    let frames = frames.max(2);
    let (w, h) = args.size.unwrap_or(SOAK_SIZE);
    let model = args.model.clone().unwrap_or_else(default_model);
    let device = Device::new(&DeviceOptions::default()).context("creating the Vulkan device")?;
    let mut renderer = crate::cli::look::load_renderer(&device, &model, args.look.as_ref())?;
    let bounds = renderer.scene().bounds;
    renderer.set_lights(&super::scene::rig(1, true, &bounds))?;
    let request = FrameRequest::new(w, h);
    let warm = WARM_FRAMES.min(frames / 2).max(1);
    let mut samples = Vec::with_capacity(frames);
    for f in 0..frames {
        let start = Instant::now();
        renderer.set_view(&super::capture::turntable_view(&renderer, f, frames, w, h))?;
        std::hint::black_box(renderer.render(&request)?);
        let frame_ms = start.elapsed().as_secs_f64() * 1e3;
        let (_, capacity) = device.allocator_totals();
        samples.push(Sample {
            frame: f + 1,
            rss_kib: rss_kib(),
            live_objects: device.objects_live(),
            objects_created: device.objects_created(),
            allocated_bytes: device.allocated_bytes(),
            allocator_capacity_bytes: capacity,
            frame_ms,
        });
        if !args.json && (f + 1) % (frames / 10).max(1) == 0 {
            eprintln!("soak: frame {}/{frames}", f + 1);
        }
    }
    let report = report(&device, &model, (w, h), &samples, warm);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print(&report);
    }
    Ok(())
}

fn report(
    device: &Device,
    model: &std::path::Path,
    (w, h): (u32, u32),
    samples: &[Sample],
    warm: usize,
) -> SoakReport {
    let frames = samples.len();
    let steady = &samples[warm - 1..];
    let fit = |f: fn(&Sample) -> f64| {
        let points: Vec<(f64, f64)> = steady.iter().map(|s| (s.frame as f64, f(s))).collect();
        slope(&points) * 1000.0
    };
    let slopes = Slopes {
        rss_kib: fit(|s| s.rss_kib as f64),
        live_objects: fit(|s| s.live_objects as f64),
        allocated_bytes: fit(|s| s.allocated_bytes as f64),
        frame_ms: fit(|s| s.frame_ms),
    };
    let created = steady[steady.len() - 1].objects_created - steady[0].objects_created;
    let mut checkpoints: Vec<Sample> = [warm, frames / 2, frames]
        .iter()
        .map(|&f| samples[f.clamp(1, frames) - 1])
        .collect();
    checkpoints.dedup_by_key(|s| s.frame);
    let range = |f: fn(&Sample) -> u64| {
        let values = steady.iter().map(f);
        [values.clone().min().unwrap_or(0), values.max().unwrap_or(0)]
    };
    let (rss, live, allocated) = (
        range(|s| s.rss_kib),
        range(|s| s.live_objects),
        range(|s| s.allocated_bytes),
    );
    let flat = created == 0
        && live[0] == live[1]
        && allocated[0] == allocated[1]
        && slopes.rss_kib.abs() <= FLAT_RSS_KIB_PER_1000;
    SoakReport {
        device: device.name.clone(),
        model: model.display().to_string(),
        size: [w, h],
        frames,
        warm_frame: warm,
        checkpoints,
        slopes_per_1000_frames: slopes,
        frame_ms_median: median(steady.iter().map(|s| s.frame_ms).collect()),
        rss_kib_range: rss,
        live_objects_range: live,
        allocated_bytes_range: allocated,
        steady_state_objects_created: created,
        flat,
    }
}

fn print(r: &SoakReport) {
    println!(
        "soak of {}  device: {}  size: {}x{}  frames: {} (turntable, one shadowed light, every post pass)",
        r.model, r.device, r.size[0], r.size[1], r.frames
    );
    println!(
        "{:>8} {:>10} {:>13} {:>15} {:>15} {:>10}",
        "frame", "RSS MiB", "live objects", "allocated MiB", "allocator MiB", "frame ms"
    );
    let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
    for s in &r.checkpoints {
        println!(
            "{:>8} {:>10.1} {:>13} {:>15.1} {:>15.1} {:>10.2}",
            s.frame,
            s.rss_kib as f64 / 1024.0,
            s.live_objects,
            mib(s.allocated_bytes),
            mib(s.allocator_capacity_bytes),
            s.frame_ms
        );
    }
    let s = &r.slopes_per_1000_frames;
    println!(
        "slopes after frame {} (per 1000 frames): RSS {:+.1} KiB, live objects {:+.2}, allocated {:+.0} bytes, frame time {:+.3} ms",
        r.warm_frame, s.rss_kib, s.live_objects, s.allocated_bytes, s.frame_ms
    );
    println!(
        "after frame {}: frame time median {:.2} ms; RSS {:.1}..{:.1} MiB; live objects {}..{}; allocated {:.1}..{:.1} MiB",
        r.warm_frame,
        r.frame_ms_median,
        r.rss_kib_range[0] as f64 / 1024.0,
        r.rss_kib_range[1] as f64 / 1024.0,
        r.live_objects_range[0],
        r.live_objects_range[1],
        mib(r.allocated_bytes_range[0]),
        mib(r.allocated_bytes_range[1])
    );
    println!(
        "Vulkan objects created after frame {}: {}",
        r.warm_frame, r.steady_state_objects_created
    );
    println!("flat: {}", if r.flat { "yes" } else { "no" });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_line_and_of_a_constant() {
        let line: Vec<(f64, f64)> = (0..10).map(|x| (x as f64, 3.0 * x as f64 + 1.0)).collect();
        assert!((slope(&line) - 3.0).abs() < 1e-9);
        let flat: Vec<(f64, f64)> = (0..10).map(|x| (x as f64, 7.0)).collect();
        assert_eq!(slope(&flat), 0.0);
        assert_eq!(slope(&[(1.0, 2.0)]), 0.0);
    }
}
