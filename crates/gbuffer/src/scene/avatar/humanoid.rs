//! The humanoid: which node is which bone, the rest pose, and the normalized-bone frame.
//!
//! VRM 1.0 poses and VRMA clips rotate *normalized* bones: bones whose rest rotation is the
//! identity in a world-aligned frame. A raw bone keeps its rest local rotation `L` and rest
//! world rotation `W`; a normalized local rotation `N` becomes the raw local rotation
//! `L · W⁻¹ · N · W` (`VRMC_vrm_animation-1.0/how_to_transform_human_pose.md`).

use super::human_bone::HumanBone;
use glam::{Mat4, Quat, Vec3};

/// One humanoid bone: its node and rest pose (the node's transform as loaded).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoneRest {
    /// The bone.
    pub bone: HumanBone,
    /// Index into `Scene::nodes`.
    pub node: usize,
    /// Rest local translation.
    pub translation: Vec3,
    /// Rest local rotation `L`.
    pub rotation: Quat,
    /// Rest local scale (positive, checked at load).
    pub scale: Vec3,
    /// Rest world transform.
    pub world: Mat4,
    /// Rest world rotation `W`.
    pub world_rotation: Quat,
}

impl BoneRest {
    /// The rest pose of `bone` on a node with rest local transform `local` and rest world
    /// transform `world`.
    pub fn new(bone: HumanBone, node: usize, local: Mat4, world: Mat4) -> BoneRest {
        let (scale, rotation, translation) = local.to_scale_rotation_translation();
        let (_, world_rotation, _) = world.to_scale_rotation_translation();
        BoneRest {
            bone,
            node,
            translation,
            rotation: rotation.normalize(),
            scale,
            world,
            world_rotation: world_rotation.normalize(),
        }
    }

    /// The raw bone's local rotation for the normalized local rotation `normalized`:
    /// `L · W⁻¹ · N · W`. The identity gives the rest rotation `L`.
    pub fn raw_local_rotation(&self, normalized: Quat) -> Quat {
        let w = self.world_rotation;
        (self.rotation * w.inverse() * normalized * w).normalize()
    }

    /// The normalized local rotation of the raw local rotation `raw`: `W · L⁻¹ · R · W⁻¹`
    /// (the inverse of [`BoneRest::raw_local_rotation`]).
    pub fn normalized_local_rotation(&self, raw: Quat) -> Quat {
        let w = self.world_rotation;
        (w * self.rotation.inverse() * raw * w.inverse()).normalize()
    }
}

/// The humanoid bones present, in [`HumanBone`] order (hips first).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Humanoid {
    /// Each present bone with its node and rest pose.
    pub bones: Vec<BoneRest>,
}

impl Humanoid {
    /// The bone `bone`, if the avatar has it.
    pub fn get(&self, bone: HumanBone) -> Option<&BoneRest> {
        self.bones.iter().find(|b| b.bone == bone)
    }

    /// The node of `bone`, if the avatar has it.
    pub fn node(&self, bone: HumanBone) -> Option<usize> {
        self.get(bone).map(|b| b.node)
    }

    /// How many optional bones (VRM 1.0's list) the avatar leaves out.
    pub fn missing_optional(&self) -> usize {
        HumanBone::all()
            .filter(|b| !b.required(false) && self.get(*b).is_none())
            .count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::FRAC_PI_2;

    fn close(a: Quat, b: Quat) -> bool {
        a.dot(b).abs() > 1.0 - 1e-5
    }

    #[test]
    fn identity_normalized_pose_is_the_rest_pose() {
        let parent = Mat4::from_rotation_x(0.7);
        let local = Mat4::from_rotation_translation(Quat::from_rotation_z(0.3), Vec3::Y);
        let rest = BoneRest::new(HumanBone::Spine, 1, local, parent * local);
        assert!(close(
            rest.raw_local_rotation(Quat::IDENTITY),
            rest.rotation
        ));
        assert!(close(rest.rotation, Quat::from_rotation_z(0.3)));
    }

    #[test]
    fn a_normalized_rotation_turns_the_bone_about_the_world_axis() {
        // The bone's parent is turned 90° about +Y, so the bone's local X is world -Z.
        let parent = Mat4::from_rotation_y(FRAC_PI_2);
        let local = Mat4::IDENTITY;
        let rest = BoneRest::new(HumanBone::LeftUpperArm, 3, local, parent * local);
        // A normalized rotation of 90° about world +X ...
        let normalized = Quat::from_rotation_x(FRAC_PI_2);
        let raw = rest.raw_local_rotation(normalized);
        // ... is a local rotation that, under the parent, turns about world +X too.
        let world_after = Quat::from_rotation_y(FRAC_PI_2) * raw;
        let expected = normalized * rest.world_rotation;
        assert!(
            close(world_after, expected),
            "{world_after:?} vs {expected:?}"
        );
        // In the parent's frame that is a turn about local +Z (world +X = parent's local +Z).
        assert!(close(raw, Quat::from_rotation_z(FRAC_PI_2)), "{raw:?}");
        assert!(close(rest.normalized_local_rotation(raw), normalized));
    }
}
