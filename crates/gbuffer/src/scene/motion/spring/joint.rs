//! One joint's fixed step: verlet integration of its tail, the length constraint, collider
//! push-out, and the rotation that points the joint at the new tail (the `VRMC_springBone`
//! reference algorithm, as three-vrm's `VRMSpringBoneJoint.update` does it).

use super::collide::collide;
use crate::scene::motion::{Pose, Trs};
use crate::scene::{Scene, SpringJoint, SpringTail};
use glam::{Mat4, Quat, Vec3};

/// Most collider passes per step. The reference algorithm makes one: each push-out is
/// followed by the length constraint, which can move the tail back into the collider; the
/// passes repeat while a collider still overlaps (the first pass is the reference).
pub(crate) const COLLISION_PASSES: usize = 16;

/// What a joint needs that does not change while it runs.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JointSetup {
    /// The joint's parameters (node, tail, forces).
    pub joint: SpringJoint,
    /// The node whose space inertia is evaluated in.
    pub center: Option<usize>,
    /// Indices into `SpringBones::colliders`, of all the spring's collider groups in order.
    pub colliders: Vec<usize>,
    /// The tail's direction in the joint's local space in the rest pose (unit).
    pub bone_axis: Vec3,
    /// The joint's rest rotation.
    pub rest_rotation: Quat,
}

/// A tail's state, in its spring's centre space (world space without a centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TailState {
    /// Where the tail was one step ago.
    pub prev: Vec3,
    /// Where the tail is now.
    pub current: Vec3,
}

/// The tail's position in the joint's local space under `pose`: the local translations of
/// the nodes from the tail up to (not including) the joint.
pub(crate) fn tail_local(scene: &Scene, pose: &Pose, joint: &SpringJoint) -> Vec3 {
    let tail = match joint.tail {
        SpringTail::Local(p) => return p,
        SpringTail::Node(t) => t,
    };
    let local = |i: usize| pose.locals.get(i).copied().unwrap_or(scene.nodes[i].rest);
    let mut p = local(tail).translation;
    let mut at = scene.nodes[tail].parent;
    for _ in 0..scene.nodes.len() {
        match at {
            Some(i) if i == joint.node => return p,
            Some(i) => {
                p = local(i).matrix().transform_point3(p);
                at = scene.nodes[i].parent;
            }
            None => break,
        }
    }
    p
}

/// The joint's world transform with its rest rotation (the pose's translation and scale)
/// under the parent world transform of `worlds`.
pub(crate) fn initial_world(
    scene: &Scene,
    pose: &Pose,
    setup: &JointSetup,
    worlds: &[Mat4],
) -> Mat4 {
    let node = setup.joint.node;
    let parent = scene.nodes[node]
        .parent
        .map_or(Mat4::IDENTITY, |p| worlds[p]);
    let local = pose
        .locals
        .get(node)
        .copied()
        .unwrap_or(scene.nodes[node].rest);
    let init = Trs {
        rotation: setup.rest_rotation,
        ..local
    };
    parent * init.matrix()
}

/// The world to centre-space transform and its inverse.
pub(crate) fn center_space(center: Option<usize>, worlds: &[Mat4]) -> (Mat4, Mat4) {
    match center {
        Some(c) => (worlds[c].inverse(), worlds[c]),
        None => (Mat4::IDENTITY, Mat4::IDENTITY),
    }
}

/// `tail` moved onto the sphere of radius `length` around `head` (along `fallback` when it
/// sits on the head).
fn keep_length(head: Vec3, tail: Vec3, length: f32, fallback: Vec3) -> Vec3 {
    head + (tail - head).try_normalize().unwrap_or(fallback) * length
}

/// Advances `state` by `dt` and returns the joint's new local rotation. `worlds` are the
/// current world transforms (earlier joints already applied).
pub(crate) fn step(
    scene: &Scene,
    pose: &Pose,
    setup: &JointSetup,
    state: &mut TailState,
    worlds: &[Mat4],
    dt: f32,
) -> Quat {
    let j = &setup.joint;
    let init = initial_world(scene, pose, setup, worlds);
    let head = init.w_axis.truncate();
    let length = init.transform_vector3(tail_local(scene, pose, j)).length();
    let (to_center, from_center) = center_space(setup.center, worlds);
    let axis_world = init
        .transform_vector3(setup.bone_axis)
        .normalize_or(Vec3::Y);
    let axis_center = to_center.transform_vector3(axis_world).normalize_or_zero();
    let moved = state.current
        + (state.current - state.prev) * (1.0 - j.drag_force)
        + axis_center * (j.stiffness * dt);
    let gravity = j.gravity_dir * (j.gravity_power * dt);
    let mut next = keep_length(
        head,
        from_center.transform_point3(moved) + gravity,
        length,
        axis_world,
    );
    for _ in 0..COLLISION_PASSES {
        let mut touched = false;
        for &c in &setup.colliders {
            let Some(collider) = scene.spring_bones.colliders.get(c) else {
                continue;
            };
            let world = worlds.get(collider.node).copied().unwrap_or(Mat4::IDENTITY);
            let (distance, dir) = collide(&collider.shape, &world, next, j.hit_radius);
            if distance < 0.0 {
                next = keep_length(head, next - dir * distance, length, axis_world);
                touched = true;
            }
        }
        if !touched {
            break;
        }
    }
    state.prev = state.current;
    state.current = to_center.transform_point3(next);
    let to = init.inverse().transform_point3(next).try_normalize();
    let turn = to.map_or(Quat::IDENTITY, |to| {
        Quat::from_rotation_arc(setup.bone_axis, to)
    });
    (setup.rest_rotation * turn).normalize()
}
