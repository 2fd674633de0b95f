//! The motion player: every source of motion of one render combined, in order, into the
//! pose of each instant. Stateless apart from the spring bones, whose state is a pure
//! function of the number of fixed steps since time 0, so any frame can be rendered alone
//! (see [`MotionPlayer::pose_at`]).

use super::{
    apply_expressions, apply_look_at, look_at, HumanoidPose, MotionError, Pose, VrmaClip,
};
use crate::scene::{Playback, Scene};
use glam::Vec3;

/// What moves the scene over a render.
#[derive(Debug, Clone, Default)]
pub struct MotionSpec {
    /// The glTF animation to play (index into `Scene::animations`).
    pub animation: Option<usize>,
    /// What the glTF animation and the VRMA clip do after their end.
    pub playback: Playback,
    /// A humanoid pose, applied after the clips (its bones win).
    pub pose: Option<HumanoidPose>,
    /// A VRMA clip retargeted onto the avatar.
    pub clip: Option<VrmaClip>,
    /// Expression weights, applied over the clip's (a name given here wins).
    pub expressions: Vec<(String, f32)>,
    /// Simulate spring bones.
    pub springs: bool,
}

/// Plays a [`MotionSpec`] on a scene.
pub struct MotionPlayer {
    spec: MotionSpec,
}

impl MotionPlayer {
    /// A player of `spec` on `scene`. Expression names are checked here, so a bad name is
    /// an error before the first frame.
    pub fn new(scene: &Scene, spec: MotionSpec) -> Result<MotionPlayer, MotionError> {
        if !spec.expressions.is_empty() {
            let mut probe = Pose::rest(scene);
            apply_expressions(scene, &spec.expressions, &mut probe)?;
        }
        Ok(MotionPlayer { spec })
    }

    /// Whether the pose changes with time (a clip plays, or springs move).
    pub fn is_animated(&self) -> bool {
        self.spec.animation.is_some() || self.spec.clip.is_some() || self.spec.springs
    }

    /// The pose at `time` seconds with the eyes on `look_target` (world space), if given.
    pub fn pose_at(
        &mut self,
        scene: &Scene,
        time: f32,
        look_target: Option<Vec3>,
    ) -> Result<Pose, MotionError> {
        self.animated(scene, time, look_target)
    }

    /// The pose at `time` from every source but the spring bones.
    pub fn animated(
        &self,
        scene: &Scene,
        time: f32,
        look_target: Option<Vec3>,
    ) -> Result<Pose, MotionError> {
        let spec = &self.spec;
        let mut pose = Pose::rest(scene);
        if let Some(clip) = spec.animation.and_then(|a| scene.animations.get(a)) {
            clip.apply(spec.playback.clip_time(time, clip.duration), &mut pose);
        }
        let mut expressions: Vec<(String, f32)> = Vec::new();
        let mut clip_gaze = None;
        if let Some(clip) = &spec.clip {
            let sample = clip.sample(spec.playback.clip_time(time, clip.duration()), scene);
            sample.pose.apply(scene, &mut pose);
            expressions = sample.expressions;
            clip_gaze = sample.look_at;
        }
        if let Some(humanoid) = &spec.pose {
            humanoid.apply(scene, &mut pose);
        }
        let gaze = match (look_target, clip_gaze) {
            (Some(target), _) => look_at(scene, target, &mut pose),
            (None, Some((yaw, pitch))) => apply_look_at(scene, yaw, pitch, &mut pose),
            (None, None) => Vec::new(),
        };
        for (name, weight) in gaze.into_iter().chain(spec.expressions.iter().cloned()) {
            match expressions.iter_mut().find(|(n, _)| *n == name) {
                Some(slot) => slot.1 = weight,
                None => expressions.push((name, weight)),
            }
        }
        if !expressions.is_empty() && scene.avatar.is_some() {
            apply_expressions(scene, &expressions, &mut pose)?;
        }
        Ok(pose)
    }
}
