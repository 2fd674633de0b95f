//! Argument parsing and dispatch of the `sumi` subcommands.

mod bake;
mod batch;
mod bench;
mod demo;
mod devices;
mod info;
mod info_vrm;
mod inspect;
mod look;
mod motion_args;
pub(crate) mod render;
mod view_args;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// sumi: a headless deferred toon renderer on Vulkan.
#[derive(Parser)]
#[command(name = "sumi", version, about)]
struct Cli {
    /// More log output (-v info, -vv debug).
    #[arg(short, long, global = true, action = clap::ArgAction::Count)]
    verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a glTF / GLB / VRM model to EXR (with AOV layers) or PNG.
    Render(render::RenderArgs),
    /// Print one pixel's decoded G-buffer and lit value (the pixel inspector).
    Inspect(inspect::InspectArgs),
    /// Print a model's materials, shading models, heads, lights and cameras.
    Info(info::InfoArgs),
    /// Render the core demo graph (G-buffer, compute, full-screen pass) to EXR or PNG.
    Demo(demo::DemoArgs),
    /// Measure per-pass GPU time and graph compile/record cost.
    Bench(bench::BenchArgs),
    /// Render a batch job: models x views x poses with camera sidecars and a manifest.
    Batch(batch::BatchArgs),
    /// List the Vulkan devices and which one sumi would pick.
    Devices,
    /// Write a model's automatic toon look (`--auto`) as an editable look file.
    Look(look::LookArgs),
    /// Bake maps from a model's own meshes (`face`: the face shadow map).
    Bake(bake::BakeArgs),
}

/// Parses a `WIDTHxHEIGHT` size.
pub(crate) fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("{text:?} is not WIDTHxHEIGHT"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<u32>()
            .map_err(|_| format!("{text:?} is not WIDTHxHEIGHT"))
    };
    let (w, h) = (parse(w)?, parse(h)?);
    if w == 0 || h == 0 || w > 16384 || h > 16384 {
        return Err(format!("{text:?}: each side must be 1..=16384"));
    }
    Ok((w, h))
}

/// A finite number in `min..=max`, for clap value parsers.
pub(crate) fn parse_ranged(text: &str, min: f32, max: f32) -> Result<f32, String> {
    let v: f32 = text
        .trim()
        .parse()
        .map_err(|_| format!("{text:?} is not a number"))?;
    if !v.is_finite() || v < min || v > max {
        return Err(format!(
            "{text:?}: must be a finite number in {min}..={max}"
        ));
    }
    Ok(v)
}

/// A whole number in `min..=max`, for clap value parsers.
pub(crate) fn parse_count(text: &str, min: usize, max: usize) -> Result<usize, String> {
    text.trim()
        .parse::<usize>()
        .ok()
        .filter(|v| (min..=max).contains(v))
        .ok_or_else(|| format!("{text:?}: must be a whole number in {min}..={max}"))
}

/// `--time`: seconds, 0..=86400.
pub(crate) fn parse_time(text: &str) -> Result<f32, String> {
    parse_ranged(text, 0.0, 86400.0)
}

/// `--fps`: frames per second, 1..=1000.
pub(crate) fn parse_fps(text: &str) -> Result<f32, String> {
    parse_ranged(text, 1.0, 1000.0)
}

/// Runs the CLI and maps errors to a one-line message and exit code 1.
pub fn main() -> ExitCode {
    // Before any thread or allocation of the renderer (see `sumi::heap`).
    sumi::heap::keep_freed_memory();
    let cli = Cli::parse();
    let level = match cli.verbose {
        0 => "warn",
        1 => "info",
        _ => "debug",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(level));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .init();
    let result = match cli.command {
        Command::Render(args) => render::run(&args),
        Command::Inspect(args) => inspect::run(&args),
        Command::Info(args) => info::run(&args),
        Command::Demo(args) => demo::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Batch(args) => batch::run(&args),
        Command::Devices => devices::run(),
        Command::Look(args) => look::run(&args),
        Command::Bake(args) => bake::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("sumi: {e:#}");
            ExitCode::FAILURE
        }
    }
}
