//! `sumi demo`: renders the core demo graph to a file.

use anyhow::{bail, Context, Result};
use std::path::PathBuf;
use sumi::capture::{write_exr, write_png, RgbaImage};
use sumi_core::demo::DemoGraph;
use sumi_core::graph::{GraphExecutor, RenderGraph};
use sumi_core::{Device, DeviceOptions};

/// Arguments of `sumi demo`.
#[derive(clap::Args)]
pub struct DemoArgs {
    /// Output file: `.exr` (scene-linear half float) or `.png` (8-bit).
    #[arg(short, long, default_value = "demo.exr")]
    output: PathBuf,
    /// Image size, multiples of 8.
    #[arg(long, default_value = "1920x1080", value_parser = super::parse_size)]
    size: (u32, u32),
}

/// Renders the demo graph and writes the chosen file.
pub fn run(args: &DemoArgs) -> Result<()> {
    let (width, height) = args.size;
    if width % 8 != 0 || height % 8 != 0 {
        bail!("--size {width}x{height}: the demo needs multiples of 8");
    }
    let ext = args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let exr = match ext.as_deref() {
        Some("exr") => true,
        Some("png") => false,
        _ => bail!(
            "{}: the output must end in .exr or .png",
            args.output.display()
        ),
    };
    let device = Device::new(&DeviceOptions::default()).context("creating the Vulkan device")?;
    let demo = DemoGraph::new(&device)?;
    let mut executor = GraphExecutor::new(&device)?;
    let mut graph = RenderGraph::new();
    let outputs = demo.add_to(&mut graph, width, height)?;
    let png_id = graph.readback(&outputs.output);
    let exr_id = graph.readback(&outputs.combined);
    let frame = executor.run(graph)?;
    if exr {
        let image = RgbaImage::from_rgba16f(width, height, frame.readback(exr_id))?;
        write_exr(&args.output, &image)?;
    } else {
        write_png(&args.output, width, height, frame.readback(png_id))?;
    }
    eprintln!(
        "wrote {} ({width}x{height}, GPU {:.2} ms)",
        args.output.display(),
        frame.total_gpu_ms()
    );
    Ok(())
}
