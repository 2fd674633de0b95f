//! The output transform against its Rust twin (every curve, several exposures), and the
//! post chain: fused and one-pass-per-feature chains agree, and every pass switches off.

mod common;

use common::post_render::{Chain, PostRig};
use common::post_scenes::{cube, toon};
use common::scenes::{horizontal_ramp, quad, scene_of};
use glam::{Mat4, Vec3};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{Material, TextureRef, ToonModel};
use sumi_post::gpu_types::KIND_EYEBROW;
use sumi_post::output::display_bytes;
use sumi_post::twin::outline::side_kind;
use sumi_post::{PostSettings, Tonemap};
use sumi_toon::LightRig;

#[test]
fn display_transform_matches_the_rust_twin() {
    let device = common::validated_device();
    // An unlit quad whose colour ramps 0..1 left to right (sRGB texture), over part of a
    // background (alpha 0).
    let ramp = Material {
        name: "ramp".into(),
        unlit: true,
        base_color_texture: Some(TextureRef::default()),
        ..Material::default()
    };
    let scene = scene_of(
        vec![quad("ramp", Vec3::ZERO, [1.5, 0.8], 0)],
        vec![ramp],
        vec![horizontal_ramp("ramp", 256, 4)],
    );
    let view = View::look_at(
        Vec3::new(0.0, 0.0, 3.0),
        Vec3::ZERO,
        45f32.to_radians(),
        320,
        200,
    );
    let mut rig = PostRig::new(&device, &scene, &view, &LightRig::default());
    let grey = Vec3::new(0.2, 0.3, 0.4);
    for (tonemap, background) in [
        (Tonemap::None, None),
        (Tonemap::AcesFitted, None),
        (Tonemap::AgX, None),
        (Tonemap::None, Some(grey)),
        (Tonemap::AgX, Some(grey)),
    ] {
        for exposure in [-1.0, 0.0, 2.0, 4.0] {
            let mut settings = PostSettings::none();
            settings.output.enabled = true;
            settings.output.tonemap = tonemap;
            settings.output.exposure = exposure;
            settings.output.background = background;
            let frame = rig.render(&settings, Chain::Fused, true);
            let display = frame.display.as_ref().expect("display image");
            // Run over the lit area only (the rest cleared to the twin's transform of 0),
            // the pass gives the bytes it gives run over every pixel.
            assert!(
                frame.display_whole.as_ref() == Some(display),
                "{tonemap:?} {exposure} EV {background:?}: the lit area's display differs"
            );
            let (mut worst, mut off) = (0u8, 0usize);
            for (hdr, got) in frame.post.iter().zip(display) {
                let want = display_bytes(*hdr, &settings.output);
                let e = got
                    .iter()
                    .zip(&want)
                    .map(|(a, b)| a.abs_diff(*b))
                    .max()
                    .unwrap_or(0);
                worst = worst.max(e);
                off += usize::from(e > 0);
            }
            assert!(
                worst <= 1 && off * 100 <= display.len(),
                "{tonemap:?} {exposure} EV: {off} pixels off the twin, worst by {worst}"
            );
            // The ramp spans the whole range: the brightest pixel saturates or compresses.
            let brightest = display.iter().map(|p| p[0]).max().unwrap_or(0);
            assert!(
                brightest > 150,
                "{tonemap:?} {exposure} EV: max {brightest}"
            );
            // Background keeps alpha 0 (or is the background colour, opaque), the quad alpha 1.
            match background {
                None => assert_eq!(display[0][3], 0),
                Some(_) => {
                    assert_eq!(display[0], [124, 149, 170, 255], "sRGB of the grey");
                }
            }
            assert_eq!(display[frame.index(160, 100)][3], 255);
        }
    }
    common::assert_clean(&device);
}

/// A face with an eyebrow partly under hair, a body cube and a floor: every feature acts.
fn character_scene() -> sumi_gbuffer::scene::Scene {
    let line = Vec3::new(0.05, 0.03, 0.03);
    scene_of(
        vec![
            quad("face", Vec3::ZERO, [1.0, 0.8], 0),
            quad("brow", Vec3::new(0.0, 0.3, 0.002), [0.5, 0.08], 1),
            quad("fringe", Vec3::new(-0.3, 0.45, 0.06), [0.4, 0.3], 2),
            cube(
                "body",
                0.4,
                Mat4::from_translation(Vec3::new(1.3, -0.5, 0.3))
                    * Mat4::from_rotation_y(0.6)
                    * Mat4::from_rotation_x(0.4),
                3,
            ),
        ],
        vec![
            toon(
                "face",
                ToonModel::Face,
                Vec3::new(0.9, 0.75, 0.65),
                line,
                2.5,
            ),
            toon(
                "brow",
                ToonModel::Eyebrow,
                Vec3::new(0.3, 0.2, 0.1),
                line,
                2.0,
            ),
            toon(
                "hair",
                ToonModel::Hair,
                Vec3::new(0.35, 0.25, 0.5),
                line,
                3.0,
            ),
            toon("body", ToonModel::Body, Vec3::new(0.3, 0.5, 0.8), line, 3.0),
        ],
        vec![],
    )
}

