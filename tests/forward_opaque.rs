//! The forward lighting variant on lavapipe: a frame that no pass and no readback reads the
//! G-buffer of lights its opaque surfaces as they are drawn (`forward opaque`, no base pass,
//! no lighting pass), and its image is the deferred frame's within the G-buffer's 8-bit
//! quantisation (the deferred frame shades decoded G-buffer values, the forward one the
//! exact ones). A frame that reads the G-buffer (an AOV, a post outline) stays deferred.
//! Models: the built-in demo bust (toon body, face and hair, post passes off) and the
//! shared MToon files (skipped with a message when `../shared/assets` is absent).

mod common;

use common::avatar::{front_view, key_and_fill};
use common::gbuffer::shared_assets;
use std::path::Path;
use sumi::{FrameRequest, Renderer};
use sumi_gbuffer::scene::{self, Limits, Scene};
use sumi_post::PostSettings;
use sumi_toon::{LightRig, LightingVariant};

const SIZE: u32 = 256;

/// The beauty of `request` and the names of the passes that ran.
fn render(renderer: &mut Renderer, request: &FrameRequest) -> (Vec<[f32; 4]>, Vec<String>) {
    let passes = renderer
        .render_timed(request)
        .unwrap()
        .passes
        .into_iter()
        .map(|(name, _)| name)
        .collect();
    (renderer.render(request).unwrap().beauty(), passes)
}

fn has(passes: &[String], name: &str) -> bool {
    passes.iter().any(|p| p == name)
}

/// A renderer of `scene` seen from the front at `SIZE`, under a key and a fill light.
fn front_lit_renderer(device: &sumi_core::Device, scene: Scene) -> Renderer {
    let view = front_view(&scene, SIZE, SIZE);
    let lights = key_and_fill(&scene);
    let mut renderer = Renderer::new(device, scene).unwrap();
    renderer.set_view(&view).unwrap();
    renderer.set_lights(&lights).unwrap();
    renderer
}

/// Renders `scene` deferred and forward and compares the two images.
fn check(name: &str, scene: Scene, min_pixels: usize) {
    let device = common::validated_device();
    let mut renderer = front_lit_renderer(&device, scene);
    let request = |lighting| FrameRequest {
        lighting,
        post: PostSettings::none(),
        ..FrameRequest::new(SIZE, SIZE)
    };
    let (deferred, deferred_passes) = render(&mut renderer, &request(LightingVariant::Fullscreen));
    let (forward, forward_passes) = render(&mut renderer, &request(LightingVariant::Forward));
    assert!(
        has(&deferred_passes, "toon lighting"),
        "{deferred_passes:?}"
    );
    assert!(has(&forward_passes, "forward opaque"), "{forward_passes:?}");
    for absent in ["base pass", "toon lighting"] {
        assert!(!has(&forward_passes, absent), "{name}: {forward_passes:?}");
    }

    let (mut count, mut sum, mut errors) = (0usize, 0.0f32, Vec::new());
    for (d, f) in deferred.iter().zip(&forward) {
        // The same depth, so the same coverage: drawn pixels are opaque in both.
        assert_eq!(d[3], f[3], "{name}: alpha differs");
        if d[3] == 0.0 {
            continue;
        }
        let e = (0..3)
            .map(|c| (d[c] - f[c]).abs() / d[c].abs().max(1.0))
            .fold(0.0, f32::max);
        count += 1;
        sum += e;
        errors.push(e);
    }
    assert!(count >= min_pixels, "{name}: {count} drawn pixels");
    errors.sort_by(f32::total_cmp);
    let mean = sum / count as f32;
    let p99 = errors[count * 99 / 100];
    println!("{name}: {count} pixels, mean {mean:.5}, p99 {p99:.5}");
    // 8-bit channels are steps of 1/255 (0.4 %), the sRGB base colour and the
    // square-root-encoded MToon shade and rim finer where dark: most pixels differ by well
    // under one step, a few (a steep ramp or shade step, a normal quantised across it) by more.
    assert!(mean < 2e-3, "{name}: mean relative difference {mean}");
    assert!(p99 < 1.5e-2, "{name}: 99th percentile {p99}");
    common::assert_clean(&device);
}

fn shared(relative: &str) -> Option<Scene> {
    let path = shared_assets()?.join(relative);
    Some(scene::load(&path, None, &Limits::default()).expect("the shared file loads"))
}

#[test]
fn the_demo_bust_lit_forward_matches_the_deferred_frame() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/demo.glb");
    let scene = scene::load(&path, None, &Limits::default()).unwrap();
    check("demo bust", scene, 5000);
}

#[test]
fn godette_lit_forward_matches_the_deferred_frame() {
    if let Some(scene) = shared("vrm0/Godette_vrm_v4.vrm") {
        check("Godette", scene, 3000);
    }
}

