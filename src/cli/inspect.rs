//! `sumi inspect`: the pixel inspector from the command line — one pixel's decoded G-buffer
//! and its lit value.

use super::view_args::{CameraArgs, LightArgs};
use anyhow::{Context, Result};
use std::path::PathBuf;
use sumi::FrameRequest;
use sumi_core::{Device, DeviceOptions};
use sumi_gbuffer::encoding::{
    mtoon_rim_bound, FLAG_CASTS_HAIR_SHADOW, FLAG_EYEBROW, FLAG_OUTLINE, FLAG_RECEIVES_HAIR_SHADOW,
};
use sumi_gbuffer::scene::MToonMaterial;
use sumi_gbuffer::GBuffer;

/// Arguments of `sumi inspect`.
#[derive(clap::Args)]
pub struct InspectArgs {
    /// The model.
    input: PathBuf,
    /// A look file, or `auto`.
    #[arg(long)]
    look: Option<sumi::auto_look::LookChoice>,
    /// The pixel, `X,Y` from the top-left.
    #[arg(long, value_parser = parse_pixel)]
    pixel: (u32, u32),
    /// Image size.
    #[arg(long, default_value = "1920x1080", value_parser = super::parse_size)]
    size: (u32, u32),
    #[command(flatten)]
    camera: CameraArgs,
    #[command(flatten)]
    light: LightArgs,
}

fn parse_pixel(text: &str) -> Result<(u32, u32), String> {
    let bad = || format!("{text:?} is not a pixel like 960,540");
    let (x, y) = text.split_once(',').ok_or_else(bad)?;
    Ok((
        x.trim().parse().map_err(|_| bad())?,
        y.trim().parse().map_err(|_| bad())?,
    ))
}

fn flag_names(flags: u8) -> String {
    let names: Vec<&str> = [
        (FLAG_EYEBROW, "eyebrow"),
        (FLAG_RECEIVES_HAIR_SHADOW, "receives-hair-shadow"),
        (FLAG_CASTS_HAIR_SHADOW, "casts-hair-shadow"),
        (FLAG_OUTLINE, "outline"),
    ]
    .into_iter()
    .filter(|(bit, _)| flags & bit != 0)
    .map(|(_, name)| name)
    .collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// The MToon channels of a pixel, decoded with its material's parameters.
fn print_mtoon(g: &GBuffer, t: &MToonMaterial) {
    let shade = g.mtoon_shade();
    println!(
        "mtoon shade    {:.4} {:.4} {:.4} (shade factor x multiply texture, linear)",
        shade.x, shade.y, shade.z
    );
    let shift = t.shading_shift + g.mtoon_shift_sample() * t.shading_shift_texture_scale;
    println!(
        "mtoon shift    {:.4} (texture sample {:.4}), toony {:.4}",
        shift,
        g.mtoon_shift_sample(),
        t.shading_toony
    );
    let bound = mtoon_rim_bound(t.matcap_factor, t.matcap_texture.is_some(), t.rim_color);
    let rim = g.mtoon_rim(bound);
    println!(
        "mtoon rim      {:.4} {:.4} {:.4} (matcap + parametric rim x multiply, before lighting)",
        rim.x, rim.y, rim.z
    );
}

/// Renders one frame and prints the pixel.
pub fn run(args: &InspectArgs) -> Result<()> {
    let (w, h) = args.size;
    let (x, y) = args.pixel;
    if x >= w || y >= h {
        anyhow::bail!("--pixel {x},{y} is outside the {w}x{h} image (x 0..{w}, y 0..{h})");
    }
    let device = Device::new(&DeviceOptions::default()).context("creating the Vulkan device")?;
    let mut renderer = crate::cli::look::load_renderer(&device, &args.input, args.look.as_ref())?;
    let rig = args.light.rig(renderer.scene(), args.camera.yaw)?;
    renderer.set_lights(&rig)?;
    let view = args.camera.view(renderer.scene(), 0.0, w, h)?;
    renderer.set_view(&view)?;
    let (info, lit) = renderer.inspect(&FrameRequest::new(w, h), x, y)?;
    println!("pixel ({x}, {y}) of {w}x{h}");
    if info.is_background() {
        println!("background (depth 1, nothing drawn)");
        return Ok(());
    }
    let g = &info.gbuffer;
    println!(
        "material       {} (index {})",
        info.material.as_deref().unwrap_or("?"),
        g.material_index
    );
    println!("shading model  {} ({:?})", g.shading_model, info.model);
    println!("flags          {} ({})", g.flags, flag_names(g.flags));
    println!("stencil        {:#06b}", info.stencil);
    println!(
        "base colour    {:.4} {:.4} {:.4} (linear)",
        g.base_color.x, g.base_color.y, g.base_color.z
    );
    println!(
        "normal         {:.4} {:.4} {:.4}",
        g.normal.x, g.normal.y, g.normal.z
    );
    let material = renderer
        .scene()
        .materials
        .get(usize::from(g.material_index));
    match material.and_then(|m| m.mtoon.as_ref().filter(|_| m.toon.is_none())) {
        Some(t) => print_mtoon(g, t),
        None => {
            println!("ao             {:.4}", g.ao);
            println!("roughness      {:.4}", g.roughness);
            println!("metallic       {:.4}", g.metallic);
            println!(
                "toon           shadow mask {:.4}, face SDF {:.4} / mirrored {:.4}, highlight {:.4}",
                g.shadow_mask, g.face_sdf, g.face_sdf_mirrored, g.highlight_mask
            );
        }
    }
    println!(
        "emission       {:.4} {:.4} {:.4} (texture sample)",
        g.emission.x, g.emission.y, g.emission.z
    );
    println!(
        "masks          outline id {}, lines {:.4}, hair {:.4}",
        g.outline_id, g.lines_mask, g.hair_mask
    );
    println!(
        "depth          {:.6} (custom depth {:.6}, hair depth {:.6})",
        info.depth, info.custom_depth, info.hair_depth
    );
    if let Some(p) = info.world_position {
        println!("world position {:.4} {:.4} {:.4}", p.x, p.y, p.z);
    }
    println!(
        "lit value      {:.4} {:.4} {:.4} {:.4} (linear HDR)",
        lit[0], lit[1], lit[2], lit[3]
    );
    Ok(())
}
