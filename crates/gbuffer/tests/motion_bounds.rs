//! The cheap posed bounds (`PosedBounds`: per-joint boxes and morph reach) hold every
//! deformed vertex (`posed_bounds`, the exact CPU deformation) without being much larger:
//! the Fox at three clip times, Godette in an A-pose with the mouth open. CPU only.

mod scene_support;
mod vrm_support;

use sumi_gbuffer::scene::motion::{apply_expressions, posed_bounds, HumanoidPose, PosedBounds};
use sumi_gbuffer::scene::{self, Aabb, Limits, Playback, Pose, Scene};

fn contains(outer: &Aabb, inner: &Aabb, eps: f32) -> bool {
    outer.min.cmple(inner.min + eps).all() && outer.max.cmpge(inner.max - eps).all()
}

fn check(scene: &Scene, pose: &Pose, what: &str) {
    let worlds = pose.world_transforms(scene);
    let exact = posed_bounds(scene, pose, &worlds);
    let cheap = PosedBounds::new(scene).bounds(scene, pose, &worlds, |_| true);
    let size = (exact.max - exact.min).length();
    assert!(size > 0.0, "{what}: empty bounds");
    assert!(
        contains(&cheap, &exact, 1e-4 * size),
        "{what}: {cheap:?} does not hold {exact:?}"
    );
    let slack = (cheap.max - cheap.min).length() / size;
    assert!(
        slack < 1.6,
        "{what}: the bounds are {slack}x the posed geometry's"
    );
}

#[test]
fn posed_bounds_hold_the_deformed_geometry() {
    let Some(assets) = scene_support::shared_assets() else {
        return;
    };
    let fox = scene::load(&assets.join("gltf/Fox.glb"), None, &Limits::default()).unwrap();
    for (clip, t) in [(0usize, 0.4f32), (1, 0.2), (2, 0.9)] {
        let mut pose = Pose::rest(&fox);
        let a = &fox.animations[clip];
        a.apply(Playback::Loop.clip_time(t, a.duration), &mut pose);
        check(&fox, &pose, &format!("Fox {} at {t} s", a.name));
    }
    let godette =
        scene::load(&assets.join(vrm_support::GODETTE), None, &Limits::default()).unwrap();
    let mut pose = Pose::rest(&godette);
    HumanoidPose::apose().apply(&godette, &mut pose);
    apply_expressions(
        &godette,
        &[("aa".into(), 1.0), ("blink".into(), 1.0)],
        &mut pose,
    )
    .unwrap();
    check(&godette, &pose, "Godette A-pose, mouth open");
}
