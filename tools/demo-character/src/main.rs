//! `sumi-demo-character`: writes the demo character's GLB, and wraps the bakers for artists.
//!
//! ```text
//! sumi-demo-character [OUT.glb]                  write the GLB (default assets/demo.glb)
//! sumi-demo-character sources DIR                write the generated sources (lit masks,
//!                                                ramps.toml) and maps to DIR
//! sumi-demo-character face-map OUT.png MASK.png... [--size WxH] [--blur SIGMA]
//!                                                bake a face shadow map from lit masks
//! sumi-demo-character ramps IN.toml OUT.png      bake a ramp atlas (+ OUT.rows.toml)
//! ```

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use sumi_bake::face_map::{bake_face_map_files, FaceMapOptions};
use sumi_demo_character::textures as tex;

const USAGE: &str = "usage:
  sumi-demo-character [OUT.glb]                      write the demo character (default assets/demo.glb)
  sumi-demo-character sources DIR                    write its lit masks, ramps.toml and baked maps to DIR
  sumi-demo-character face-map OUT.png MASK.png... [--size WxH] [--blur SIGMA]
  sumi-demo-character ramps IN.toml OUT.png          bake a ramp atlas and its OUT.rows.toml";

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("-h" | "--help") => {
            println!("{USAGE}");
            Ok(())
        }
        Some("sources") => match &args[1..] {
            [dir] => sources(Path::new(dir)),
            _ => bail!("{USAGE}"),
        },
        Some("face-map") => face_map(&args[1..]),
        Some("ramps") => match &args[1..] {
            [input, output] => {
                let atlas = sumi_bake::ramp::bake_ramp_file(input, output)?;
                println!(
                    "wrote {output} ({}x{}, rows {:?}) and {}",
                    atlas.width,
                    atlas.height(),
                    atlas.names,
                    sumi_bake::ramp::sidecar_path(output).display()
                );
                Ok(())
            }
            _ => bail!("{USAGE}"),
        },
        Some(flag) if flag.starts_with('-') => bail!("unknown option {flag}\n{USAGE}"),
        Some(out) if args.len() == 1 => write_glb(Path::new(out)),
        None => write_glb(Path::new("assets/demo.glb")),
        Some(_) => bail!("{USAGE}"),
    }
}

fn write_glb(path: &Path) -> Result<()> {
    let (bytes, stats) = sumi_demo_character::build_with_stats()?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let tmp = path.with_extension("glb.tmp");
    std::fs::write(&tmp, &bytes).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    println!(
        "wrote {} ({} bytes, {} triangles, {} vertices)",
        path.display(),
        stats.bytes,
        stats.triangles,
        stats.vertices
    );
    Ok(())
}

fn sources(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let write = |name: &str, bytes: &[u8]| -> Result<PathBuf> {
        let p = dir.join(name);
        std::fs::write(&p, bytes).with_context(|| format!("writing {}", p.display()))?;
        Ok(p)
    };
    for (i, mask) in tex::face_masks().iter().enumerate() {
        write(&format!("face_lit_{i}.png"), &tex::mask_png(mask)?)?;
    }
    let map = tex::face_shadow_map()?;
    write("face_shadow_map.png", &tex::face_map_png(&map)?)?;
    write("ramps.toml", tex::RAMPS_TOML.as_bytes())?;
    let atlas = tex::ramp_atlas()?;
    write("ramps.png", &tex::ramp_png(&atlas)?)?;
    write("ramps.rows.toml", atlas.rows().to_toml_string().as_bytes())?;
    println!(
        "wrote {} lit masks, face_shadow_map.png, ramps.toml, ramps.png and ramps.rows.toml to {}",
        tex::FACE_MASK_COUNT,
        dir.display()
    );
    Ok(())
}

fn face_map(args: &[String]) -> Result<()> {
    let mut opts = FaceMapOptions::default();
    let mut paths = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--size" => {
                let v = it.next().context("--size needs WxH")?;
                let (w, h) = v.split_once('x').context("--size needs WxH")?;
                opts.size = Some((w.parse()?, h.parse()?));
            }
            "--blur" => {
                opts.blur_sigma = it.next().context("--blur needs a number")?.parse()?;
            }
            flag if flag.starts_with("--") => bail!("unknown option {flag}\n{USAGE}"),
            p => paths.push(p.to_owned()),
        }
    }
    let Some((out, masks)) = paths.split_first() else {
        bail!("{USAGE}");
    };
    let map = bake_face_map_files(masks, &opts)?;
    if !map.report.is_monotone() {
        eprintln!(
            "warning: {} texels are lit in one mask but not in the next (per pair: {:?})",
            map.report.non_monotone_total(),
            map.report.non_monotone
        );
    }
    map.to_png16(out)?;
    println!("wrote {out} ({}x{})", map.width, map.height);
    Ok(())
}
