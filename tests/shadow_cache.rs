//! The main light's shadow map kept across frames (lavapipe, validation): a second frame of
//! the same pose and rig reuses it (no shadow-map pass, the same bytes), and a changed light
//! or pose redraws it (the same bytes as a fresh renderer given that light or pose).

mod common;

use glam::{Quat, Vec3};
use std::path::Path;
use sumi::renderer::{FrameRequest, Renderer};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::Pose;
use sumi_toon::LightRig;

const SIZE: u32 = 96;

fn demo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/demo.glb"))
}

fn renderer(device: &sumi_core::Device, rig: &LightRig) -> Renderer {
    let mut r = Renderer::load(device, demo(), None).unwrap();
    let b = r.bounds();
    let view = View::look_at(
        b.center() + Vec3::new(0.0, 0.0, b.radius() * 2.5),
        b.center(),
        35f32.to_radians(),
        SIZE,
        SIZE,
    );
    r.set_view(&view).unwrap();
    r.set_lights(rig).unwrap();
    r
}

/// The beauty bytes and whether the frame drew the shadow map.
fn frame(r: &mut Renderer) -> (Vec<u8>, bool) {
    let f = r.render(&FrameRequest::new(SIZE, SIZE)).unwrap();
    let drew = f.timings.iter().any(|(name, _)| name == "shadow map");
    (f.beauty_rgba16f, drew)
}

#[test]
fn the_shadow_map_is_reused_until_the_light_or_the_pose_changes() {
    let device = common::validated_device();
    let rig = LightRig::key_fill_rim();
    assert!(rig.casts_shadow_map(), "the default rig casts a shadow map");
    let mut r = renderer(&device, &rig);
    let (first, drew) = frame(&mut r);
    assert!(drew, "the first frame draws the shadow map");
    let (second, drew) = frame(&mut r);
    assert!(!drew, "the second frame of the same pose and rig reuses it");
    assert_eq!(first, second, "and gives the same image");

    // Setting the same rig again keeps it.
    r.set_lights(&rig).unwrap();
    assert!(!frame(&mut r).1);

    // Another light direction redraws it, as a fresh renderer would.
    let mut turned = rig.clone();
    let q = Quat::from_rotation_y(0.6);
    for l in &mut turned.lights {
        l.direction = q * l.direction;
    }
    r.set_lights(&turned).unwrap();
    let (after_turn, drew) = frame(&mut r);
    assert!(drew);
    assert_ne!(after_turn, first);
    let mut fresh = renderer(&device, &turned);
    assert_eq!(frame(&mut fresh).0, after_turn);
    drop(fresh);
    // The shadow map shows in the image, so a stale one could not pass for the fresh one.
    let mut unshadowed = turned.clone();
    unshadowed.shadows = None;
    let mut fresh = renderer(&device, &unshadowed);
    assert_ne!(frame(&mut fresh).0, after_turn, "the shadows are visible");
    drop(fresh);

    // Another pose redraws it too.
    let scene = r.scene().clone();
    let mut pose = Pose::rest(&scene);
    let node = scene.node_by_name("Head").expect("the demo's head node");
    pose.locals[node].rotation = Quat::from_rotation_y(0.5) * pose.locals[node].rotation;
    r.set_pose(&pose).unwrap();
    let (posed, drew) = frame(&mut r);
    assert!(drew, "a new pose redraws the shadow map");
    let mut fresh = renderer(&device, &turned);
    fresh.set_pose(&pose).unwrap();
    assert_eq!(frame(&mut fresh).0, posed);
    assert!(
        !frame(&mut r).1,
        "and the next frame of that pose reuses it"
    );
    drop(fresh);
    drop(r);
    common::drop_and_assert_clean(device);
}