#[test]
fn fused_and_separate_chains_agree_and_every_pass_switches_off() {
    let device = common::validated_device();
    let view = View::look_at(
        Vec3::new(0.2, 0.1, 3.0),
        Vec3::ZERO,
        45f32.to_radians(),
        320,
        240,
    );
    let mut lights = LightRig::single(Vec3::new(0.5, -0.55, -0.65));
    lights.ambient = Vec3::splat(0.3);
    let mut rig = PostRig::new(&device, &character_scene(), &view, &lights);
    let mut settings = PostSettings::default();
    settings.hair_shadow.light_direction = Vec3::new(0.5, -0.55, -0.65);
    let fused = rig.render(&settings, Chain::Fused, true);
    let separate = rig.render(&settings, Chain::Separate, true);
    let names = |f: &common::post_render::PostFrame| -> Vec<String> {
        f.timings
            .iter()
            .map(|(n, _)| n.clone())
            .filter(|n| !n.starts_with("readback"))
            .collect()
    };
    for name in [
        "post edges",
        "post line tiles",
        "post lines",
        "output transform",
    ] {
        assert!(names(&fused).iter().any(|n| n == name), "fused: {name}");
    }
    for name in [
        "hair shadow",
        "eyebrow edges",
        "eyebrows through hair",
        "outlines",
    ] {
        assert!(
            names(&separate).iter().any(|n| n == name),
            "separate: {name}"
        );
    }
    // Every feature changed something.
    let changed = fused
        .post
        .iter()
        .zip(&fused.lit)
        .filter(|(a, b)| (**a - **b).abs().max_element() > 1e-2)
        .count();
    assert!(
        changed > 2000,
        "{changed} pixels changed by the post passes"
    );

    // Equal up to half-float rounding, except next to the eyebrow outline (drawn over the
    // other lines in the separate chain).
    let edges = fused.edges.as_ref().expect("edges");
    let (w, h) = (fused.width as i32, fused.height as i32);
    let near_brow_line = |x: i32, y: i32| {
        (-4..=4).any(|dy| {
            (-4..=4).any(|dx| {
                let (qx, qy) = (x + dx, y + dy);
                qx >= 0
                    && qy >= 0
                    && qx < w
                    && qy < h
                    && (0..4).any(|side| {
                        side_kind(edges[(qy * w + qx) as usize][0], side) == KIND_EYEBROW
                    })
            })
        })
    };
    let mut differ = 0;
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            let e = (fused.post[i] - separate.post[i]).abs().max_element();
            if e > 4e-3 * fused.post[i].abs().max_element().max(1.0) && !near_brow_line(x, y) {
                differ += 1;
            }
        }
    }
    assert_eq!(differ, 0, "fused and separate chains differ");
    assert!(fused.display.is_some() && separate.display.is_some());

    // All off: the lit image passes through untouched, no display image, no pass added.
    let off = rig.render(&PostSettings::none(), Chain::Fused, true);
    assert!(off.display.is_none() && off.edges.is_none());
    assert!(off.post.iter().zip(&off.lit).all(|(a, b)| a == b));
    assert!(names(&off)
        .iter()
        .all(|n| !n.starts_with("post") && n != "output transform"));

    // Each feature alone adds only what it needs.
    let mut only = PostSettings::none();
    only.hair_shadow = settings.hair_shadow;
    let frame = rig.render(&only, Chain::Fused, false);
    let n = names(&frame);
    assert!(n.iter().any(|n| n == "hair shadow" || n == "hair depth"));
    assert!(!n
        .iter()
        .any(|n| n == "post edges" || n == "eyebrow custom depth"));
    let mut only = PostSettings::none();
    only.eyebrow = settings.eyebrow;
    let frame = rig.render(&only, Chain::Fused, false);
    let n = names(&frame);
    assert!(n.iter().any(|n| n == "eyebrow custom depth"));
    assert!(!n.iter().any(|n| n == "hair depth" || n == "hair shadow"));
    let mut only = PostSettings::none();
    only.outline = settings.outline;
    let frame = rig.render(&only, Chain::Fused, false);
    let n = names(&frame);
    assert!(n.iter().any(|n| n == "post edges"));
    assert!(!n
        .iter()
        .any(|n| n == "hair depth" || n == "eyebrow custom depth"));
    common::assert_clean(&device);
}
