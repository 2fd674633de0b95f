//! Retargeting checked on a clip built in code: a clip skeleton whose rest rotations are
//! not the identity (like `test.vrma`'s) must give normalized rotations that turn the rest
//! world bone directions into the animated ones.

use super::*;
use crate::scene::motion::Trs;
use crate::scene::{Channel, ChannelPath, Interpolation, Node};
use glam::{Mat4, Quat, Vec3};
use std::f32::consts::FRAC_PI_2;

fn node(name: &str, parent: Option<usize>, rest: Trs, children: Vec<usize>) -> Node {
    Node {
        children,
        ..Node::new(name, parent, rest)
    }
}

fn trs(translation: Vec3, rotation: Quat) -> Trs {
    Trs {
        translation,
        rotation,
        scale: Vec3::ONE,
    }
}

fn channel(node: usize, path: ChannelPath, values: Vec<f32>, components: usize) -> Channel {
    Channel {
        node,
        path,
        interpolation: Interpolation::Linear,
        times: vec![0.0, 1.0],
        values,
        components,
    }
}

/// Root → hips (turned like a Blender export) → upper arm (turned again) → hand; plus an
/// expression node and a lookAt node. The arm's rotation and the hips' translation are
/// animated over one second.
fn clip(arm_turn: Quat) -> VrmaClip {
    let hips_rest = Quat::from_xyzw(0.5, 0.5, -0.5, 0.5);
    let arm_rest = Quat::from_rotation_z(0.4);
    let nodes = vec![
        node("root", None, Trs::IDENTITY, vec![1]),
        node(
            "hips",
            Some(0),
            trs(Vec3::new(0.0, 1.0, 0.0), hips_rest),
            vec![2],
        ),
        node(
            "arm",
            Some(1),
            trs(Vec3::new(0.1, 0.2, 0.3), arm_rest),
            vec![3],
        ),
        node(
            "hand",
            Some(2),
            trs(Vec3::new(0.0, 0.3, 0.0), Quat::IDENTITY),
            vec![],
        ),
        node("happy", None, Trs::IDENTITY, vec![]),
        node("lookAt", None, Trs::IDENTITY, vec![]),
    ];
    let mut scene = Scene {
        nodes,
        ..Scene::default()
    };
    let worlds = Pose::rest(&scene).world_transforms(&scene);
    for (n, w) in scene.nodes.iter_mut().zip(worlds) {
        n.world = w;
    }
    let end = arm_rest * arm_turn;
    let look = Quat::from_rotation_y(0.3) * Quat::from_rotation_x(0.2);
    let animation = Animation {
        name: "clip".into(),
        channels: vec![
            channel(
                2,
                ChannelPath::Rotation,
                [arm_rest.to_array(), end.to_array()].concat(),
                4,
            ),
            channel(
                1,
                ChannelPath::Translation,
                vec![0.0, 1.0, 0.0, 0.0, 1.0, 0.0],
                3,
            ),
            channel(
                4,
                ChannelPath::Translation,
                vec![0.0, 0.0, 0.0, 2.0, 0.0, 0.0],
                3,
            ),
            channel(
                5,
                ChannelPath::Rotation,
                [Quat::IDENTITY.to_array(), look.to_array()].concat(),
                4,
            ),
        ],
        duration: 1.0,
    };
    VrmaClip {
        scene,
        animation,
        bones: vec![(HumanBone::Hips, 1), (HumanBone::LeftUpperArm, 2)],
        expressions: vec![("happy".into(), 4)],
        look_at: Some(5),
    }
}

#[test]
fn normalized_rotations_turn_rest_directions_into_animated_ones() {
    let clip = clip(Quat::from_rotation_x(FRAC_PI_2));
    let rest = Pose::rest(&clip.scene).world_transforms(&clip.scene);
    let mut pose = Pose::rest(&clip.scene);
    clip.animation.apply(1.0, &mut pose);
    let animated = pose.world_transforms(&clip.scene);
    let dir = |w: &[Mat4]| (w[3].w_axis - w[2].w_axis).truncate().normalize();
    let rotations = retarget::normalized_rotations(&clip, &pose);
    assert_eq!(rotations.len(), 1, "only the animated bone: {rotations:?}");
    let (bone, n) = rotations[0];
    assert_eq!(bone, HumanBone::LeftUpperArm);
    let moved = n * dir(&rest);
    assert!(
        (moved - dir(&animated)).length() < 1e-5,
        "{moved} vs {}",
        dir(&animated)
    );
    assert!((moved - dir(&rest)).length() > 0.1, "the arm did move");
}

#[test]
fn the_rest_of_the_clip_is_the_identity() {
    let clip = clip(Quat::from_rotation_x(FRAC_PI_2));
    let mut pose = Pose::rest(&clip.scene);
    clip.animation.apply(0.0, &mut pose);
    let (_, n) = retarget::normalized_rotations(&clip, &pose)[0];
    assert!(n.dot(Quat::IDENTITY).abs() > 1.0 - 1e-6, "{n:?}");
}

#[test]
fn expressions_clamp_and_look_at_reads_yaw_and_pitch() {
    let clip = clip(Quat::IDENTITY);
    let sample = clip.sample(0.25, &Scene::default());
    assert_eq!(sample.expressions, vec![("happy".to_string(), 0.5)]);
    let sample = clip.sample(1.0, &Scene::default());
    assert_eq!(sample.expressions, vec![("happy".to_string(), 1.0)]);
    let (yaw, pitch) = sample.look_at.unwrap();
    assert!((yaw - 0.3f32.to_degrees()).abs() < 1e-3, "{yaw}");
    assert!((pitch - 0.2f32.to_degrees()).abs() < 1e-3, "{pitch}");
    assert_eq!(clip.duration(), 1.0);
    // No avatar: no hips offset to scale.
    assert_eq!(sample.pose.hips_translation, None);
}
