//! GPU time of each post pass at 1920x1080 (median of 20 frames after 3 warm-up frames),
//! next to the lighting pass's, with validation off, on the demo character
//! (`assets/demo.glb`, its camera and lights) and on a synthetic scene whose floor fills half
//! the frame. Ignored by default (slow on lavapipe):
//!
//! ```sh
//! cargo test --release -p sumi --test post_timing -- --ignored --nocapture
//! ```
//!
//! The figures go to docs/post.md. Hosts and the CLI bench time the same passes through
//! `sumi_post::add_separate_passes` (one pass per feature) and `add_post_passes` (fused).

mod common;

use common::post_render::{Chain, PostRig};
use common::post_scenes::{cube, floor, toon};
use common::scenes::{quad, scene_of, sphere};
use glam::{Mat4, Vec3};
use std::collections::BTreeMap;
use sumi_core::{Device, DeviceOptions};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{Scene, ToonModel};
use sumi_post::PostSettings;
use sumi_toon::LightRig;

fn scene() -> Scene {
    let line = Vec3::new(0.05, 0.03, 0.03);
    scene_of(
        vec![
            quad("face", Vec3::new(0.0, 0.4, 0.0), [0.9, 0.8], 0),
            quad("brow", Vec3::new(0.0, 0.7, 0.002), [0.5, 0.08], 1),
            quad("fringe", Vec3::new(-0.3, 0.85, 0.06), [0.5, 0.3], 2),
            cube(
                "body",
                0.5,
                Mat4::from_translation(Vec3::new(1.6, -0.3, 0.3)) * Mat4::from_rotation_y(0.6),
                3,
            ),
            sphere("ball", Vec3::new(-1.6, -0.4, 0.2), 0.5, 32, 64, 3),
            floor("floor", -0.9, 50.0, 4),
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
            toon("floor", ToonModel::Body, Vec3::splat(0.6), line, 2.0),
        ],
        vec![],
    )
}

fn medians(rig: &mut PostRig<'_>, settings: &PostSettings, chain: Chain) -> BTreeMap<String, f64> {
    let mut samples: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for frame in 0..23 {
        let f = rig.render(settings, chain, false);
        if frame < 3 {
            continue;
        }
        for (name, ms) in f.timings {
            samples.entry(name).or_default().push(ms);
        }
    }
    samples
        .into_iter()
        .map(|(name, mut v)| {
            v.sort_by(f64::total_cmp);
            (name, v[v.len() / 2])
        })
        .collect()
}

fn time_scene(device: &Device, label: &str, scene: &Scene, view: &View, lights: &LightRig) {
    let mut rig = PostRig::new(device, scene, view, lights);
    let mut settings = PostSettings::default();
    if let Some(main) = lights.main_light() {
        settings.hair_shadow.light_direction = lights.lights[main].direction;
    }
    let separate = medians(&mut rig, &settings, Chain::Separate);
    let fused = medians(&mut rig, &settings, Chain::Fused);
    let ms = |m: &BTreeMap<String, f64>, name: &str| m.get(name).copied().unwrap_or(0.0);
    for (chain, m) in [("separate passes", &separate), ("fused chain", &fused)] {
        println!("{label}, {chain} (median of 20 frames, ms):");
        for (name, t) in m.iter().filter(|(n, _)| !n.starts_with("readback")) {
            println!("  {name:28} {t:8.2}");
        }
    }
    let outlines =
        ms(&separate, "post edges") + ms(&separate, "post line tiles") + ms(&separate, "outlines");
    let lighting = ms(&separate, "toon lighting");
    println!(
        "{label}: outlines (edges + tiles + lines) {outlines:.2} ms, lighting {lighting:.2} ms"
    );
    assert!(
        outlines < lighting,
        "{label}: outlines {outlines} ms >= lighting {lighting} ms"
    );
}

fn timing_device() -> Device {
    Device::new(&DeviceOptions {
        validation: Some(false),
        ..DeviceOptions::validated()
    })
    .expect("device")
}

#[test]
#[ignore = "slow: 46 frames at 1920x1080 on lavapipe"]
fn post_pass_gpu_times_at_1080p_demo_character() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/demo.glb");
    let demo = sumi_gbuffer::scene::load(std::path::Path::new(path), None, &Default::default())
        .expect("assets/demo.glb");
    let view = View::from_camera(&demo.cameras[0], 1920, 1080);
    let lights = LightRig::from_scene(&demo);
    time_scene(&timing_device(), "demo character", &demo, &view, &lights);
}

#[test]
#[ignore = "slow: 46 frames at 1920x1080 on lavapipe"]
fn post_pass_gpu_times_at_1080p_quads_and_floor() {
    let view = View::look_at(
        Vec3::new(0.0, 0.3, 4.0),
        Vec3::new(0.0, 0.0, 0.0),
        45f32.to_radians(),
        1920,
        1080,
    );
    let light = Vec3::new(0.5, -0.55, -0.65);
    let mut lights = LightRig::single(light);
    lights.ambient = Vec3::splat(0.3);
    time_scene(
        &timing_device(),
        "quads, cube, sphere, floor",
        &scene(),
        &view,
        &lights,
    );
}
