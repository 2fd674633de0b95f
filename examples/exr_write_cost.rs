//! What writing one rendered 1080p frame to EXR costs the writer thread, in CPU time (so
//! the figures hold on a busy machine) and wall time, per compression and data window:
//! `cargo run --release --example exr_write_cost -- MODEL [RUNS]`.

use std::time::Instant;
use sumi::capture::{
    beauty_halves, write_exr_with_halves, DataWindow, ExrCompression, ExrFormat, ExrHeader, Rect,
};
use sumi::gbuffer::camera::View;
use sumi::{FrameRequest, Renderer};

/// CPU time of the calling thread, in milliseconds.
fn thread_cpu_ms() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid timespec for the call to fill.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 * 1e3 + t.tv_nsec as f64 / 1e6
}

/// Median CPU and wall milliseconds of `runs` calls of `f`.
fn measure(runs: usize, mut f: impl FnMut()) -> (f64, f64) {
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (cpu, wall): (Vec<f64>, Vec<f64>) = (0..runs)
        .map(|_| {
            let (c, w) = (thread_cpu_ms(), Instant::now());
            f();
            (thread_cpu_ms() - c, w.elapsed().as_secs_f64() * 1e3)
        })
        .unzip();
    (median(cpu), median(wall))
}

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let model = args.next().expect("model path");
    let runs = args.next().and_then(|r| r.parse().ok()).unwrap_or(7);
    let device = sumi::core::Device::new(&sumi::core::DeviceOptions::default())?;
    let mut renderer = Renderer::load(&device, std::path::Path::new(&model), None)?;
    renderer.set_lights(&sumi::toon::LightRig::key_fill_rim())?;
    let (w, h) = (1920u32, 1080u32);
    let front = renderer.scene().front;
    let yaw = front.x.atan2(front.z);
    let framing = View::framing(&renderer.scene().bounds, yaw, 0.0, 0.61, 1.05, w, h);
    renderer.set_view(&framing)?;
    let frame = renderer.render(&FrameRequest::new(w, h))?;
    let bytes = &frame.beauty_rgba16f;
    let rect = Rect::of(
        DataWindow::Covered,
        w as usize,
        h as usize,
        Some(bytes),
        &[],
    );
    println!(
        "{runs} runs, medians; covered rectangle {}x{} ({:.1} % of the frame)",
        rect.width,
        rect.height,
        (rect.width * rect.height) as f64 * 100.0 / (w * h) as f64
    );
    let (cpu, wall) = measure(runs, || {
        std::hint::black_box(beauty_halves(&frame));
    });
    println!("deinterleave, full frame, push per sample: cpu {cpu:6.2} ms, wall {wall:6.2} ms");
    let (cpu, wall) = measure(runs, || {
        std::hint::black_box(Rect::full(w as usize, h as usize).beauty_planes(bytes, w as usize));
    });
    println!("deinterleave, full frame, in place:       cpu {cpu:6.2} ms, wall {wall:6.2} ms");
    let (cpu, wall) = measure(runs, || {
        std::hint::black_box(Rect::of(
            DataWindow::Covered,
            w as usize,
            h as usize,
            Some(bytes),
            &[],
        ));
    });
    println!("find the covered rectangle:               cpu {cpu:6.2} ms, wall {wall:6.2} ms");
    let header = ExrHeader {
        world_to_camera: [0.0; 16],
        world_to_ndc: [0.0; 16],
        settings: String::new(),
        attributes: Vec::new(),
    };
    let path = std::env::temp_dir().join(format!("exr-write-cost-{}.exr", std::process::id()));
    for compression in [
        ExrCompression::None,
        ExrCompression::Rle,
        ExrCompression::Zip,
        ExrCompression::Piz,
    ] {
        for window in [DataWindow::Full, DataWindow::Covered] {
            let format = ExrFormat {
                float: false,
                compression,
                window,
            };
            let (cpu, wall) = measure(runs, || {
                write_exr_with_halves(&path, w, h, Some(bytes), &[], format, &header).unwrap();
            });
            let size = std::fs::metadata(&path)?.len() as f64 / 1e6;
            println!(
                "write {compression:?} {window:?}: cpu {cpu:6.2} ms, wall {wall:6.2} ms, {size:5.2} MB"
            );
        }
    }
    let _ = std::fs::remove_file(&path);
    Ok(())
}