#[test]
fn the_mtoon_uv_animation_test_lit_forward_matches_the_deferred_frame() {
    if let Some(scene) = shared("vrm1/VRMC_materials_mtoon_UV_Animation_Test.vrm") {
        check("UV animation test", scene, 1000);
    }
}

/// The depth and normal AOVs (what data-set batches read) of a frame lit forward: its
/// forward pass writes the normal target as the base pass encodes it, so the depth, the
/// normal target's bytes, the decoded normals and the AOV layers equal the deferred
/// frame's (its image is compared in `check`).
fn check_depth_and_normal_aovs(name: &str, scene: Scene) {
    let device = common::validated_device();
    let mut renderer = front_lit_renderer(&device, scene);
    let aovs = [sumi::capture::Aov::Depth, sumi::capture::Aov::Normal];
    let request = |lighting| FrameRequest {
        lighting,
        post: PostSettings::none(),
        gbuffer: true,
        gbuffer_targets: Some(sumi::capture::gbuffer_targets(&aovs)),
        ..FrameRequest::new(SIZE, SIZE)
    };
    let forward = request(LightingVariant::Forward);
    let deferred = request(LightingVariant::Fullscreen);
    assert!(renderer.lights_forward(&forward), "{name}: lit forward");
    assert!(!renderer.lights_forward(&deferred));
    let passes = renderer.render_timed(&forward).unwrap().passes;
    assert!(
        passes
            .iter()
            .all(|(n, _)| n != "base pass" && n != "toon lighting"),
        "{name}: {passes:?}"
    );
    let f = renderer.render(&forward).unwrap();
    let d = renderer.render(&deferred).unwrap();
    let (fg, dg) = (f.gbuffer.as_ref().unwrap(), d.gbuffer.as_ref().unwrap());
    assert_eq!(fg.depth, dg.depth, "{name}: depth");
    let normal = sumi_toon::NORMAL_TARGET;
    assert!(
        !fg.targets[normal].is_empty(),
        "{name}: the normal target was read back"
    );
    assert_eq!(
        fg.targets[normal], dg.targets[normal],
        "{name}: normal target"
    );
    let covered = dg.depth.iter().filter(|&&z| z < 1.0).count();
    assert!(covered > 1000, "{name}: {covered} covered pixels");
    for i in (0..dg.depth.len()).filter(|&i| dg.depth[i] < 1.0) {
        assert_eq!(
            fg.decode(i).normal,
            dg.decode(i).normal,
            "{name}: pixel {i}"
        );
    }
    let layers = |frame| sumi::capture::aov_layers(frame, &aovs);
    let (fl, dl) = (layers(&f), layers(&d));
    for (a, b) in fl.iter().zip(&dl) {
        assert_eq!(a.name, b.name);
        for ((ca, va), (cb, vb)) in a.channels.iter().zip(&b.channels) {
            assert_eq!(ca, cb);
            assert!(
                va.iter()
                    .zip(vb)
                    .all(|(x, y)| x == y || x.is_nan() && y.is_nan()),
                "{name}: layer {:?} channel {ca}",
                a.name
            );
        }
    }
    common::assert_clean(&device);
}

#[test]
fn the_depth_and_normal_aovs_of_a_frame_lit_forward_equal_the_deferred_ones() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/demo.glb");
    let scene = scene::load(&path, None, &Limits::default()).unwrap();
    check_depth_and_normal_aovs("demo bust", scene);
    if let Some(scene) = shared("vrm0/Godette_vrm_v4.vrm") {
        check_depth_and_normal_aovs("Godette", scene);
    }
}

#[test]
fn a_frame_that_reads_the_gbuffer_stays_deferred() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/demo.glb");
    let scene = scene::load(&path, None, &Limits::default()).unwrap();
    let device = common::validated_device();
    let view = front_view(&scene, SIZE, SIZE);
    let mut renderer = Renderer::new(&device, scene).unwrap();
    renderer.set_view(&view).unwrap();
    renderer.set_lights(&LightRig::key_fill_rim()).unwrap();
    let forward = FrameRequest {
        lighting: LightingVariant::Forward,
        ..FrameRequest::new(SIZE, SIZE)
    };
    // The demo's toon materials have post outlines: the edge pass reads the G-buffer.
    let with_post = renderer.render_timed(&forward).unwrap().passes;
    assert!(with_post.iter().any(|(n, _)| n == "toon lighting"));
    // AOVs read the G-buffer back.
    let aovs = FrameRequest {
        post: PostSettings::none(),
        gbuffer: true,
        ..forward
    };
    let frame = renderer.render(&aovs).unwrap();
    assert!(frame.gbuffer.is_some(), "the G-buffer was read back");
    let timed = renderer.render_timed(&aovs).unwrap().passes;
    assert!(timed.iter().any(|(n, _)| n == "base pass"), "{timed:?}");
    common::assert_clean(&device);
}
