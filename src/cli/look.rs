//! `sumi look --auto`: writes the automatic toon look of a model as an editable look file,
//! and the `--look auto|FILE` loading that `render`, `inspect`, `info` and `bench` share.

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use sumi::auto_look::{load_scene, write_auto_look, LoadedScene, LookChoice};
use sumi::Renderer;
use sumi_core::Device;
use sumi_gbuffer::scene::auto::AutoLook;
use sumi_gbuffer::scene::Limits;

/// Arguments of `sumi look`.
#[derive(clap::Args)]
pub struct LookArgs {
    /// Infer the look from the model (roles, head frame, face shadow map, hair band).
    #[arg(long, required = true)]
    auto: bool,
    /// The model.
    input: PathBuf,
    /// The look file to write (its images are written beside it, named after it).
    #[arg(short, long)]
    output: PathBuf,
}

/// Writes the automatic look and prints what was inferred.
pub fn run(args: &LookArgs) -> Result<()> {
    anyhow::ensure!(args.auto, "sumi look: only --auto is supported");
    let (auto, fallbacks) = write_auto_look(&args.input, &args.output, &Limits::default())
        .with_context(|| format!("writing the automatic look of {}", args.input.display()))?;
    print_roles(&auto);
    for line in &fallbacks {
        println!("fallback   {line}");
    }
    println!("wrote      {}", args.output.display());
    Ok(())
}

/// Loads `input` with `look` and prints each fallback of an automatic look as a warning.
pub(crate) fn load(input: &Path, look: Option<&LookChoice>) -> Result<LoadedScene> {
    let loaded = load_scene(input, look, &Limits::default())?;
    for line in &loaded.fallbacks {
        eprintln!("sumi: warning: --look auto: {line}");
    }
    Ok(loaded)
}

/// A renderer for `input` with `look`.
pub(crate) fn load_renderer(
    device: &Device,
    input: &Path,
    look: Option<&LookChoice>,
) -> Result<Renderer> {
    let loaded = load(input, look)?;
    Renderer::new(device, loaded.scene)
}

/// Prints the head frame and every material's role with its reason.
pub(crate) fn print_roles(auto: &AutoLook) {
    match &auto.head {
        Ok(h) => println!(
            "head       node {:?} (from {}), front {:.3?}, right {:.3?}",
            h.node_name,
            h.source,
            h.local_front.to_array(),
            h.local_right.to_array()
        ),
        Err(why) => println!("head       none ({why})"),
    }
    for m in &auto.materials {
        let role = m.role.map_or("-", |r| r.name());
        println!(
            "role       [{}] {:?}: {role} ({})",
            m.material, m.name, m.reason
        );
    }
}
