//! LookAt: turning the eyes toward a target (`VRMC_vrm-1.0/lookAt.md`, three-vrm's
//! `VRMLookAt`, `VRMLookAtBoneApplier` and `VRMLookAtExpressionApplier`).
//!
//! The lookAt space has its origin at `offsetFromHeadBone` in the head's frame and the
//! head's rest world rotation taken out, so at rest it is world-aligned, facing the avatar's
//! front (+Z; −Z for VRM 0.x). Yaw is positive toward the avatar's left, pitch toward down,
//! both in degrees. The range maps turn them into eye-bone angles (type `bone`) or into
//! `lookLeft/Right/Up/Down` weights (type `expression`).

use super::expressions::find_expression;
use super::humanoid_pose::{avatar_frame, set_normalized_rotation};
use super::Pose;
use crate::scene::{HumanBone, LookAtType, Scene};
use glam::{Mat4, Quat, Vec3};

/// The yaw and pitch (degrees) of `target_world` seen from the avatar's lookAt origin under
/// `pose`; `None` when the scene is not an avatar with a head.
pub fn look_at_angles(scene: &Scene, target_world: Vec3, pose: &Pose) -> Option<(f32, f32)> {
    let avatar = scene.avatar.as_ref()?;
    let head = avatar.humanoid.get(HumanBone::Head)?;
    let head_world = *pose.world_transforms(scene).get(head.node)?;
    let space = head_world
        * Mat4::from_translation(avatar.look_at.offset_from_head_bone)
        * Mat4::from_quat(head.world_rotation.inverse() * avatar_frame(scene));
    let local = space.inverse().transform_point3(target_world);
    if !local.is_finite() {
        return Some((0.0, 0.0));
    }
    let yaw = local.x.atan2(local.z).to_degrees();
    let pitch = (-local.y)
        .atan2((local.x * local.x + local.z * local.z).sqrt())
        .to_degrees();
    Some((yaw, pitch))
}

/// Applies a gaze of `yaw` and `pitch` (degrees, as [`look_at_angles`] gives them).
///
/// Type `bone`: sets the normalized rotations of `leftEye` and `rightEye` to
/// `Ry(yaw') · Rx(pitch')` with the range-mapped angles, and returns nothing. Type
/// `expression`: returns the weights of the avatar's `lookLeft/Right/Up/Down` expressions,
/// for [`super::apply_expressions`] (so `overrideLookAt` applies to them).
pub fn apply_look_at(scene: &Scene, yaw: f32, pitch: f32, pose: &mut Pose) -> Vec<(String, f32)> {
    let Some(avatar) = scene.avatar.as_ref() else {
        return Vec::new();
    };
    let l = &avatar.look_at;
    let vertical = if pitch > 0.0 {
        l.vertical_down.map(pitch)
    } else {
        -l.vertical_up.map(pitch)
    };
    match l.kind {
        LookAtType::Bone => {
            let frame = avatar_frame(scene);
            let eyes = [
                (HumanBone::LeftEye, &l.horizontal_outer, &l.horizontal_inner),
                (
                    HumanBone::RightEye,
                    &l.horizontal_inner,
                    &l.horizontal_outer,
                ),
            ];
            for (bone, toward_left, toward_right) in eyes {
                let Some(rest) = avatar.humanoid.get(bone) else {
                    continue;
                };
                let horizontal = if yaw > 0.0 {
                    toward_left.map(yaw)
                } else {
                    -toward_right.map(yaw)
                };
                let normalized = Quat::from_rotation_y(horizontal.to_radians())
                    * Quat::from_rotation_x(vertical.to_radians());
                set_normalized_rotation(rest, frame * normalized * frame.inverse(), pose);
            }
            Vec::new()
        }
        LookAtType::Expression => {
            let horizontal = l.horizontal_outer.map(yaw);
            let weights = [
                ("lookLeft", if yaw > 0.0 { horizontal } else { 0.0 }),
                ("lookRight", if yaw < 0.0 { horizontal } else { 0.0 }),
                ("lookDown", vertical.max(0.0)),
                ("lookUp", (-vertical).max(0.0)),
            ];
            weights
                .into_iter()
                .filter(|(name, _)| find_expression(avatar, name).is_some())
                .map(|(name, w)| (name.to_string(), w))
                .collect()
        }
    }
}

/// Turns the eyes toward `target_world` (see [`look_at_angles`] and [`apply_look_at`]);
/// returns the lookAt expression weights for type `expression`, nothing for type `bone`.
/// Call it after the humanoid pose (the head's pose places the lookAt origin) and before
/// [`super::apply_expressions`].
pub fn look_at(scene: &Scene, target_world: Vec3, pose: &mut Pose) -> Vec<(String, f32)> {
    match look_at_angles(scene, target_world, pose) {
        Some((yaw, pitch)) => apply_look_at(scene, yaw, pitch, pose),
        None => Vec::new(),
    }
}
