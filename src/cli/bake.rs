//! `sumi bake face`: the face shadow map of a model's face material, baked from its own
//! mesh (the same bake `--look auto` caches).

use anyhow::{bail, Context, Result};
use std::path::PathBuf;
use sumi_bake::face_mesh::{bake_face_from_mesh, FaceMeshOptions, HeadProxy};
use sumi_gbuffer::scene::auto::{AutoLook, Role};
use sumi_gbuffer::scene::{self, Limits};

/// Arguments of `sumi bake`.
#[derive(clap::Args)]
pub struct BakeArgs {
    #[command(subcommand)]
    what: BakeWhat,
}

#[derive(clap::Subcommand)]
enum BakeWhat {
    /// The face shadow map (16-bit PNG in the face's UV space) from the face mesh.
    Face(FaceArgs),
}

#[derive(clap::Args)]
struct FaceArgs {
    /// The model.
    input: PathBuf,
    /// The PNG to write.
    #[arg(short, long)]
    output: PathBuf,
    /// The face material (default: the one the automatic look gives the face role).
    #[arg(long)]
    material: Option<String>,
    /// The map's side in texels, 16..=4096.
    #[arg(long, default_value_t = 512, value_parser = |t: &str| super::parse_count(t, 16, 4096))]
    size: usize,
    /// How many light angles (lit masks) the sweep takes, 2..=256.
    #[arg(long, default_value_t = 33, value_parser = |t: &str| super::parse_count(t, 2, 256))]
    steps: usize,
}

/// Bakes and writes.
pub fn run(args: &BakeArgs) -> Result<()> {
    let BakeWhat::Face(args) = &args.what;
    let scene = scene::load(&args.input, None, &Limits::default())?;
    let auto = AutoLook::infer(&scene);
    let head = auto
        .head
        .as_ref()
        .map_err(|why| anyhow::anyhow!("{}: no face shadow map: {why}", args.input.display()))?;
    let material = match &args.material {
        Some(name) => scene.material_by_name(name).with_context(|| {
            format!(
                "--material {name:?}: {} has no such material",
                args.input.display()
            )
        })?,
        None => match auto.with_role(Role::Face).next() {
            Some(m) => m.material,
            None => bail!(
                "{}: no material has the face role; name one with --material",
                args.input.display()
            ),
        },
    };
    let mesh = sumi::auto_look::face_mesh_of(&scene, material, head);
    let name = &scene.materials[material].name;
    let proxy = HeadProxy::from_face_bounds(&mesh)
        .with_context(|| format!("material {name:?}: its mesh has no extent"))?;
    let opts = FaceMeshOptions {
        size: args.size as u32,
        steps: args.steps as u32,
        ..FaceMeshOptions::default()
    };
    let bake = bake_face_from_mesh(&mesh, &proxy, &opts)
        .with_context(|| format!("baking the face shadow map of material {name:?}"))?;
    bake.map
        .to_png16(&args.output)
        .with_context(|| format!("writing {}", args.output.display()))?;
    let r = &bake.report;
    println!(
        "material   {name:?}: {} texels covered, {} overlapping, {} degenerate triangles, \
         {:.1}% without a mirror texel",
        r.covered_texels,
        r.overlapping_texels,
        r.degenerate_triangles,
        r.asymmetry * 100.0
    );
    println!("wrote      {}", args.output.display());
    Ok(())
}
