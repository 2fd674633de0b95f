//! `sumi info`: what a model holds — materials with their shading models, toon and MToon
//! inputs, lights, cameras, heads, geometry, skins, morph targets, animation clips, and a
//! VRM avatar (see [`super::info_vrm`]).

use anyhow::Result;
use std::path::PathBuf;
use sumi_gbuffer::scene;
use sumi_gbuffer::upload::{model_and_flags, stencil_bits};

/// Arguments of `sumi info`.
#[derive(clap::Args)]
pub struct InfoArgs {
    /// The model.
    input: PathBuf,
    /// A look file, or `auto` (prints every inferred role with its reason, and what falls
    /// back).
    #[arg(long)]
    look: Option<sumi::auto_look::LookChoice>,
}

/// Loads the model and prints its contents.
pub fn run(args: &InfoArgs) -> Result<()> {
    let loaded = super::look::load(&args.input, args.look.as_ref())?;
    if let Some(auto) = &loaded.auto {
        super::look::print_roles(auto);
        for line in &loaded.fallbacks {
            println!("fallback   {line}");
        }
    }
    let scene = loaded.scene;
    let triangles: usize = scene
        .instances
        .iter()
        .map(|i| scene.primitives[i.primitive].indices.len() / 3)
        .sum();
    let vertices: usize = scene.primitives.iter().map(|p| p.vertices.len()).sum();
    println!("{}", args.input.display());
    println!(
        "geometry   {} primitives, {} instances, {vertices} vertices, {triangles} triangles",
        scene.primitives.len(),
        scene.instances.len()
    );
    let b = scene.bounds;
    println!(
        "bounds     min {:.3} {:.3} {:.3}  max {:.3} {:.3} {:.3}",
        b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z
    );
    println!("nodes      {}", scene.nodes.len());
    println!(
        "images     {} ({} textures)",
        scene.images.len(),
        scene.textures.len()
    );
    println!("materials  {}", scene.materials.len());
    for (i, m) in scene.materials.iter().enumerate() {
        let (model, flags) = model_and_flags(m);
        let toon = m.toon.as_ref().map_or(String::new(), |t| {
            format!(
                " toon {:?}{}{}{}",
                t.model,
                if t.face_sdf.is_some() {
                    ", face map"
                } else {
                    ""
                },
                if t.ramp.is_some() { ", ramp" } else { "" },
                if t.highlight_mask.is_some() {
                    ", highlight mask"
                } else {
                    ""
                },
            )
        });
        let queue = if m.is_transparent() {
            format!(
                " queue {}{}",
                m.render_queue(),
                if m.transparent_z_write() {
                    " z-write"
                } else {
                    ""
                }
            )
        } else {
            String::new()
        };
        println!(
            "  {i:3} {:30} {model:?} flags {flags} stencil {} {:?}{}{queue} outlines {}{}",
            m.name,
            stencil_bits(m),
            m.alpha_mode,
            if m.double_sided { " double-sided" } else { "" },
            m.outline_style().name(),
            toon
        );
        if let Some(line) = super::info_vrm::mtoon_line(m.mtoon.as_ref()) {
            println!("{line}");
        }
    }
    println!("heads      {}", scene.heads.len());
    for h in &scene.heads {
        println!(
            "  {} on node {:?} front {:?} right {:?}",
            h.name,
            scene.nodes.get(h.node).map_or("?", |n| n.name.as_str()),
            h.local_front.to_array(),
            h.local_right.to_array()
        );
    }
    println!("lights     {}", scene.lights.len());
    for l in &scene.lights {
        println!(
            "  {} {:?} colour {:?} intensity {} direction {:?}",
            l.name,
            l.kind,
            l.color.to_array(),
            l.intensity,
            l.direction.to_array()
        );
    }
    println!("cameras    {}", scene.cameras.len());
    for c in &scene.cameras {
        println!("  {} {:?}", c.name, c.projection);
    }
    print_motion(&scene);
    super::info_vrm::print_avatar(&scene);
    Ok(())
}

/// Skins, morph targets and animation clips.
fn print_motion(scene: &scene::Scene) {
    println!("skins      {}", scene.skins.len());
    for s in &scene.skins {
        println!("  {} {} joints", s.name, s.joints.len());
    }
    let morphed: Vec<&scene::Mesh> = scene
        .meshes
        .iter()
        .filter(|m| !m.weights.is_empty())
        .collect();
    println!("morphs     {} meshes with morph targets", morphed.len());
    for m in morphed {
        println!("  {} {} targets", m.name, m.weights.len());
    }
    println!("animations {}", scene.animations.len());
    for a in &scene.animations {
        println!(
            "  {} {:.3} s, {} channels",
            a.name,
            a.duration,
            a.channels.len()
        );
    }
}
