//! VRMA clips (`VRMC_vrm_animation`): a glTF animation of a humanoid skeleton of its own,
//! with expression weights and a gaze, retargeted onto any VRM avatar.
//!
//! A `.vrma` is a GLB whose extension names which nodes are humanoid bones, which nodes
//! carry expression weights (their translation x) and which node is the lookAt (its
//! rotation is the gaze, read as three-vrm does). Loading is [`crate::scene::load_vrma`];
//! the retargeting is in [`retarget`].

pub mod retarget;

use super::{HumanoidPose, Pose};
use crate::scene::{Animation, HumanBone, Scene};

/// A loaded VRMA clip.
#[derive(Debug, Clone)]
pub struct VrmaClip {
    /// The clip's own nodes in their rest pose (a VRM T-pose, per the spec).
    pub scene: Scene,
    /// The clip: the file's first animation (an empty one when the file has none).
    pub animation: Animation,
    /// Which clip node is which humanoid bone (indices into `scene.nodes`, checked).
    pub bones: Vec<(HumanBone, usize)>,
    /// Which clip node carries which expression's weight, by VRM 1.0 key.
    pub expressions: Vec<(String, usize)>,
    /// The lookAt node, if any.
    pub look_at: Option<usize>,
}

/// A clip sampled at one time and retargeted onto one avatar.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VrmaSample {
    /// The humanoid pose (normalized rotations of the animated bones, hips offset).
    pub pose: HumanoidPose,
    /// Expression weights (0..1) of the animated expressions, by VRM 1.0 key.
    pub expressions: Vec<(String, f32)>,
    /// The gaze as yaw and pitch in degrees (positive: the avatar's left, down), for
    /// [`super::apply_look_at`]; `None` when the clip does not animate a lookAt node.
    pub look_at: Option<(f32, f32)>,
}

impl VrmaClip {
    /// The clip's length in seconds.
    pub fn duration(&self) -> f32 {
        self.animation.duration
    }

    /// The clip at clip time `time` (seconds; see `Playback::clip_time` for looping),
    /// retargeted onto the avatar `avatar`.
    pub fn sample(&self, time: f32, avatar: &Scene) -> VrmaSample {
        let mut pose = Pose::rest(&self.scene);
        self.animation.apply(time, &mut pose);
        VrmaSample {
            pose: HumanoidPose {
                rotations: retarget::normalized_rotations(self, &pose),
                hips_translation: retarget::hips_offset(self, &pose, avatar),
            },
            expressions: retarget::expression_weights(self, &pose),
            look_at: retarget::look_at_angles(self, &pose),
        }
    }
}

#[cfg(test)]
mod tests;
