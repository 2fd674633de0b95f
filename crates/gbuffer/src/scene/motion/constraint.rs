//! Node constraints (`VRMC_node_constraint` 1.0) applied to a pose, following the
//! specification's example implementations (as three-vrm's `three-vrm-node-constraint`).

use super::Pose;
use crate::scene::{ConstraintKind, NodeConstraint, Scene};
use glam::{Mat4, Quat};

/// Applies every constraint of `scene.node_constraints` to `pose`, in their order (each
/// after those it depends on, as the loader sorted them). Run it after animation, humanoid
/// pose and expressions and before spring bones. Constraints naming a node the pose does
/// not have are skipped.
pub fn apply_constraints(scene: &Scene, pose: &mut Pose) {
    let count = scene.nodes.len().min(pose.locals.len());
    let mut worlds: Option<Vec<Mat4>> = None;
    for c in &scene.node_constraints {
        if c.destination >= count || c.source >= count {
            continue;
        }
        let target = match c.kind {
            ConstraintKind::Aim(_) => {
                let worlds = worlds.get_or_insert_with(|| pose.world_transforms(scene));
                aim(scene, c, worlds)
            }
            _ => local(scene, pose, c),
        };
        let rest = scene.nodes[c.destination].rest.rotation;
        pose.locals[c.destination].rotation = rest.slerp(target, c.weight).normalize();
        worlds = None;
    }
}

/// The full-weight rotation of a roll or rotation constraint.
fn local(scene: &Scene, pose: &Pose, c: &NodeConstraint) -> Quat {
    let dst_rest = scene.nodes[c.destination].rest.rotation;
    let src_rest = scene.nodes[c.source].rest.rotation;
    let src = pose.locals[c.source].rotation;
    let delta = src_rest.inverse() * src;
    match c.kind {
        ConstraintKind::Roll(axis) => {
            let in_parent = src_rest * delta * src_rest.inverse();
            let in_dst = dst_rest.inverse() * in_parent * dst_rest;
            let axis = axis.vector();
            let swing = Quat::from_rotation_arc(axis, (in_dst * axis).normalize());
            dst_rest * swing.inverse() * in_dst
        }
        _ => dst_rest * delta,
    }
}

/// The full-weight rotation of an aim constraint under the world transforms `worlds`.
fn aim(scene: &Scene, c: &NodeConstraint, worlds: &[Mat4]) -> Quat {
    let ConstraintKind::Aim(axis) = c.kind else {
        return scene.nodes[c.destination].rest.rotation;
    };
    let dst_rest = scene.nodes[c.destination].rest.rotation;
    let parent = scene.nodes[c.destination]
        .parent
        .map_or(Quat::IDENTITY, |p| {
            worlds[p].to_scale_rotation_translation().1.normalize()
        });
    let from = (parent * dst_rest * axis.vector()).normalize();
    let to = worlds[c.source].w_axis.truncate() - worlds[c.destination].w_axis.truncate();
    let Some(to) = to.try_normalize() else {
        return dst_rest;
    };
    parent.inverse() * Quat::from_rotation_arc(from, to) * parent * dst_rest
}
