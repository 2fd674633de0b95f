//! Golden images of the demo character (`assets/demo.glb`) at 256x256 through its own
//! camera: each feature on alone, all features on, three light angles. Compared by RMSE and
//! outlier share (`common/golden.rs`); `SUMI_BLESS=1 cargo test --test golden_demo`
//! rewrites `tests/golden/*.png` and prints what changed.

mod common;

use common::golden::{check, DEFAULT_BOUND};
use glam::{Quat, Vec3};
use std::path::PathBuf;
use sumi::{FrameRequest, Renderer};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{load, Limits};
use sumi_post::PostSettings;
use sumi_toon::{LightRig, ShadowSettings};

const SIZE: u32 = 256;

fn demo_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/demo.glb")
}

/// The file's key / fill / rim lights turned by `yaw` degrees, with a little ambient and,
/// when asked, the key light's shadow map.
fn rig(renderer: &Renderer, yaw: f32, shadows: bool) -> LightRig {
    let mut rig = LightRig::from_scene(renderer.scene());
    let turn = Quat::from_rotation_y(yaw.to_radians());
    for l in &mut rig.lights {
        l.direction = turn * l.direction;
    }
    rig.ambient = Vec3::splat(0.08);
    rig.shadows = shadows.then(|| ShadowSettings {
        resolution: 1024,
        ..ShadowSettings::default()
    });
    rig
}

/// Post settings with only the named features on (the display transform always on).
fn post(outlines: bool, eyebrows: bool, hair_shadow: bool) -> PostSettings {
    let mut p = PostSettings::default();
    p.outline.enabled = outlines;
    p.eyebrow.enabled = eyebrows;
    p.hair_shadow.enabled = hair_shadow;
    p
}

fn render(renderer: &mut Renderer, rig: &LightRig, post: PostSettings) -> Vec<u8> {
    let camera = renderer
        .scene()
        .cameras
        .first()
        .expect("the demo has a camera")
        .clone();
    renderer
        .set_view(&View::from_camera(&camera, SIZE, SIZE))
        .unwrap();
    renderer.set_lights(rig).unwrap();
    let frame = renderer
        .render(&FrameRequest {
            post,
            ..FrameRequest::new(SIZE, SIZE)
        })
        .unwrap();
    frame
        .display
        .expect("the output transform makes a display image")
}

#[test]
fn demo_goldens() {
    let scene = load(&demo_path(), None, &Limits::default()).unwrap();
    let device = common::validated_device();
    let mut renderer = Renderer::new(&device, scene).unwrap();
    let cases: [(&str, f32, bool, PostSettings); 9] = [
        ("demo_lighting_only", 0.0, false, post(false, false, false)),
        ("demo_shadow_map", 0.0, true, post(false, false, false)),
        ("demo_outlines", 0.0, false, post(true, false, false)),
        ("demo_eyebrows", 0.0, false, post(false, true, false)),
        ("demo_hair_shadow", 0.0, false, post(false, false, true)),
        ("demo_all", 0.0, true, post(true, true, true)),
        ("demo_light_front_left", 0.0, true, post(true, true, true)),
        ("demo_light_front_right", 75.0, true, post(true, true, true)),
        ("demo_light_side", -52.0, true, post(true, true, true)),
    ];
    let mut images = Vec::new();
    for (name, yaw, shadows, post) in cases {
        let rig = rig(&renderer, yaw, shadows);
        let pixels = render(&mut renderer, &rig, post);
        check(name, SIZE, SIZE, &pixels, DEFAULT_BOUND);
        images.push((name, pixels));
    }
    // Each feature changes the image (a feature that silently does nothing fails here).
    let base = &images[0].1;
    for (name, pixels) in &images[1..6] {
        let (_, changed) = common::golden::compare(base, pixels);
        let changed = (changed * f64::from(SIZE * SIZE)).round();
        assert!(
            changed >= 20.0,
            "{name} changes only {changed} pixels of lighting only"
        );
    }
    common::assert_clean(&device);
}
