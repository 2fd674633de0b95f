//! The camera and lights the avatar tests share: a front view of a loaded model and the
//! peer's key light with a fill, a hemisphere ambient and shadows.

use glam::Vec3;
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::Scene;
use sumi_toon::{LightRig, RigLight, ShadowSettings};

/// A front view of the scene's bounds (the avatar's front is `scene.front`), 35° tall.
pub fn front_view(scene: &Scene, width: u32, height: u32) -> View {
    let c = scene.bounds.center();
    let eye = c + scene.front * scene.bounds.radius() * 3.2;
    View::look_at(eye, c, 35f32.to_radians(), width, height)
}

/// The peer's key light (from the avatar's upper front left), a weaker second light and a
/// hemisphere ambient, with shadows.
pub fn key_and_fill(scene: &Scene) -> LightRig {
    let f = scene.front;
    let side = Vec3::Y.cross(f);
    let mut rig = LightRig::single(-(f * 0.6 + Vec3::Y * 0.8 - side * 0.5));
    rig.lights.push(RigLight::directional(
        f * 0.3 - side,
        Vec3::new(0.6, 0.7, 1.0),
        0.5,
    ));
    rig.ambient = Vec3::splat(0.3);
    rig.ambient_ground = Some(Vec3::splat(0.1));
    rig.shadows = Some(ShadowSettings::default());
    rig
}
