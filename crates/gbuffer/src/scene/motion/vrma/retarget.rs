//! Retargeting a VRMA clip's pose onto normalized bones (three-vrm's
//! `VRMAnimationLoaderPlugin` and `createVRMAnimationClip`,
//! `VRMC_vrm_animation-1.0/how_to_transform_human_pose.md`).
//!
//! A clip bone's animated local rotation `R` is relative to the clip's own rest pose; its
//! normalized rotation is `P · R · W⁻¹`, with `W` the bone's rest world rotation and `P` the
//! rest world rotation of its nearest humanoid ancestor present in the clip (the hips'
//! parent node for the hips). The hips translation goes to model space through the hips'
//! parent, is scaled by avatar hips height / clip hips height, and becomes an offset from
//! the avatar's rest hips position in the VRM 1.0 frame.

use super::VrmaClip;
use crate::scene::motion::{avatar_frame, Pose};
use crate::scene::{ChannelPath, HumanBone, Scene};
use glam::{EulerRot, Mat4, Quat, Vec3};

/// Whether the clip animates `path` of `node`.
fn animated(clip: &VrmaClip, node: usize, path: ChannelPath) -> bool {
    clip.animation
        .channels
        .iter()
        .any(|c| c.node == node && c.path == path)
}

fn node_of(clip: &VrmaClip, bone: HumanBone) -> Option<usize> {
    clip.bones.iter().find(|(b, _)| *b == bone).map(|(_, n)| *n)
}

fn rest_world(clip: &VrmaClip, node: usize) -> Mat4 {
    clip.scene
        .nodes
        .get(node)
        .map_or(Mat4::IDENTITY, |n| n.world)
}

fn rotation_of(m: Mat4) -> Quat {
    m.to_scale_rotation_translation().1.normalize()
}

/// The rest world transform the bone's normalized frame hangs from: its nearest humanoid
/// ancestor in the clip, or the hips' parent node (identity at the scene root).
fn parent_rest_world(clip: &VrmaClip, bone: HumanBone) -> Mat4 {
    let mut above = bone.parent();
    while let Some(b) = above {
        if let Some(node) = node_of(clip, b) {
            return rest_world(clip, node);
        }
        above = b.parent();
    }
    node_of(clip, HumanBone::Hips)
        .and_then(|hips| clip.scene.nodes.get(hips)?.parent)
        .map_or(Mat4::IDENTITY, |p| rest_world(clip, p))
}

/// The normalized rotations (VRM 1.0 frame) of the bones whose rotation the clip animates,
/// from the clip pose `pose`, in [`HumanBone`] order.
pub fn normalized_rotations(clip: &VrmaClip, pose: &Pose) -> Vec<(HumanBone, Quat)> {
    let mut out: Vec<(HumanBone, Quat)> = clip
        .bones
        .iter()
        .filter(|(_, node)| animated(clip, *node, ChannelPath::Rotation))
        .filter_map(|&(bone, node)| {
            let local = pose.locals.get(node)?.rotation;
            let parent = rotation_of(parent_rest_world(clip, bone));
            let world = rotation_of(rest_world(clip, node));
            Some((bone, (parent * local * world.inverse()).normalize()))
        })
        .collect();
    out.sort_by_key(|(b, _)| *b);
    out
}

/// The hips offset (VRM 1.0 frame, metres) for `avatar`, when the clip animates the hips'
/// translation.
pub fn hips_offset(clip: &VrmaClip, pose: &Pose, avatar: &Scene) -> Option<Vec3> {
    let hips = node_of(clip, HumanBone::Hips)?;
    if !animated(clip, hips, ChannelPath::Translation) {
        return None;
    }
    let avatar_hips = avatar.avatar.as_ref()?.humanoid.get(HumanBone::Hips)?;
    let parent = parent_rest_world(clip, HumanBone::Hips);
    let model = parent.transform_point3(pose.locals.get(hips)?.translation);
    let clip_height = rest_world(clip, hips).w_axis.y;
    let avatar_rest = avatar_hips.world.w_axis.truncate();
    let scale = if clip_height.abs() > 1e-6 {
        avatar_rest.y / clip_height
    } else {
        1.0
    };
    Some(model * scale - avatar_frame(avatar).inverse() * avatar_rest)
}

/// The weights (translation x, clamped to 0..1 as the spec requires) of the expressions
/// whose node the clip animates, sorted by name.
pub fn expression_weights(clip: &VrmaClip, pose: &Pose) -> Vec<(String, f32)> {
    let mut out: Vec<(String, f32)> = clip
        .expressions
        .iter()
        .filter(|(_, node)| animated(clip, *node, ChannelPath::Translation))
        .filter_map(|(name, node)| {
            let x = pose.locals.get(*node)?.translation.x;
            Some((
                name.clone(),
                if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) },
            ))
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// The gaze (yaw, pitch in degrees) of the lookAt node's animated local rotation, read as
/// Y-X-Z Euler angles like three-vrm's `VRMLookAtQuaternionProxy`.
pub fn look_at_angles(clip: &VrmaClip, pose: &Pose) -> Option<(f32, f32)> {
    let node = clip.look_at?;
    if !animated(clip, node, ChannelPath::Rotation) {
        return None;
    }
    let (yaw, pitch, _) = pose.locals.get(node)?.rotation.to_euler(EulerRot::YXZ);
    Some((yaw.to_degrees(), pitch.to_degrees()))
}
