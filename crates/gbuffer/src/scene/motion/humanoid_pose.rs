//! Humanoid poses: normalized local rotations of humanoid bones (and a hips offset),
//! applied to an avatar's raw bones through the rest-pose correction of
//! `VRMC_vrm_animation-1.0/how_to_transform_human_pose.md`.
//!
//! The normalized frame is the VRM 1.0 one: the avatar faces +Z, +Y is up and +X is the
//! avatar's left. A VRM 0.x avatar faces −Z, so its normalized frame is that one turned 180°
//! about Y (what three-vrm's `createVRMAnimationClip` does by negating x and z of rotations
//! and of the hips position): the same pose then looks the same on both versions.

use super::Pose;
use crate::scene::{BoneRest, HumanBone, Scene};
use glam::{Quat, Vec3};

/// How far [`HumanoidPose::apose`] lowers each upper arm from the T-pose, in degrees.
pub const APOSE_ARM_DEGREES: f32 = 45.0;

/// A pose of the humanoid in normalized bones.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HumanoidPose {
    /// Normalized local rotations (identity = the VRM T-pose), in the VRM 1.0 frame.
    pub rotations: Vec<(HumanBone, Quat)>,
    /// Offset of the hips from their rest position, metres, in the VRM 1.0 frame.
    pub hips_translation: Option<Vec3>,
}

/// The rotation from the VRM 1.0 normalized frame (+Z front) to the avatar's frame:
/// the identity for +Z avatars, 180° about Y for VRM 0.x avatars (which face −Z).
pub fn avatar_frame(scene: &Scene) -> Quat {
    if scene.front.z < 0.0 {
        Quat::from_rotation_y(std::f32::consts::PI)
    } else {
        Quat::IDENTITY
    }
}

impl HumanoidPose {
    /// The T-pose: every normalized rotation the identity (the VRM rest pose is a T-pose).
    pub fn tpose() -> HumanoidPose {
        HumanoidPose::default()
    }

    /// The A-pose: the T-pose with both upper arms lowered by [`APOSE_ARM_DEGREES`] about
    /// the front axis (the left arm, along +X, turns about −Z; the right arm about +Z).
    pub fn apose() -> HumanoidPose {
        let angle = APOSE_ARM_DEGREES.to_radians();
        HumanoidPose {
            rotations: vec![
                (HumanBone::LeftUpperArm, Quat::from_rotation_z(-angle)),
                (HumanBone::RightUpperArm, Quat::from_rotation_z(angle)),
            ],
            hips_translation: None,
        }
    }

    /// The normalized rotation given for `bone`, if any (the last one when given twice).
    pub fn rotation(&self, bone: HumanBone) -> Option<Quat> {
        self.rotations
            .iter()
            .rev()
            .find(|(b, _)| *b == bone)
            .map(|(_, q)| *q)
    }

    /// Sets the local rotations of the avatar's bones in `pose` (and the hips translation
    /// when given). Bones the pose leaves out keep their rest rotation. A bone the avatar
    /// lacks (say `upperChest`) passes its rotation on to its present descendants, as
    /// `how_to_transform_human_pose.md` recommends. A scene without an avatar is left as is.
    pub fn apply(&self, scene: &Scene, pose: &mut Pose) {
        let Some(avatar) = scene.avatar.as_ref() else {
            return;
        };
        let frame = avatar_frame(scene);
        let humanoid = &avatar.humanoid;
        for rest in &humanoid.bones {
            let mut normalized = self.rotation(rest.bone).unwrap_or(Quat::IDENTITY);
            let mut above = rest.bone.parent();
            while let Some(bone) = above.filter(|b| humanoid.get(*b).is_none()) {
                if let Some(q) = self.rotation(bone) {
                    normalized = q * normalized;
                }
                above = bone.parent();
            }
            if normalized == Quat::IDENTITY && self.rotation(rest.bone).is_none() {
                continue;
            }
            set_normalized_rotation(rest, frame * normalized * frame.inverse(), pose);
        }
        if let (Some(offset), Some(hips)) = (self.hips_translation, humanoid.get(HumanBone::Hips)) {
            set_hips_offset(hips, frame * offset, pose);
        }
    }
}

/// Writes the raw local rotation of `rest` for the normalized rotation `normalized` (already
/// in the avatar's frame) into `pose`.
pub(crate) fn set_normalized_rotation(rest: &BoneRest, normalized: Quat, pose: &mut Pose) {
    if let Some(local) = pose.locals.get_mut(rest.node) {
        local.rotation = rest.raw_local_rotation(normalized);
    }
}

/// Moves the hips `offset` (world frame) away from their rest world position, under the
/// parent's rest world transform.
fn set_hips_offset(hips: &BoneRest, offset: Vec3, pose: &mut Pose) {
    let local_rest =
        glam::Mat4::from_scale_rotation_translation(hips.scale, hips.rotation, hips.translation);
    let parent_world = hips.world * local_rest.inverse();
    let target = hips.world.w_axis.truncate() + offset;
    if let Some(local) = pose.locals.get_mut(hips.node) {
        local.translation = parent_world.inverse().transform_point3(target);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apose_lowers_both_arms_in_the_vrm1_frame() {
        let pose = HumanoidPose::apose();
        let left = pose.rotation(HumanBone::LeftUpperArm).unwrap() * Vec3::X;
        let right = pose.rotation(HumanBone::RightUpperArm).unwrap() * Vec3::NEG_X;
        let s = APOSE_ARM_DEGREES.to_radians().sin();
        assert!((left.y + s).abs() < 1e-5 && left.x > 0.0, "{left}");
        assert!((right.y + s).abs() < 1e-5 && right.x < 0.0, "{right}");
    }

    #[test]
    fn the_vrm0_frame_mirrors_x_and_z() {
        let scene = Scene {
            front: Vec3::NEG_Z,
            ..Scene::default()
        };
        let f = avatar_frame(&scene);
        let q = Quat::from_xyzw(0.1, 0.2, 0.3, 0.9).normalize();
        let turned = f * q * f.inverse();
        let expected = Quat::from_xyzw(-q.x, q.y, -q.z, q.w);
        assert!(turned.dot(expected).abs() > 1.0 - 1e-6);
        assert!((f * Vec3::new(1.0, 2.0, 3.0) - Vec3::new(-1.0, 2.0, -3.0)).length() < 1e-5);
    }
}
